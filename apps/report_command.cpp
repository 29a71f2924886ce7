// `lobatto report DIR` (and `solve --report`): DIR/report.html from DIR/solution.json, one
// self-contained page (apps/html_report.h) with the summary, the constraint, multiplier and
// verification reports, the provenance, and every figure of `lobatto plot` (written to
// DIR/plots), each inline as the very bytes of its SVG file. Reads "lobatto-solution/1" and "/2";
// every field /2 adds is shown when present and never required.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>

#include "apps/gnuplot.h"
#include "apps/html_report.h"
#include "apps/written_files.h"
#include "driver/output_folder.h"
#include "driver/solve.h"
#include "framework/errors.h"
#include "framework/problem_registry.h"

namespace lobatto {

std::vector<std::string> plot_solution(const std::string& solution,
                                       const std::string& dir);  // apps/plot_command.cpp

namespace {

using nlohmann::json;

const char* kReportUsage = R"(usage: lobatto report DIR
  writes DIR/report.html from DIR/solution.json: summary, constraints, multipliers,
  verification, provenance and every figure of 'lobatto plot' (into DIR/plots; needs gnuplot)
)";

// How many rows of the multiplier tables, largest |value| first.
constexpr size_t kMultiplierRows = 20;

std::string fmt(const char* format, double v) {
  if (!std::isfinite(v)) return "—";
  char b[48];
  std::snprintf(b, sizeof b, format, v);
  return b;
}

std::string text_of(const json& v) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_number_integer()) return std::to_string(v.get<long long>());
  if (v.is_number()) return fmt("%.10g", v.get<double>());
  if (v.is_null()) return "—";
  return v.dump();
}

double number_of(const json& j, const char* key) {
  return j.is_object() && j.contains(key) && j[key].is_number() ? j[key].get<double>() : NAN;
}

// Nested objects as "outer.inner" keys (the lunar summary's final_orbit).
void flatten(const json& j, const std::string& prefix, std::vector<std::pair<std::string, json>>& out) {
  for (const auto& [k, v] : j.items()) {
    const std::string name = prefix.empty() ? k : prefix + "." + k;
    if (v.is_object())
      flatten(v, name, out);
    else
      out.emplace_back(name, v);
  }
}

// The problem's case as registered (its published values), when the problem is known here.
const ProblemCase* find_case(const ProblemInfo* info, const std::string& name) {
  if (!info) return nullptr;
  for (const auto& c : info->cases)
    if (c.name == name) return &c;
  return nullptr;
}

std::optional<double> published_objective(const json& j) {
  try {  // the problem rebuilt as `lobatto plot` does; a file of another build may not rebuild
    SolveRequest req;
    req.problem = j.value("problem", "");
    if (j.contains("settings") && j["settings"].is_object())
      for (const auto& [k, v] : j["settings"].items())
        req.settings.push_back({k, v.is_string() ? v.get<std::string>() : v.dump()});
    req.transcription = j.value("transcription", "");
    return build_problem(req).published_value();
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

std::string summary_section(const json& j) {
  std::vector<std::pair<std::string, std::string>> rows;
  rows.push_back({"problem", j.value("problem", "?")});
  if (!j.value("case", "").empty()) rows.push_back({"case", j.value("case", "")});
  if (j.contains("settings") && j["settings"].is_object() && !j["settings"].empty()) {
    std::string s;
    for (const auto& [k, v] : j["settings"].items()) s += (s.empty() ? "" : ", ") + k + "=" + text_of(v);
    rows.push_back({"settings", s});
  }
  rows.push_back({"status", j.value("status", "?")});
  if (j.contains("message")) rows.push_back({"solver message", text_of(j["message"])});
  const double objective = number_of(j, "objective");
  std::string obj = fmt("%.10g", objective);
  if (const auto p = published_objective(j))
    obj += " (published " + fmt("%.8g", *p) + ", relative error " +
           fmt("%.2e", std::abs(objective - *p) / std::abs(*p)) + ")";
  rows.push_back({"objective", obj});
  if (j.contains("iterations")) rows.push_back({"iterations", text_of(j["iterations"])});
  rows.push_back({"solve time", fmt("%.3f", number_of(j, "solve_seconds")) + " s"});
  rows.push_back({"max violation", fmt("%.3e", number_of(j, "max_violation"))});
  if (j.contains("nlp") && j["nlp"].is_object()) {
    const auto& n = j["nlp"];
    rows.push_back({"NLP", text_of(n.value("variables", json())) + " variables, " +
                               text_of(n.value("constraints", json())) + " constraints, " +
                               text_of(n.value("jacobian_nonzeros", json())) + " Jacobian and " +
                               text_of(n.value("hessian_nonzeros", json())) + " Hessian non-zeros"});
  }
  std::string segments;
  if (j.contains("phases") && j["phases"].is_array())
    for (const auto& p : j["phases"]) {
      segments += (segments.empty() ? "" : " + ") + text_of(p.value("segments", json()));
      if (p.contains("degrees") && p["degrees"].is_array() && !p["degrees"].empty()) {
        const auto d = p["degrees"].get<std::vector<int>>();
        const auto [lo, hi] = std::minmax_element(d.begin(), d.end());
        segments += " (degree " + std::to_string(*lo) + (*lo == *hi ? "" : "-" + std::to_string(*hi)) + ")";
      }
    }
  rows.push_back({"transcription", j.value("transcription", "?") + ", segments " + segments});
  rows.push_back({"solver", j.value("solver", "?")});
  if (j.contains("presolve") && j["presolve"].is_object()) {
    const auto& p = j["presolve"];
    rows.push_back({"presolve", p.value("name", "?") + ": scaled max violation " +
                                    fmt("%.2e", number_of(p, "violation_before")) + " -> " +
                                    fmt("%.2e", number_of(p, "violation_after"))});
  }
  rows.push_back({"format", j.value("format", "?")});
  std::string body = html::key_values(rows);

  // The problem's own summary, beside the published values of its case where it has them.
  if (j.contains("summary") && j["summary"].is_object() && !j["summary"].empty()) {
    std::optional<ProblemInfo> info;
    try {
      info = find_problem(j.value("problem", ""));
    } catch (const std::exception&) {  // a problem this build does not know: no reference column
    }
    const ProblemCase* c = find_case(info ? &*info : nullptr, j.value("case", ""));
    const bool reference = c && !c->reference.empty();
    std::vector<std::pair<std::string, json>> fields;
    flatten(j["summary"], "", fields);
    std::vector<std::vector<std::string>> t;
    for (const auto& [k, v] : fields) {
      std::vector<std::string> row = {k, v.is_number() ? fmt("%.6g", v.get<double>()) : text_of(v)};
      if (reference) {
        const auto it = c->reference.find(k);
        row.push_back(it == c->reference.end() ? "" : fmt("%.6g", it->second));
        row.push_back(it == c->reference.end() || !v.is_number() || it->second == 0
                          ? ""
                          : fmt("%.2e", std::abs(v.get<double>() - it->second) / std::abs(it->second)));
      }
      t.push_back(row);
    }
    std::vector<std::string> header = {"field", "this solution"};
    if (reference) header.insert(header.end(), {c->reference_source, "relative difference"});
    body += html::table(header, t, "problem summary");
  }
  return html::section("summary", "Summary", body);
}

std::string with_units(const json& names, const json& units) {
  std::string r;
  if (!names.is_array()) return r;
  for (size_t k = 0; k < names.size(); ++k) {
    r += (r.empty() ? "" : ", ") + text_of(names[k]);
    if (units.is_array() && k < units.size() && units[k].is_string() && !units[k].get<std::string>().empty())
      r += " [" + units[k].get<std::string>() + "]";
  }
  return r;
}

std::string phases_section(const json& j) {
  if (!j.contains("phases") || !j["phases"].is_array()) return "";
  std::vector<std::vector<std::string>> rows;
  for (const auto& p : j["phases"]) {
    const json time = p.value("time", json::array());
    const std::string unit = p.value("time_unit", "");
    std::string span;
    if (time.is_array() && !time.empty() && time.front().is_number() && time.back().is_number())
      span = fmt("%.8g", time.front().get<double>()) + " to " + fmt("%.8g", time.back().get<double>()) +
             (unit.empty() ? "" : " " + unit);
    std::string extra;  // the /2 data a phase carries
    for (const char* k : {"costates", "hamiltonian", "dense", "simulation", "outputs"})
      if (p.contains(k)) extra += (extra.empty() ? "" : ", ") + std::string(k);
    rows.push_back({p.value("name", "?"), text_of(p.value("segments", json())),
                    std::to_string(time.is_array() ? time.size() : 0), span,
                    with_units(p.value("state_names", json()), p.value("state_units", json())),
                    with_units(p.value("control_names", json()), p.value("control_units", json())),
                    extra.empty() ? "—" : extra});
  }
  std::string body =
      html::table({"phase", "segments", "points", "time", "states", "controls", "also in the file"}, rows);
  if (j.contains("parameters") && j["parameters"].is_array() && !j["parameters"].empty()) {
    std::vector<std::vector<std::string>> prm;
    for (size_t k = 0; k < j["parameters"].size(); ++k)
      prm.push_back({std::to_string(k), text_of(j["parameters"][k])});
    body += html::table({"parameter", "value"}, prm, "parameters");
  }
  return html::section("phases", "Phases", body);
}

std::string constraints_section(const json& j) {
  std::vector<std::vector<std::string>> rows;
  if (j.contains("largest_violations") && j["largest_violations"].is_array())
    for (const auto& w : j["largest_violations"])
      rows.push_back({text_of(w.value("name", json())), fmt("%.3e", number_of(w, "value"))});
  std::string body = html::paragraph(
      "The largest constraint violations at the solution (scaled rows, as "
      "the solver saw them); max violation " +
      fmt("%.3e", number_of(j, "max_violation")) + ".");
  body += rows.empty() ? html::paragraph("No violations recorded.")
                       : html::table({"constraint", "violation"}, rows);
  return html::section("constraints", "Constraint report", body);
}

std::string multipliers_section(const json& j) {
  if (!j.contains("multipliers") || !j["multipliers"].is_object()) return "";
  const auto& m = j["multipliers"];
  std::string body;
  if (m.contains("constraints") && m["constraints"].is_array()) {
    std::vector<std::pair<double, std::vector<std::string>>> rows;
    for (const auto& c : m["constraints"]) {
      const double v = number_of(c, "value");
      rows.push_back(
          {std::isfinite(v) ? std::abs(v) : -1, {text_of(c.value("name", json())), fmt("%.6e", v)}});
    }
    std::stable_sort(rows.begin(), rows.end(),
                     [](const auto& a, const auto& b) { return a.first > b.first; });
    std::vector<std::vector<std::string>> t;
    for (size_t k = 0; k < rows.size() && k < kMultiplierRows; ++k) t.push_back(rows[k].second);
    body += html::table({"constraint", "multiplier"}, t,
                        "constraint multipliers: the " + std::to_string(t.size()) + " largest |value| of " +
                            std::to_string(rows.size()));
  }
  if (m.contains("bounds") && m["bounds"].is_array()) {
    std::vector<std::pair<double, std::vector<std::string>>> rows;
    for (const auto& b : m["bounds"]) {
      const double lo = number_of(b, "lower"), up = number_of(b, "upper");
      const double size =
          std::max(std::isfinite(lo) ? std::abs(lo) : -1, std::isfinite(up) ? std::abs(up) : -1);
      rows.push_back({size, {text_of(b.value("name", json())), fmt("%.6e", lo), fmt("%.6e", up)}});
    }
    std::stable_sort(rows.begin(), rows.end(),
                     [](const auto& a, const auto& b) { return a.first > b.first; });
    std::vector<std::vector<std::string>> t;
    for (size_t k = 0; k < rows.size() && k < kMultiplierRows; ++k) t.push_back(rows[k].second);
    body += html::table({"variable", "lower-bound multiplier", "upper-bound multiplier"}, t,
                        "bound multipliers: the " + std::to_string(t.size()) + " largest |value| of " +
                            std::to_string(rows.size()));
  }
  return html::section("multipliers", "Multiplier report", body);
}

std::string verification_section(const json& j) {
  std::string body;
  if (j.contains("verification") && j["verification"].is_object())
    for (const auto& [phase, v] : j["verification"].items()) {
      const json max = v.value("max_abs_error", json::object()),
                 fin = v.value("final_abs_error", json::object());
      // The phase's own order of states (the file's objects are sorted by name), then any other.
      std::vector<std::string> states;
      if (j.contains("phases") && j["phases"].is_array())
        for (const auto& p : j["phases"])
          if (p.value("name", "") == phase && p.contains("state_names") && p["state_names"].is_array())
            for (const auto& n : p["state_names"])
              if (n.is_string() && max.contains(n.get<std::string>())) states.push_back(n.get<std::string>());
      for (const auto& [state, e] : max.items())
        if (std::find(states.begin(), states.end(), state) == states.end()) states.push_back(state);
      std::vector<std::vector<std::string>> rows;
      for (const auto& state : states) {
        const json& e = max[state];
        rows.push_back(
            {state, e.is_number() ? fmt("%.3e", e.get<double>()) : text_of(e),
             fin.contains(state) && fin[state].is_number() ? fmt("%.3e", fin[state].get<double>()) : "—"});
      }
      body += html::table({"state", "max |error| over the phase", "|error| at the phase end"}, rows,
                          "phase " + phase);
    }
  if (body.empty())
    body = html::paragraph("Not verified (solved with --no-verify).");
  else
    body = html::paragraph(
               "Each phase re-integrated from its initial state under the solution's "
               "controls, against the collocated states.") +
           body;
  return html::section("verification", "Verification", body);
}

std::string provenance_section(const json& j) {
  if (!j.contains("provenance") || !j["provenance"].is_object()) return "";
  const auto& p = j["provenance"];
  std::vector<std::pair<std::string, std::string>> rows;
  std::string options;
  for (const auto& [k, v] : p.items()) {
    if (k == "solver_options" && v.is_object()) {
      std::vector<std::vector<std::string>> t;
      for (const auto& [ok, ov] : v.items()) t.push_back({ok, text_of(ov)});
      options = html::table({"option", "value"}, t, "solver options in force");
    } else if (k == "command_line" && v.is_array()) {
      std::string c;
      for (const auto& a : v) c += (c.empty() ? "" : " ") + text_of(a);
      rows.push_back({k, c});
    } else if (k == "solver" && v.is_object()) {
      rows.push_back({k, v.value("name", "?") + " " + text_of(v.value("version", json("")))});
    } else {
      rows.push_back({k, text_of(v)});
    }
  }
  return html::section("provenance", "Provenance",
                       html::details("how this solution was made", html::key_values(rows) + options));
}

std::string figures_section(const std::vector<std::string>& svgs, const std::string& dir) {
  std::string body;
  for (const auto& path : svgs) {
    const std::string relative = std::filesystem::path(path).lexically_relative(dir).generic_string();
    body += html::svg_figure(html::read_file(path), relative);
  }
  if (body.empty()) body = html::paragraph("lobatto plot made no figures for this solution.");
  return html::section("figures", "Figures", body);
}

// The report's page from the solution and the SVG files to embed.
std::string report_html(const json& j, const std::vector<std::string>& svgs, const std::string& dir) {
  std::string title = "lobatto report: " + j.value("problem", "?");
  if (!j.value("case", "").empty()) title += ", case " + j.value("case", "");
  const std::string subtitle = j.value("transcription", "?") + ", " + j.value("solver", "?") + ", status " +
                               j.value("status", "?") + " — " + dir + "/solution.json";
  const std::vector<std::pair<std::string, std::string>> parts = {
      {"summary", summary_section(j)},           {"phases", phases_section(j)},
      {"constraints", constraints_section(j)},   {"multipliers", multipliers_section(j)},
      {"verification", verification_section(j)}, {"provenance", provenance_section(j)},
      {"figures", figures_section(svgs, dir)}};
  std::string nav = "<nav>";
  std::string body;
  for (const auto& [id, html] : parts) {
    if (html.empty()) continue;
    nav += "<a href=\"#" + id + "\">" + id + "</a>";
    body += html;
  }
  return html::page(title, subtitle, nav + "</nav>\n" + body);
}

// DIR holds a readable solution.json of a known format: checked before any work.
json read_solution(const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw InputError(
        "report takes the folder of a solution (where `lobatto solve --out DIR` wrote "
        "solution.json); '" +
        dir + "' is " + (fs::exists(dir, ec) ? "not a folder" : "missing"));
  const std::string path = dir + "/solution.json";
  if (!fs::is_regular_file(path, ec))
    throw InputError("'" + dir + "' holds no solution.json; report reads DIR/solution.json as written by " +
                     "`lobatto solve --out DIR`");
  json j;
  try {
    j = json::parse(html::read_file(path));
  } catch (const json::exception& e) {
    throw InputError("'" + path + "' is not valid JSON: " + e.what());
  }
  const std::string format =
      j.is_object() && j.contains("format") && j["format"].is_string() ? j["format"].get<std::string>() : "";
  if (format != "lobatto-solution/1" && format != "lobatto-solution/2")
    throw InputError("'" + path + "' is not a solution file (format '" + format +
                     "'); report reads lobatto-solution/1 and lobatto-solution/2");
  return j;
}

}  // namespace

// DIR/report.html and the figures it holds (DIR/plots): returns the files written, the report last.
// InputError for a folder without a readable solution.json or a missing gnuplot, before anything is
// written; std::runtime_error when gnuplot fails.
std::vector<std::string> report_solution(const std::string& dir) {
  json j = read_solution(dir);
  gnuplot::require();
  check_output_folder(dir);
  const OutputLock lock(dir);  // a solve into DIR meanwhile waits: the report shows one solution
  j = read_solution(dir);
  std::vector<std::string> files = plot_solution(dir + "/solution.json", dir + "/plots");
  std::vector<std::string> svgs;
  for (const auto& f : files)
    if (f.ends_with(".svg")) svgs.push_back(f);
  const std::string report = dir + "/report.html";
  std::string page;
  try {
    page = report_html(j, svgs, dir);
  } catch (const json::exception& e) {  // a field of another type than the format's
    throw InputError("'" + dir + "/solution.json' is not a complete solution: " + e.what());
  }
  write_file_atomically(report, page);
  files.push_back(report);
  return files;
}

int run_report(const std::vector<std::string>& args) {
  std::string dir;
  for (const auto& a : args) {
    if (a == "--help") {
      std::fputs(kReportUsage, stdout);
      return 0;
    }
    if (!a.empty() && a[0] == '-')
      throw InputError("unknown option '" + a + "' for report; see 'lobatto report --help'");
    if (!dir.empty()) throw InputError("report takes one folder, got '" + dir + "' and '" + a + "'");
    dir = a;
  }
  if (dir.empty())
    throw InputError("report needs the folder of a solution.json; see 'lobatto report --help'");
  return list_written([&] { return report_solution(dir); });
}

}  // namespace lobatto
