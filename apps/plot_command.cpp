// `lobatto plot SOLUTION.json [--out DIR]` (and `solve --plot`): figures of a solution by
// gnuplot, PNG and SVG. The problem is rebuilt from the file's name and settings; when it
// provides Problem::series (derived quantities, e.g. the lunar transfer's positions, elements and
// thrust angles) those are plotted, otherwise the states and controls of each phase.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "apps/gnuplot.h"
#include "driver/output_folder.h"
#include "driver/solution_io.h"
#include "driver/solve.h"
#include "framework/errors.h"

namespace lobatto {

namespace gnuplot {

namespace {

std::string shell_quote(const std::string& s) {
  std::string r = "'";
  for (char c : s) r += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return r + "'";
}

std::string run(const std::string& command, int* status) {
  std::string out;
  FILE* p = popen(command.c_str(), "r");
  if (!p) {
    *status = -1;
    return out;
  }
  char buf[4096];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
  *status = pclose(p);
  return out;
}

}  // namespace

std::string quote(const std::string& s) {
  std::string r = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') r += '\\';
    if (c == '\n') {
      r += "\\n";
      continue;
    }
    r += c;
  }
  return r + "\"";
}

void require() {
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0)
    throw InputError(
        "gnuplot is not on PATH; plots need it: install the Debian package gnuplot-nox "
        "(apt-get install gnuplot-nox)");
}

const std::string& png_terminal() {
  static const std::string terminal = [] {
    int status = 0;
    const std::string list = run("gnuplot -e 'set terminal' </dev/null 2>&1", &status);
    return std::string(list.find("pngcairo") != std::string::npos ? "pngcairo" : "png");
  }();
  return terminal;
}

std::vector<std::string> render(const Figure& f, const std::string& dir) {
  const std::string base = dir + "/" + f.name;
  std::ostringstream gp;
  gp << "# " << f.title << "\n# written by lobatto; re-run with: gnuplot " << f.name << ".gp\n";
  for (const auto& [name, rows] : f.data) {
    gp << "$" << name << " << EOD\n" << rows;
    if (!rows.empty() && rows.back() != '\n') gp << "\n";
    gp << "EOD\n";
  }
  auto body = [&](std::ostream& o) {
    const bool multi = f.panels.size() > 1;
    if (multi)
      o << "set multiplot layout " << f.rows << "," << f.cols << " title " << quote(f.title)
        << " font ',14'\n";
    for (const auto& p : f.panels) {
      o << "reset\nset grid\nset border lw 1\n"
        << "set key "
        << (!p.key.empty() ? p.key
            : p.three_d    ? "at screen 0.98, screen 0.90 right top box"
                           : "outside right top box")
        << "\n";
      std::string title = multi ? p.title : (p.title.empty() ? f.title : f.title + "\n" + p.title);
      o << "set title " << quote(title) << (multi ? "" : " font ',13'") << "\n";
      o << "set xlabel " << quote(p.xlabel) << "\nset ylabel " << quote(p.ylabel) << "\n";
      if (p.three_d)
        o << "set zlabel " << quote(p.zlabel) << " rotate parallel\nset ticslevel 0\nset view 58,30,1.25\n";
      if (p.logx) o << "set logscale x\nset format x '%g'\n";
      if (p.logy) o << "set logscale y\nset format y '%.0e'\n";
      if (p.equal_axes) o << (p.three_d ? "set view equal xyz\n" : "set size ratio -1\n");
      for (const auto& e : p.extra) o << e << "\n";
      o << (p.three_d ? "splot " : "plot ");
      for (size_t i = 0; i < p.lines.size(); ++i) {
        const auto& l = p.lines[i];
        o << (i ? ", \\\n     " : "") << "$" << l.data << " using " << l.columns << " with " << l.style << " "
          << (l.title.empty() ? std::string("notitle") : "title " + quote(l.title));
      }
      o << "\n";
    }
    if (multi) o << "unset multiplot\n";
  };
  const std::string png = base + ".png", svg = base + ".svg";
  const std::string font = png_terminal() == "pngcairo" ? " font 'Sans,11'" : "";
  gp << "set terminal " << png_terminal() << " size " << f.width << "," << f.height << " noenhanced" << font
     << "\n";
  gp << "set output " << quote(png + ".tmp") << "\n";
  body(gp);
  gp << "set terminal svg size " << f.width << "," << f.height
     << " noenhanced font 'Sans,11' background rgb 'white'\n";
  gp << "set output " << quote(svg + ".tmp") << "\n";
  body(gp);
  gp << "unset output\n";
  const std::string script = base + ".gp";
  write_file_atomically(script, gp.str());
  int status = 0;
  const std::string messages = run("gnuplot " + shell_quote(script) + " </dev/null 2>&1", &status);
  if (status != 0) throw std::runtime_error("gnuplot failed on " + script + ":\n" + messages);
  if (!messages.empty()) std::fprintf(stderr, "gnuplot (%s): %s", script.c_str(), messages.c_str());
  std::vector<std::string> files = {script};
  for (const auto& file : {png, svg}) {
    std::error_code ec;
    std::filesystem::rename(file + ".tmp", file, ec);
    if (ec) throw std::runtime_error("gnuplot did not write " + file + ".tmp: " + messages);
    files.push_back(file);
  }
  return files;
}

}  // namespace gnuplot

namespace {

using gnuplot::Figure;
using gnuplot::Line;
using gnuplot::Panel;

std::string number(double v) {
  if (!std::isfinite(v)) return "NaN";
  char b[32];
  std::snprintf(b, sizeof b, "%.10g", v);
  return b;
}

// A data-block name from arbitrary text (gnuplot wants an identifier).
std::string block(const std::string& s) {
  std::string r;
  for (char c : s) r += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  return r;
}

std::string title_of(const nlohmann::json& j) {
  std::string t = j.value("problem", "?");
  const std::string c = j.value("case", "");
  if (!c.empty()) t += ", case " + c;
  t += ", " + j.value("transcription", "?");
  std::string segs;
  if (j.contains("phases"))
    for (const auto& p : j["phases"])
      segs += (segs.empty() ? "" : "+") + std::to_string(p.value("segments", 0));
  if (!segs.empty()) t += " (" + segs + " segments)";
  char b[96];
  const auto& s = j.contains("summary") ? j["summary"] : nlohmann::json();
  if (s.is_object() && s.contains("tof_days") && s["tof_days"].is_number())
    std::snprintf(b, sizeof b, ", TOF %.6f days", s["tof_days"].get<double>());
  else if (j.contains("objective") && j["objective"].is_number())
    std::snprintf(b, sizeof b, ", objective %.8g", j["objective"].get<double>());
  else
    std::snprintf(b, sizeof b, ", objective n/a");
  t += b;
  const std::string status = j.value("status", "");
  if (!status.empty() && status != "optimal") t += " [" + status + "]";
  return t;
}

// "semimajor axis, R_E" -> {"semimajor axis", "R_E"}
std::pair<std::string, std::string> name_and_unit(const std::string& label) {
  const auto k = label.rfind(", ");
  if (k == std::string::npos) return {label, ""};
  return {label.substr(0, k), label.substr(k + 2)};
}

std::string axis_label(const std::vector<const Problem::Series*>& s) {
  std::set<std::string> units;
  std::string names, labels;
  for (const auto* x : s) {
    const auto [n, u] = name_and_unit(x->label);
    units.insert(u);
    names += (names.empty() ? "" : " and ") + n;
    labels += (labels.empty() ? "" : "; ") + x->label;
  }
  if (units.size() == 1) return units.begin()->empty() ? names : names + ", " + *units.begin();
  return labels;
}

std::string rows(const std::vector<double>& a, const std::vector<double>& b,
                 const std::vector<double>* c = nullptr) {
  std::string r;
  for (size_t k = 0; k < a.size() && k < b.size(); ++k) {
    r += number(a[k]) + " " + number(b[k]);
    if (c && k < c->size()) r += " " + number((*c)[k]);
    r += "\n";
  }
  return r;
}

std::vector<Figure> series_figures(const std::vector<Problem::Series>& all, const std::string& title) {
  std::vector<std::string> phases;
  for (const auto& s : all)
    if (std::find(phases.begin(), phases.end(), s.phase) == phases.end()) phases.push_back(s.phase);
  auto find = [&](const std::string& phase, const std::string& name) -> const Problem::Series* {
    for (const auto& s : all)
      if (s.phase == phase && s.name == name) return &s;
    return nullptr;
  };
  std::vector<Figure> figures;

  // Trajectories: the first phase with positions in 3-D (with the moon's orbit when given),
  // the others projected on their X-Z plane.
  int trajectories = 0;
  for (const auto& ph : phases) {
    const auto *x = find(ph, "x"), *y = find(ph, "y"), *z = find(ph, "z");
    if (!x || !y || !z || x->values.empty()) continue;
    Figure f;
    f.name = "trajectory-" + ph;
    f.title = title;
    f.width = 1100;
    f.height = 900;
    Panel p;
    char span[64];
    std::snprintf(span, sizeof span, ": %.5g to %.5g)", x->time.front(), x->time.back());
    const std::string when = " (" + x->time_label + span;
    auto mark = [&](const std::string& name, const std::vector<double>& pt) {
      std::string r;
      for (double v : pt) r += number(v) + " ";
      f.data[name] = r + "\n";
    };
    const size_t last = x->values.size() - 1;
    if (trajectories == 0) {
      f.data["path"] = rows(x->values, y->values, &z->values);
      mark("origin", {0, 0, 0});
      mark("start", {x->values[0], y->values[0], z->values[0]});
      mark("end", {x->values[last], y->values[last], z->values[last]});
      p.three_d = true;
      p.title = ph + ", 3-D" + when;
      p.xlabel = x->label, p.ylabel = y->label, p.zlabel = z->label;
      p.equal_axes = true;
      p.lines = {{"path", "1:2:3", "spacecraft", "lines lw 1.2 lc rgb '#1f77b4'"}};
      const auto *mx = find(ph, "moon_x"), *my = find(ph, "moon_y"), *mz = find(ph, "moon_z");
      if (mx && my && mz && !mx->values.empty()) {
        f.data["moon"] = rows(mx->values, my->values, &mz->values);
        const size_t m = mx->values.size() - 1;
        mark("moon_end", {mx->values[m], my->values[m], mz->values[m]});
        p.lines.push_back(
            {"moon", "1:2:3", "moon's orbit during the phase", "lines lw 2 dt 2 lc rgb '#7f7f7f'"});
        p.lines.push_back(
            {"moon_end", "1:2:3", "moon at the phase end", "points pt 7 ps 2 lc rgb '#7f7f7f'"});
      }
      p.lines.push_back({"origin", "1:2:3", "origin (central body)", "points pt 7 ps 2.5 lc rgb '#2ca02c'"});
      p.lines.push_back({"start", "1:2:3", "start", "points pt 5 ps 1.8 lc rgb '#ff7f0e'"});
      p.lines.push_back({"end", "1:2:3", "end", "points pt 9 ps 2.2 lc rgb '#d62728'"});
    } else {
      f.data["path"] = rows(x->values, z->values);
      mark("origin", {0, 0});
      mark("start", {x->values[0], z->values[0]});
      mark("end", {x->values[last], z->values[last]});
      p.title = ph + ", projected on the X-Z plane" + when;
      p.xlabel = x->label, p.ylabel = z->label;
      p.equal_axes = true;
      p.lines = {{"path", "1:2", "spacecraft", "lines lw 1.2 lc rgb '#1f77b4'"},
                 {"origin", "1:2", "origin (central body)", "points pt 7 ps 2.5 lc rgb '#2ca02c'"},
                 {"start", "1:2", "start", "points pt 5 ps 1.8 lc rgb '#ff7f0e'"},
                 {"end", "1:2", "end", "points pt 9 ps 2.2 lc rgb '#d62728'"}};
    }
    f.panels = {p};
    figures.push_back(f);
    ++trajectories;
  }

  // Time histories, one panel per phase.
  struct Group {
    std::string file;
    std::vector<std::string> names;
  };
  std::vector<Group> groups = {{"semimajor-axis-radius", {"semimajor_axis", "radius"}},
                               {"eccentricity", {"eccentricity"}},
                               {"inclination", {"inclination"}},
                               {"thrust-angles", {"alpha", "beta"}}};
  std::set<std::string> used = {"x", "y", "z", "moon_x", "moon_y", "moon_z"};
  for (const auto& g : groups) used.insert(g.names.begin(), g.names.end());
  for (const auto& s : all)
    if (!used.count(s.name)) {
      groups.push_back({block(s.name), {s.name}});
      used.insert(s.name);
    }
  for (const auto& g : groups) {
    Figure f;
    f.name = g.file;
    f.title = title;
    for (size_t ip = 0; ip < phases.size(); ++ip) {
      std::vector<const Problem::Series*> s;
      for (const auto& n : g.names)
        if (const auto* x = find(phases[ip], n); x && !x->values.empty()) s.push_back(x);
      if (s.empty()) continue;
      Panel p;
      p.title = phases[ip];
      p.xlabel = s[0]->time_label;
      p.ylabel = axis_label(s);
      for (const auto* x : s) {
        std::string b = "p";
        b += std::to_string(ip);
        b += "_";
        b = block(b + x->name);
        f.data[b] = rows(x->time, x->values);
        p.lines.push_back({b, "1:2", name_and_unit(x->label).first, "lines lw 2"});
      }
      f.panels.push_back(p);
    }
    if (f.panels.empty()) continue;
    f.cols = static_cast<int>(f.panels.size());
    f.width = std::max(1280, 700 * f.cols);
    f.height = 720;
    figures.push_back(f);
  }
  return figures;
}

// No series: the states and the controls of each phase against time.
std::vector<Figure> plain_figures(const Trajectory& t, const std::string& title) {
  std::vector<Figure> figures;
  for (size_t ip = 0; ip < t.phases.size(); ++ip) {
    const auto& ph = t.phases[ip];
    for (int kind = 0; kind < 2; ++kind) {
      const auto& names = kind == 0 ? ph.state_names : ph.control_names;
      const auto& values = kind == 0 ? ph.states : ph.controls;
      if (names.empty()) continue;
      Figure f;
      f.name = std::string(kind == 0 ? "states-" : "controls-") + ph.name;
      f.title = title;
      std::string rows;
      for (int k = 0; k < ph.size(); ++k) {
        rows += number(ph.time[k]);
        for (double v : values[k]) {
          rows += ' ';
          rows += number(v);
        }
        rows += "\n";
      }
      f.data["d"] = rows;
      Panel p;
      p.title = std::string(kind == 0 ? "states" : "controls") + " of phase " + ph.name;
      p.xlabel = "time";
      std::string label;
      for (const auto& n : names) label += (label.empty() ? "" : ", ") + n;
      p.ylabel = label;
      for (size_t i = 0; i < names.size(); ++i)
        p.lines.push_back({"d", "1:" + std::to_string(i + 2), names[i], "linespoints lw 2 pt 7 ps 0.5"});
      f.panels = {p};
      figures.push_back(f);
    }
  }
  return figures;
}

const char* kPlotUsage = R"(usage: lobatto plot SOLUTION.json [options]
  --out DIR                where the figures go (default: the solution's folder + /plots)
)";

}  // namespace

// Writes the figures of a solution.json into dir (PNG, SVG and the gnuplot script of each);
// returns the files written. InputError for a bad file or a missing gnuplot.
std::vector<std::string> plot_solution(const std::string& path, const std::string& dir) {
  gnuplot::require();
  nlohmann::json j;
  {
    std::ifstream f(path);
    if (!f) throw InputError("cannot read '" + path + "'");
    try {
      f >> j;
    } catch (const nlohmann::json::exception& e) {
      throw InputError("'" + path + "' is not valid JSON: " + e.what());
    }
  }
  const Trajectory trajectory = read_trajectory(path);
  SolveRequest req;
  req.problem = j.value("problem", "");
  if (req.problem.empty()) throw InputError("'" + path + "' names no problem");
  if (j.contains("settings") && j["settings"].is_object())
    for (const auto& [k, v] : j["settings"].items())
      req.settings.push_back({k, v.is_string() ? v.get<std::string>() : v.dump()});
  req.transcription = j.value("transcription", "");
  Problem problem = build_problem(req);
  if (problem.num_phases() != static_cast<int>(trajectory.phases.size()))
    throw InputError("'" + path + "' has " + std::to_string(trajectory.phases.size()) + " phases, problem '" +
                     req.problem + "' has " + std::to_string(problem.num_phases()));
  std::vector<Problem::Series> series;
  if (problem.series()) series = problem.series()(trajectory);
  const std::string title = title_of(j);
  const std::vector<Figure> figures =
      series.empty() ? plain_figures(trajectory, title) : series_figures(series, title);
  OutputSet set(dir, "plots.files.json", "lobatto plot");
  std::vector<std::string> files;
  for (const auto& f : figures) {
    auto w = gnuplot::render(f, dir);
    for (const auto& file : w) set.add_written(std::filesystem::path(file).filename().string());
    files.insert(files.end(), w.begin(), w.end());
  }
  set.commit();
  files.push_back(dir + "/plots.files.json");
  return files;
}

int run_plot(const std::vector<std::string>& args) {
  std::string solution, out;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--out") {
      if (i + 1 >= args.size()) throw InputError("--out needs a value");
      out = args[++i];
    } else if (a == "--help") {
      std::fputs(kPlotUsage, stdout);
      return 0;
    } else if (!a.empty() && a[0] == '-') {
      throw InputError("unknown option '" + a + "' for plot; see 'lobatto plot --help'");
    } else if (solution.empty()) {
      solution = a;
    } else {
      throw InputError("plot takes one solution file, got '" + solution + "' and '" + a + "'");
    }
  }
  if (solution.empty()) throw InputError("plot needs a solution.json; see 'lobatto plot --help'");
  if (out.empty()) {
    const auto parent = std::filesystem::path(solution).parent_path();
    out = (parent.empty() ? std::string(".") : parent.string()) + "/plots";
  }
  check_output_folder(out);  // a folder that cannot be written is bad input (exit 2), not a gnuplot failure
  try {
    for (const auto& f : plot_solution(solution, out)) std::printf("written        %s\n", f.c_str());
  } catch (const InputError&) {
    throw;
  } catch (const std::runtime_error& e) {
    std::fprintf(stderr, "lobatto: %s\n", e.what());
    return 1;
  }
  return 0;
}

}  // namespace lobatto
