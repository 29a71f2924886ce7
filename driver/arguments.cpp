#include "driver/arguments.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "framework/errors.h"
#include "transcriptions/collocation_scheme.h"

namespace lobatto {

std::pair<std::string, std::string> key_value(const std::string& flag, const std::string& s) {
  const auto eq = s.find('=');
  if (eq == std::string::npos || eq == 0) throw InputError(flag + " takes KEY=VALUE, got '" + s + "'");
  return {s.substr(0, eq), s.substr(eq + 1)};
}

double positive_number(const std::string& flag, const std::string& v) {
  try {
    size_t used = 0;
    const double d = std::stod(v, &used);
    if (used == v.size() && d > 0 && std::isfinite(d)) return d;
  } catch (const std::logic_error&) {
  }
  throw InputError(flag + " takes a positive number, got '" + v + "'");
}

int positive_integer(const std::string& flag, const std::string& v) {
  try {
    size_t used = 0;
    const int n = std::stoi(v, &used);  // std::out_of_range beyond int
    if (used == v.size() && n >= 1) return n;
  } catch (const std::logic_error&) {
  }
  throw InputError(flag + " takes a positive integer, got '" + v + "'");
}

int thread_count(const std::string& flag, const std::string& v) {
  if (v == "0") return 0;
  try {
    return positive_integer(flag, v);
  } catch (const InputError&) {
    throw InputError(flag +
                     " takes a thread count (a positive integer, or 0 for one per hardware thread), got '" +
                     v + "'");
  }
}

namespace {
// The items N or N:D of --segments, as (N, D) with D = 0 where none is given.
std::vector<std::pair<int, int>> segment_items(const std::string& s) {
  const std::string usage = "--segments takes positive integers separated by commas, got '" + s +
                            "' (per phase N, or N:D for N segments of degree D)";
  std::vector<std::pair<int, int>> r;
  std::stringstream in(s);
  std::string item;
  auto positive = [&](const std::string& text, const char* what) {
    size_t used = 0;
    int v = 0;
    try {
      v = std::stoi(text, &used);
    } catch (const std::logic_error&) {
      throw InputError(usage);
    }
    if (used != text.size() || text.empty() || !std::isdigit(static_cast<unsigned char>(text[0])))
      throw InputError(usage);
    if (v < 1) throw InputError(std::string("--segments ") + what + " must be at least 1, got " + text);
    return v;
  };
  while (std::getline(in, item, ',')) {
    const auto colon = item.find(':');
    if (colon == std::string::npos)
      r.push_back({positive(item, "values"), 0});
    else
      r.push_back({positive(item.substr(0, colon), "values"), positive(item.substr(colon + 1), "degrees")});
  }
  // getline drops a trailing empty item ("10,"), so count the commas.
  if (r.empty() || static_cast<size_t>(std::count(s.begin(), s.end(), ',')) != r.size() - 1)
    throw InputError(usage);
  return r;
}
}  // namespace

std::vector<int> parse_segments(const std::string& s) {
  std::vector<int> r;
  for (const auto& [n, d] : segment_items(s)) r.push_back(n);
  return r;
}

std::vector<int> parse_segment_degrees(const std::string& s) {
  std::vector<int> r;
  bool any = false;
  for (const auto& [n, d] : segment_items(s)) {
    r.push_back(d);
    any = any || d > 0;
  }
  return any ? r : std::vector<int>{};
}

double byte_count(const std::string& flag, const std::string& v) {
  // A number with an optional K, M or G (powers of 1024).
  size_t used = 0;
  double n = -1;
  try {
    n = std::stod(v, &used);
  } catch (const std::logic_error&) {
  }
  const std::string unit = used < v.size() ? v.substr(used) : "";
  const double scale = unit.empty()  ? 1
                       : unit == "K" ? 1024.0
                       : unit == "M" ? 1024.0 * 1024
                       : unit == "G" ? 1024.0 * 1024 * 1024
                                     : -1;
  if (!(n > 0) || !std::isfinite(n) || scale < 0)
    throw InputError(flag + " takes a size in bytes, with an optional K, M or G (e.g. 8G), got '" + v + "'");
  return n * scale;
}

namespace {
std::string non_empty(const std::string& flag, const std::string& v) {
  if (v.empty()) throw InputError(flag + " needs a name; 'lobatto list' shows them");
  return v;
}
}  // namespace

bool apply_request_flag(const std::string& a, const std::function<std::string()>& value, SolveRequest& req,
                        RefineOptions& refine) {
  if (a == "--case")
    req.case_name = value();
  else if (a == "--set")
    req.settings.push_back(key_value(a, value()));
  else if (a == "--transcription")
    req.transcription = non_empty(a, value());
  else if (a == "--solver")
    req.solver = non_empty(a, value());
  else if (a == "--segments") {
    const std::string v = value();
    req.segments = parse_segments(v);
    req.degrees = parse_segment_degrees(v);
  } else if (a == "--solver-option")
    req.solver_options.values.push_back(key_value(a, value()));
  else if (a == "--presolve")
    req.presolve = value();
  else if (a == "--no-verify")
    req.verify = false;
  else if (a == "--refine")
    refine.tolerance = positive_number(a, value());
  else if (a == "--refine-passes")
    refine.max_passes = positive_integer(a, value());
  else if (a == "--refine-objective")
    refine.objective_tolerance = positive_number(a, value());
  else if (a == "--no-warm-start")
    refine.warm_start = false;
  else if (a == "--refine-degrees") {
    // MIN:MAX, the degrees of a radau refinement
    const std::string v = value();
    const auto colon = v.find(':');
    if (colon == std::string::npos)
      throw InputError("--refine-degrees takes MIN:MAX (radau degrees, 1 to " +
                       std::to_string(kMaxRadauDegree) + "), got '" + v + "'");
    refine.min_degree = positive_integer(a, v.substr(0, colon));
    refine.max_degree = positive_integer(a, v.substr(colon + 1));
    if (refine.min_degree > refine.max_degree || refine.max_degree > kMaxRadauDegree)
      throw InputError("--refine-degrees takes MIN:MAX with 1 <= MIN <= MAX <= " +
                       std::to_string(kMaxRadauDegree) + ", got '" + v + "'");
  } else if (a == "--threads")
    req.threads = thread_count(a, value());
  else if (a == "--max-memory")
    req.max_memory = byte_count(a, value());
  else if (a == "--dense")
    req.dense = positive_integer(a, value());
  else
    return false;
  return true;
}

}  // namespace lobatto
