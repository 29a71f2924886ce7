// `lobatto plot SOLUTION.json [--out DIR]` (and `solve --plot`): figures of a solution by
// gnuplot, PNG and SVG. The problem is rebuilt from the file's name and settings. Every phase
// gets its states and controls (and costates, when the file has them) against time; when the
// problem provides Problem::series (derived quantities, e.g. the lunar transfer's positions,
// elements and thrust angles) those get their own figures (apps/plot_figures.h).
#include <cstdio>
#include <filesystem>

#include "apps/gnuplot.h"
#include "apps/plot_figures.h"
#include "apps/plot_input.h"
#include "apps/written_files.h"
#include "driver/output_folder.h"
#include "driver/solve.h"
#include "framework/errors.h"

namespace lobatto {

namespace {

using gnuplot::Figure;

std::string title_of(const nlohmann::json& j) {
  std::string t = j.value("problem", "?");
  const std::string c = j.value("case", "");
  if (!c.empty()) t += ", case " + c;
  t += ", " + j.value("transcription", "?");
  std::string segs;
  if (j.contains("phases"))
    for (const auto& p : j["phases"])
      segs.append(segs.empty() ? "" : "+").append(std::to_string(p.value("segments", 0)));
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

const char* kPlotUsage = R"(usage: lobatto plot SOLUTION.json [options]
  --out DIR                where the figures go (default: the solution's folder + /plots)
)";

}  // namespace

// Writes the figures of a solution.json into dir (PNG, SVG and the gnuplot script of each);
// returns the files written. InputError for a bad file or a missing gnuplot.
std::vector<std::string> plot_solution(const std::string& path, const std::string& dir) {
  gnuplot::require();
  const PlotInput in = read_plot_input(path);
  const nlohmann::json& j = in.file;
  SolveRequest req;
  req.problem = j.value("problem", "");
  if (req.problem.empty()) throw InputError("'" + path + "' names no problem");
  if (j.contains("settings") && j["settings"].is_object())
    for (const auto& [k, v] : j["settings"].items())
      req.settings.push_back({k, v.is_string() ? v.get<std::string>() : v.dump()});
  req.transcription = j.value("transcription", "");
  Problem problem = build_problem(req);
  if (problem.num_phases() != static_cast<int>(in.points.phases.size()))
    throw InputError("'" + path + "' has " + std::to_string(in.points.phases.size()) + " phases, problem '" +
                     req.problem + "' has " + std::to_string(problem.num_phases()));
  const std::string title = title_of(j);
  std::vector<Figure> figures = history_figures(in, title);
  for (auto& f : costate_figures(in, title)) figures.push_back(std::move(f));
  // The series from the dense trajectory: every derived curve follows the interpolants too.
  if (problem.series())
    for (auto& f : series_figures(problem.series()(in.dense), title)) figures.push_back(std::move(f));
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
  return list_written([&] { return plot_solution(solution, out); });
}

}  // namespace lobatto
