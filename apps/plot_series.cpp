// series_figures (apps/plot_figures.h): a problem's derived quantities, e.g. the lunar
// transfer's positions, elements and thrust angles.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <set>

#include "apps/plot_figures.h"

namespace lobatto {

namespace plot {

std::string number(double v) {
  if (!std::isfinite(v)) return "NaN";
  char b[32];
  std::snprintf(b, sizeof b, "%.10g", v);
  return b;
}

std::string block(const std::string& s) {
  std::string r;
  for (char c : s) r += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  return r;
}

}  // namespace plot

namespace {

using gnuplot::Figure;
using gnuplot::Line;
using gnuplot::Panel;
using plot::block;
using plot::number;

// "semimajor axis, R_E" -> {"semimajor axis", "R_E"}
std::pair<std::string, std::string> name_and_unit(const std::string& label) {
  const auto k = label.rfind(", ");
  if (k == std::string::npos) return {label, ""};
  return {label.substr(0, k), label.substr(k + 2)};
}

// The names without their explanations in brackets (those are the legend's), e.g. "α and β, deg".
std::string axis_label(const std::vector<const Problem::Series*>& s) {
  std::set<std::string> units;
  std::string names, labels;
  for (const auto* x : s) {
    const auto [n, u] = name_and_unit(x->label);
    units.insert(u);
    names += (names.empty() ? "" : " and ") + n.substr(0, n.find(" ("));
    labels += (labels.empty() ? "" : "; ") + x->label;
  }
  if (units.size() == 1) return units.begin()->empty() ? names : names + ", " + *units.begin();
  return labels;
}

std::string rows(const std::vector<double>& a, const std::vector<double>& b,
                 const std::vector<double>* c = nullptr) {
  std::string r;
  for (size_t k = 0; k < a.size() && k < b.size(); ++k) {
    r.append(number(a[k])).append(" ").append(number(b[k]));
    if (c && k < c->size()) r.append(" ").append(number((*c)[k]));
    r += "\n";
  }
  return r;
}

// A wire-frame sphere (parallels and meridians, blank lines between them) of radius r at c.
std::string sphere(double cx, double cy, double cz, double r) {
  using std::numbers::pi;
  std::string out;
  auto point = [&](double lat, double lon) {
    out += number(cx + r * std::cos(lat) * std::cos(lon)) + " " +
           number(cy + r * std::cos(lat) * std::sin(lon)) + " " + number(cz + r * std::sin(lat)) + "\n";
  };
  for (int i = -5; i <= 5; ++i) {
    for (int k = 0; k <= 36; ++k) point(i * pi / 12, k * pi / 18);
    out += "\n";
  }
  for (int k = 0; k < 12; ++k) {
    for (int i = -18; i <= 18; ++i) point(i * pi / 36, k * pi / 6);
    out += "\n";
  }
  return out;
}

// A closed polygon of a circle of radius r at the origin.
std::string disc(double r) {
  std::string out;
  for (int k = 0; k <= 180; ++k)
    out += number(r * std::cos(k * std::numbers::pi / 90)) + " " +
           number(r * std::sin(k * std::numbers::pi / 90)) + "\n";
  return out;
}

}  // namespace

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
  // the others projected on their X-Z plane; equal axis scales, so the bodies are to scale.
  int trajectories = 0;
  for (const auto& ph : phases) {
    const auto *x = find(ph, "x"), *y = find(ph, "y"), *z = find(ph, "z");
    if (!x || !y || !z || x->values.empty()) continue;
    Figure f;
    f.name = "trajectory-" + ph;
    f.title = title;
    f.width = 1100;
    f.height = 1000;
    Panel p;
    char span[64];
    std::snprintf(span, sizeof span, ": %.5g to %.5g)", x->time.front(), x->time.back());
    const std::string when = " (" + x->time_label + span;
    const auto* frame = find(ph, "frame");
    const std::string on = frame ? "\n" + frame->label : "";
    auto mark = [&](const std::string& name, const std::vector<double>& pt) {
      std::string r;
      for (double v : pt) r += number(v) + " ";
      f.data[name] = r + "\n";
    };
    const auto* body = find(ph, "body_radius");
    const bool has_body = body && !body->values.empty();
    const size_t last = x->values.size() - 1;
    const std::string body_style = "lines lw 0.8 lc rgb '#2ca02c'";
    if (trajectories == 0) {
      f.data["path"] = rows(x->values, y->values, &z->values);
      mark("start", {x->values[0], y->values[0], z->values[0]});
      mark("end", {x->values[last], y->values[last], z->values[last]});
      p.three_d = true;
      p.title = ph + ", 3-D" + when + on;
      // A 3-D plot has no room "below": the key under the projection, clear of the box.
      p.key = "at screen 0.5, screen 0.08 center center horizontal maxrows 3 box";
      p.xlabel = x->label, p.ylabel = y->label, p.zlabel = z->label;
      p.equal_axes = true;
      p.lines = {{"path", "1:2:3", "spacecraft", "lines lw 1.2 lc rgb '#1f77b4'"}};
      const auto *mx = find(ph, "moon_x"), *my = find(ph, "moon_y"), *mz = find(ph, "moon_z");
      if (mx && my && mz && !mx->values.empty()) {
        f.data["moon"] = rows(mx->values, my->values, &mz->values);
        const size_t m = mx->values.size() - 1;
        p.lines.push_back(
            {"moon", "1:2:3", "moon's orbit during the phase", "lines lw 2 dt 2 lc rgb '#7f7f7f'"});
        const auto* mr = find(ph, "moon_radius");
        if (mr && !mr->values.empty()) {
          f.data["moon_end"] = sphere(mx->values[m], my->values[m], mz->values[m], mr->values[0]);
          p.lines.push_back(
              {"moon_end", "1:2:3", mr->label + " at the phase end", "lines lw 0.8 lc rgb '#555555'"});
        } else {
          mark("moon_end", {mx->values[m], my->values[m], mz->values[m]});
          p.lines.push_back(
              {"moon_end", "1:2:3", "moon at the phase end", "points pt 7 ps 2 lc rgb '#7f7f7f'"});
        }
      }
      if (has_body) {
        f.data["body"] = sphere(0, 0, 0, body->values[0]);
        p.lines.push_back({"body", "1:2:3", body->label, body_style});
      } else {
        mark("origin", {0, 0, 0});
        p.lines.push_back(
            {"origin", "1:2:3", "origin (central body)", "points pt 7 ps 2.5 lc rgb '#2ca02c'"});
      }
      p.lines.push_back({"start", "1:2:3", "start", "points pt 5 ps 1.8 lc rgb '#ff7f0e'"});
      p.lines.push_back({"end", "1:2:3", "end", "points pt 9 ps 2.2 lc rgb '#d62728'"});
    } else {
      f.data["path"] = rows(x->values, z->values);
      mark("start", {x->values[0], z->values[0]});
      mark("end", {x->values[last], z->values[last]});
      p.title = ph + ", projected on the X-Z plane" + when + on;
      p.xlabel = x->label, p.ylabel = z->label;
      p.equal_axes = true;
      if (has_body) {
        f.data["body"] = disc(body->values[0]);
        p.lines = {{"body", "1:2", body->label,
                    "filledcurves closed fc rgb '#bbbbbb' fs solid 0.8 border lc rgb '#555555'"}};
      } else {
        mark("origin", {0, 0});
        p.lines = {{"origin", "1:2", "origin (central body)", "points pt 7 ps 2.5 lc rgb '#2ca02c'"}};
      }
      p.lines.insert(p.lines.begin(), Line{"path", "1:2", "spacecraft", "lines lw 1.2 lc rgb '#1f77b4'"});
      p.lines.push_back({"start", "1:2", "start", "points pt 5 ps 1.8 lc rgb '#ff7f0e'"});
      p.lines.push_back({"end", "1:2", "end", "points pt 9 ps 2.2 lc rgb '#d62728'"});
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
  // (frame, body_radius and moon_radius describe the trajectory figures: no time histories)
  std::set<std::string> used = {"x",      "y",     "z",           "moon_x",     "moon_y",
                                "moon_z", "frame", "body_radius", "moon_radius"};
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
    if (f.cols > 1) {  // one key for the panels, below them (the y labels tell the panels apart)
      f.height += 60;
      char b[96];
      std::snprintf(b, sizeof b, "margins 0.07,0.98,%.3f,%.3f spacing 0.07,0", 160.0 / f.height,
                    1.0 - 70.0 / f.height);
      f.layout = b;
      // (a panel of one line needs no key: its y label names it)
      const bool keyed =
          std::any_of(f.panels.begin(), f.panels.end(), [](const Panel& p) { return p.lines.size() > 1; });
      for (size_t i = 0; i < f.panels.size(); ++i) {
        f.panels[i].key =
            i == 0 && keyed ? "at screen 0.5, screen 0.01 center bottom vertical maxrows 2 box" : "off";
        if (i > 0)
          for (auto& l : f.panels[i].lines) l.title.clear();
      }
    }
    figures.push_back(f);
  }
  return figures;
}

}  // namespace lobatto
