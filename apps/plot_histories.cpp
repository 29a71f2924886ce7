// history_figures and costate_figures (apps/plot_figures.h).
#include <algorithm>
#include <cstdio>

#include "apps/plot_figures.h"

namespace lobatto {

namespace {

using gnuplot::Figure;
using gnuplot::Line;
using gnuplot::Panel;
using plot::number;

using Rows = std::vector<std::vector<double>>;

// Rows "t v0 v1 ..." of values on the plots' time axis.
std::string table(const PlotInput& in, size_t phase, const std::vector<double>& time, const Rows& values) {
  std::string r;
  for (size_t k = 0; k < time.size() && k < values.size(); ++k) {
    r += number(in.plot_time(phase, time[k]));
    for (double v : values[k]) r.append(" ").append(number(v));
    r += "\n";
  }
  return r;
}

// gnuplot's "using 1:k" for the value in column k (1-based; the time is column 1).
std::string column(size_t k) { return std::string("1:").append(std::to_string(k)); }

// A grid of n panels sharing one key at the bottom of the figure (on the first panel, whose lines
// carry the titles): every panel keeps the same size and no key covers a curve.
void grid(Figure& f, int n) {
  f.cols = n <= 3 ? n : (n == 4 ? 2 : 3);
  f.rows = (n + f.cols - 1) / f.cols;
  f.width = std::max(1000, 460 * f.cols + 120);
  f.height = 320 * f.rows + 160;
  if (n == 1) return;  // one panel: the default key below it
  f.height += 60;      // the key's rows, below the bottom row's axis labels
  char b[128];
  const double bottom = 180.0 / f.height, top = 1.0 - 100.0 / f.height;
  std::snprintf(b, sizeof b, "margins 0.08,0.98,%.3f,%.3f spacing 0.08,%.3f", bottom, top, 95.0 / f.height);
  f.layout = b;
  for (size_t i = 0; i < f.panels.size(); ++i)
    f.panels[i].key = i == 0 ? "at screen 0.5, screen 0.01 center bottom vertical maxrows 3 box" : "off";
}

}  // namespace

std::vector<Figure> history_figures(const PlotInput& in, const std::string& title) {
  std::vector<Figure> figures;
  for (size_t ip = 0; ip < in.points.phases.size(); ++ip) {
    const auto& pt = in.points.phases[ip];
    const auto& dense = in.dense.phases[ip];
    const auto& meta = in.phases[ip];
    for (int kind = 0; kind < 2; ++kind) {
      const bool states = kind == 0;
      const auto& names = states ? pt.state_names : pt.control_names;
      if (names.empty()) continue;
      const auto& units = states ? meta.state_units : meta.control_units;
      Figure f;
      f.name = std::string(states ? "states-" : "controls-") + pt.name;
      f.title = title + "\n" + (states ? "states" : "controls") + " of phase " + pt.name;
      f.data["dense"] = table(in, ip, dense.time, states ? dense.states : dense.controls);
      f.data["points"] = table(in, ip, pt.time, states ? pt.states : pt.controls);
      const bool sim = states && !meta.simulation_time.empty();
      if (sim) f.data["simulation"] = table(in, ip, meta.simulation_time, meta.simulation_states);
      for (size_t i = 0; i < names.size(); ++i) {
        Panel p;
        p.title = names[i];
        p.xlabel = in.time_label(ip);
        p.ylabel = with_unit(names[i], units[i]);
        const std::string col = column(i + 2);
        const bool titled = i == 0;
        p.lines.push_back({"dense", col,
                           !titled ? ""
                           : meta.has_dense
                               ? "solution (dense output: each segment's interpolant)"
                               : "solution (straight between the points: the file has no dense output)",
                           "lines lw 2 lc rgb '#1f77b4'"});
        p.lines.push_back({"points", col, titled ? "the transcription's points" : "",
                           "points pt 7 ps 0.6 lc rgb '#000000'"});
        if (sim)
          p.lines.push_back({"simulation", col,
                             titled ? "simulation (the verification's re-integration)" : "",
                             "lines lw 1.5 dt 2 lc rgb '#d62728'"});
        f.panels.push_back(p);
      }
      grid(f, static_cast<int>(f.panels.size()));
      figures.push_back(f);
    }
  }
  return figures;
}

std::vector<Figure> costate_figures(const PlotInput& in, const std::string& title) {
  std::vector<Figure> figures;
  for (size_t ip = 0; ip < in.points.phases.size(); ++ip) {
    const auto& pt = in.points.phases[ip];
    if (pt.costates.empty()) continue;
    Figure f;
    f.name = "costates-" + pt.name;
    f.title = title + "\ncostates and Hamiltonian of phase " + pt.name +
              " (estimates from the NLP's multipliers, at the points)";
    f.data["costates"] = table(in, ip, pt.time, pt.costates);
    Rows h;
    for (double v : pt.hamiltonian) h.push_back({v});
    f.data["hamiltonian"] = table(in, ip, pt.time, h);
    for (size_t i = 0; i < pt.state_names.size(); ++i) {
      Panel p;
      p.title = "costate of " + pt.state_names[i];
      p.xlabel = in.time_label(ip);
      p.ylabel = "lambda_" + pt.state_names[i];
      p.lines.push_back({"costates", column(i + 2), i == 0 ? "at the points" : "",
                         "linespoints lw 1.5 pt 7 ps 0.6 lc rgb '#9467bd'"});
      f.panels.push_back(p);
    }
    Panel p;
    p.title = "Hamiltonian";
    p.xlabel = in.time_label(ip);
    p.ylabel = std::string("Hamiltonian H");  // ("H" alone tripped GCC 12's -Wrestrict)
    p.lines.push_back({"hamiltonian", "1:2", "", "linespoints lw 1.5 pt 7 ps 0.6 lc rgb '#8c564b'"});
    f.panels.push_back(p);
    grid(f, static_cast<int>(f.panels.size()));
    figures.push_back(f);
  }
  return figures;
}

}  // namespace lobatto
