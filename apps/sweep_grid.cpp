#include "apps/sweep_grid.h"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <set>
#include <stdexcept>

#include "framework/errors.h"

namespace lobatto {

namespace {

const char* kGridForms = "--grid takes KEY=V1,V2,... or KEY=START:STOP:COUNT";

std::string shown(const std::string& s) {  // a bounded excerpt for messages
  return s.size() <= 80 ? s : s.substr(0, 77) + "...";
}

std::vector<std::string> split_keep_empty(const std::string& s, char sep) {
  std::vector<std::string> r(1);
  for (char c : s)
    if (c == sep)
      r.emplace_back();
    else
      r.back() += c;
  return r;
}

bool is_key_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-' ||
         c == '.';
}

double finite_number(const std::string& key, const char* what, const std::string& v) {
  try {
    size_t used = 0;
    const double d = std::stod(v, &used);
    if (used == v.size() && std::isfinite(d)) return d;
  } catch (const std::logic_error&) {
  }
  throw InputError("--grid " + key + ": " + what + " must be a finite number, got '" + shown(v) + "'");
}

std::vector<std::string> range_values(const std::string& key, const std::string& spec) {
  const auto parts = split_keep_empty(spec, ':');
  if (parts.size() != 3)
    throw InputError("--grid " + key + ": a range is START:STOP:COUNT, got '" + shown(spec) + "'");
  const double start = finite_number(key, "START", parts[0]);
  const double stop = finite_number(key, "STOP", parts[1]);
  long count = 0;
  try {
    size_t used = 0;
    count = std::stol(parts[2], &used);
    if (used != parts[2].size()) count = 0;
  } catch (const std::logic_error&) {
    count = 0;
  }
  if (count < 1 || static_cast<size_t>(count) > kMaxGridValues)
    throw InputError("--grid " + key + ": COUNT must be an integer from 1 to " +
                     std::to_string(kMaxGridValues) + ", got '" + shown(parts[2]) + "'");
  std::vector<std::string> values;
  for (long k = 0; k < count; ++k) {
    // Both ends exact; %.12g keeps the ids readable (0:1:5 gives 0, 0.25, 0.5, 0.75, 1).
    const double v = k == 0           ? start
                     : k == count - 1 ? stop
                                      : start + (stop - start) * double(k) / double(count - 1);
    char b[40];
    std::snprintf(b, sizeof b, "%.12g", v);
    values.push_back(b);
  }
  return values;
}

uint64_t fnv1a(const std::string& s) {
  uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ull;
  return h;
}

}  // namespace

GridAxis parse_grid_axis(const std::string& spec) {
  const auto eq = spec.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError(std::string(kGridForms) + ", got '" + shown(spec) + "'");
  GridAxis axis;
  axis.key = spec.substr(0, eq);
  for (char c : axis.key)
    if (!is_key_char(c))
      throw InputError("--grid key '" + shown(axis.key) +
                       "' is not a setting name (letters, digits, _ - .); 'lobatto list' shows the settings");
  const std::string rest = spec.substr(eq + 1);
  if (rest.empty()) throw InputError("--grid " + axis.key + " has no values; " + kGridForms);
  if (rest.find(':') != std::string::npos) {
    axis.values = range_values(axis.key, rest);
  } else {
    axis.values = split_keep_empty(rest, ',');
    if (axis.values.size() > kMaxGridValues)
      throw InputError("--grid " + axis.key + " has " + std::to_string(axis.values.size()) +
                       " values, at most " + std::to_string(kMaxGridValues) + " are accepted");
    for (const auto& v : axis.values)
      if (v.empty()) throw InputError("--grid " + axis.key + " has an empty value in '" + shown(rest) + "'");
  }
  std::set<std::string> seen;
  for (const auto& v : axis.values)
    if (!seen.insert(v).second)
      throw InputError("--grid " + axis.key + " gives the value '" + shown(v) + "' twice" +
                       (rest.find(':') != std::string::npos
                            ? " (at 12 significant digits: fewer points, or ends further apart)"
                            : ""));
  return axis;
}

std::vector<GridAxis> parse_grid(const std::vector<std::string>& specs) {
  if (specs.empty())
    throw InputError("sweep needs at least one --grid KEY=V1,V2,... or KEY=START:STOP:COUNT");
  std::vector<GridAxis> axes;
  std::set<std::string> keys;
  size_t product = 1;
  for (const auto& s : specs) {
    GridAxis a = parse_grid_axis(s);
    if (!keys.insert(a.key).second)
      throw InputError("--grid " + a.key + " is given twice; give each key once");
    product *= a.values.size();  // each factor <= kMaxGridValues, checked before it can overflow
    if (product > kMaxGridPoints)
      throw InputError("the grid has more than " + std::to_string(kMaxGridPoints) + " points");
    axes.push_back(std::move(a));
  }
  return axes;
}

std::vector<GridPoint> grid_points(const std::vector<GridAxis>& axes) {
  std::vector<GridPoint> points;
  if (axes.empty()) return points;
  for (const auto& a : axes)
    if (a.values.empty()) return points;
  std::vector<size_t> index(axes.size(), 0);
  while (true) {
    GridPoint p;
    p.index = index;
    for (size_t k = 0; k < axes.size(); ++k) p.settings.emplace_back(axes[k].key, axes[k].values[index[k]]);
    p.id = point_id(p.settings);
    points.push_back(std::move(p));
    size_t k = axes.size();  // odometer: the last axis fastest
    while (k > 0 && ++index[k - 1] == axes[k - 1].values.size()) index[--k] = 0;
    if (k == 0) break;
  }
  return points;
}

std::string point_id(const std::vector<std::pair<std::string, std::string>>& settings) {
  std::string text;
  for (const auto& [k, v] : settings) text += (text.empty() ? "" : ",") + k + "=" + v;
  std::string id;
  bool changed = false;
  for (char c : text) {
    const bool ok = is_key_char(c) || c == '+' || c == '=' || c == ',';
    id += ok ? c : '_';
    changed = changed || !ok;
  }
  constexpr size_t kMaxLength = 150;  // file names are limited to 255 bytes
  if (id.size() > kMaxLength) {
    id.resize(kMaxLength);
    changed = true;
  }
  if (changed) {  // '~' is never kept from the text, so such an id cannot equal an unchanged one
    char b[24];
    std::snprintf(b, sizeof b, "~%016llx", static_cast<unsigned long long>(fnv1a(text)));
    id += b;
  }
  return id;
}

std::optional<size_t> nearest_point(const std::vector<GridPoint>& points, size_t target,
                                    const std::function<bool(size_t)>& usable) {
  std::optional<size_t> best;
  double best_distance = 0;
  for (size_t i = 0; i < points.size(); ++i) {
    if (i == target || !usable(i)) continue;
    double d = 0;
    for (size_t k = 0; k < points[i].index.size() && k < points[target].index.size(); ++k) {
      const double delta = double(points[i].index[k]) - double(points[target].index[k]);
      d += delta * delta;
    }
    if (!best || d < best_distance) best = i, best_distance = d;
  }
  return best;
}

}  // namespace lobatto
