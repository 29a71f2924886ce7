#include "apps/cli.h"

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "apps/gnuplot.h"
#include "apps/written_files.h"
#include "driver/arguments.h"
#include "driver/output_folder.h"
#include "driver/provenance.h"
#include "driver/refine.h"
#include "driver/solution_io.h"
#include "driver/solve.h"
#include "framework/errors.h"
#include "framework/interrupt.h"
#include "framework/problem_file.h"
#include "solvers/presolve_registry.h"

namespace lobatto {

int run_bench(const std::vector<std::string>& args);    // bench/bench_command.cpp
int run_plot(const std::vector<std::string>& args);     // apps/plot_command.cpp
int run_compare(const std::vector<std::string>& args);  // apps/compare_command.cpp
int run_sweep(const std::vector<std::string>& args);    // apps/sweep_command.cpp
int run_report(const std::vector<std::string>& args);   // apps/report_command.cpp
std::vector<std::string> plot_solution(const std::string& solution,
                                       const std::string& dir);    // apps/plot_command.cpp
std::vector<std::string> report_solution(const std::string& dir);  // apps/report_command.cpp

namespace {

const char* kUsage = R"(usage: lobatto <command> [options]

commands:
  list                         problems (with cases and settings), transcriptions, solvers
  solve PROBLEM [options]      solve a registered problem, or a problem file (FILE.lobatto.json,
                               docs/problem-format.md)
  bench [options]              benchmarks (see 'lobatto bench --help')
  plot SOLUTION.json [--out DIR]
                               figures of a solution, PNG and SVG (see 'lobatto plot --help')
  report DIR                   DIR/report.html from DIR/solution.json: one self-contained page with
                               the summary, constraint, multiplier and verification reports and
                               every figure (see 'lobatto report --help')
  compare PROBLEM [options]    transcriptions against mesh size: error, NLP size, time (see
                               'lobatto compare --help')
  sweep PROBLEM --grid KEY=V1,V2,... [options]
                               every point of a grid of settings, in parallel processes or under
                               mpirun, resumable (see 'lobatto sweep --help')
  version, --version           the version, git commit, compiler and build type, in one line
  help                         this text

solve options:
  --case NAME                  a preset of settings defined by the problem
  --set KEY=VALUE              a problem setting (repeatable)
  --transcription NAME         trapezoid | hermite-simpson | gauss-lobatto-7 | radau (default: the problem's)
  --solver NAME                NLP back end (default: ipopt)
  --segments N[,N...]          segments for every phase, or one value per phase; N:D gives
                               them degree D (radau)
  --solver-option KEY=VALUE    passed to the back end, checked first (repeatable)
  --scaling auto|none          automatic variable/constraint scaling (default: auto)
  --no-verify                  skip re-integration of the solution
  --guess FILE                 start from a previous solution.json (its states and controls)
  --warm-start FILE            the same and its multipliers, with the back end's warm-start options
                               (Ipopt, Ceres; docs/warm-starts.md)
  --presolve NAME              before the solve: ceres-feasibility (least-squares constraint violation
                               within the bounds, from the guess; works with any --solver)
  --out DIR                    where solution.json and the per-phase CSVs go (default: .)
  --force                      overwrite a converged solution.json with a failed one
  --quiet                      no per-iteration progress on stderr
  --refine TOL                 refine the mesh until every segment's re-integration error <= TOL
  --refine-passes N            at most N re-solves when refining (default 6)
  --refine-objective TOL       also refine until the objective changes by <= TOL (relative to 1 + |J|)
                               from one pass to the next
  --no-warm-start              refinement passes start from the pass before's states and controls
                               only, not its multipliers (docs/warm-starts.md)
  --refine-degrees MIN:MAX     radau: a split segment's pieces get MIN, degrees rise to MAX (3:14)
  --mesh FILE                  the segment fractions of every phase from a solution.json
  --threads N                  threads for the derivative evaluations (default 1; 0: all)
  --dense N                    dense output: N samples per segment (default: the phase's, 10
                               unless the problem says otherwise)
  --max-memory BYTES           the memory the NLP may take (K, M, G suffixes; default: what is
                               available now); a mesh estimated above it is refused
  --plot                       then plot the written solution.json into DIR/plots (needs gnuplot)
  --report                     then write DIR/report.html with its figures, as 'lobatto report DIR'
)";

int cmd_list() {
  std::printf("problems:\n");
  for (const auto* e : problem_registry().list()) {
    const ProblemInfo info = e->factory();
    // The registration's one-line description; the ProblemInfo's longer one when it has one.
    std::printf("  %-18s %s\n", e->name.c_str(),
                (info.description.empty() ? e->description : info.description).c_str());
    for (const auto& s : info.settings) {
      const std::string domain = s.domain.describe();
      std::printf("      setting %-20s default %-10s %s%s\n", s.name.c_str(), s.default_value.c_str(),
                  s.description.c_str(), domain == "any text" ? "" : ("; " + domain).c_str());
    }
    for (const auto& r : info.relations) std::printf("      relation %s\n", r.statement.c_str());
    for (const auto& c : info.cases)
      std::printf("      case %-23s %s\n", c.name.c_str(), c.description.c_str());
  }
  std::printf("transcriptions:\n");
  for (const auto* e : transcription_registry().list())
    std::printf("  %-18s %s\n", e->name.c_str(), e->description.c_str());
  std::printf("solvers:\n");
  for (const auto* e : solver_registry().list())
    std::printf("  %-18s %s\n", e->name.c_str(), e->description.c_str());
  std::printf("presolves:\n");
  for (const auto* e : presolve_registry().list())
    std::printf("  %-18s %s\n", e->name.c_str(), e->description.c_str());
  return 0;
}

void print_summary(std::FILE* f, const SolveOutcome& o) {
  std::fprintf(f, "problem        %s%s\n", o.request.problem.c_str(),
               o.request.case_name.empty() ? "" : (" (case " + o.request.case_name + ")").c_str());
  std::fprintf(f, "transcription  %s, segments", o.transcription.c_str());
  for (int s : o.segments) std::fprintf(f, " %d", s);
  for (const auto& p : o.trajectory.phases) {  // Radau segments: the range of their degrees per phase
    int lo = 1 << 30, hi = 0;
    for (const auto& seg : p.segments)
      if (seg.radau) lo = std::min(lo, seg.last - seg.first), hi = std::max(hi, seg.last - seg.first);
    if (hi > 0 && lo == hi) std::fprintf(f, " (degree %d)", hi);
    if (hi > 0 && lo != hi) std::fprintf(f, " (degree %d-%d)", lo, hi);
  }
  std::fprintf(f, "\nsolver         %s: %s\n", o.request.solver.c_str(), o.result.message.c_str());
  std::fprintf(f, "status         %s\n", to_string(o.result.status).c_str());
  if (o.refinement) {
    double largest = 0;
    for (double e : o.refinement->passes.back().max_error) largest = std::max(largest, e);
    std::fprintf(f, "refinement     tolerance %.3g %s after %zu passes, largest segment error %.2e\n",
                 o.refinement->tolerance, o.refinement->met ? "met" : "NOT met", o.refinement->passes.size(),
                 largest);
  }
  std::fprintf(f, "objective      %.10g", o.objective);
  if (auto p = o.problem.published_value())
    std::fprintf(f, "   (published %.8g, relative error %.2e)", *p,
                 std::abs(o.objective - *p) / std::abs(*p));
  std::fprintf(f, "\niterations     %d\n", o.result.iterations);
  const double share = o.result.wall_seconds > 0 ? o.result.eval_seconds / o.result.wall_seconds : 0;
  std::fprintf(f, "time           %.3f s (%.0f%% in NLP evaluations, %.0f%% in derivatives)\n",
               o.result.wall_seconds, 100 * share,
               o.result.wall_seconds > 0 ? 100 * o.result.derivative_seconds / o.result.wall_seconds : 0);
  std::fprintf(f, "NLP            %d variables, %d constraints, %d Jacobian and %d Hessian non-zeros\n",
               o.variables, o.constraints, o.jacobian_nonzeros, o.hessian_nonzeros);
  std::fprintf(f, "max violation  %.2e\n", o.result.max_violation);
  for (const auto& w : o.problem.warnings()) std::fprintf(f, "warning        %s\n", w.c_str());
  if (o.presolve_violation_before >= 0)
    std::fprintf(f, "presolve       %s: scaled max violation %.2e -> %.2e\n", o.request.presolve.c_str(),
                 o.presolve_violation_before, o.presolve_violation_after);
  for (const auto& v : o.verification) {
    auto it = std::max_element(v.max_error.begin(), v.max_error.end());
    const size_t k = it - v.max_error.begin();
    std::fprintf(f, "verification   %s: max state error %.2e (%s)\n", v.phase.c_str(), *it,
                 v.states[k].c_str());
  }
  for (const auto& l : o.link_verification)
    std::fprintf(f, "verification   link '%s' (%s -> %s): %.2e with %s re-integrated\n", l.name.c_str(),
                 l.from.c_str(), l.to.c_str(), l.violation, l.from.c_str());
  if (!o.summary.empty()) {
    const ProblemInfo info = find_problem(o.request.problem);
    const ProblemCase* c = nullptr;
    for (const auto& pc : info.cases)
      if (pc.name == o.request.case_name) c = &pc;
    std::fprintf(f, "summary        %-32s %16s", "", "this solution");
    if (c && !c->reference.empty()) std::fprintf(f, "   %s", c->reference_source.c_str());
    std::fprintf(f, "\n");
    for (const auto& [k, v] : o.summary.items()) {
      if (!v.is_number()) {
        std::fprintf(f, "               %-32s %s\n", k.c_str(), v.dump().c_str());
        continue;
      }
      std::fprintf(f, "               %-32s %16.6g", k.c_str(), v.get<double>());
      if (c && c->reference.count(k)) std::fprintf(f, "   %.6g", c->reference.at(k));
      std::fprintf(f, "\n");
    }
  }
  if (!o.non_finite.empty()) {
    std::fprintf(f, "not finite:\n");
    for (const auto& v : o.non_finite) std::fprintf(f, "  %s = %g\n", v.name.c_str(), v.value);
  }
  if (!o.converged() && !o.worst.empty()) {
    std::fprintf(f, "largest violations:\n");
    for (const auto& w : o.worst) std::fprintf(f, "  %.3e  %s\n", w.value, w.name.c_str());
  }
}

int cmd_solve(const std::vector<std::string>& args) {
  SolveRequest req;
  std::string out = ".";
  bool force = false, plot = false, report = false;
  RefineOptions refine;
  refine.tolerance = 0;  // off
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= args.size()) throw InputError(a + " needs a value");
      return args[++i];
    };
    if (a == "--help" || a == "-h") {
      std::fputs(kUsage, stdout);
      return 0;
    }
    if (apply_request_flag(a, value, req, refine)) continue;
    if (a == "--scaling") {
      const std::string v = value();
      if (v != "auto" && v != "none") throw InputError("--scaling takes auto or none, got '" + v + "'");
      req.scaling = v == "auto";
    } else if (a == "--verify")
      req.verify = true;
    else if (a == "--guess")
      req.guess = read_trajectory(value());
    else if (a == "--warm-start") {
      const std::string file = value();
      const nlohmann::json solution = read_solution_file(file);
      req.guess = trajectory_from_json(solution, "'" + file + "'");
      req.start_multipliers = multipliers_from_json(solution, "'" + file + "'");
      if (req.start_multipliers->empty())
        throw InputError("--warm-start: '" + file +
                         "' has no multipliers of every row (a solution.json written before they were, "
                         "or by a back end without them); --guess starts from its states and controls");
    } else if (a == "--out")
      out = value();
    else if (a == "--force")
      force = true;
    else if (a == "--quiet")
      req.solver_options.quiet = true;
    else if (a == "--plot")
      plot = true;
    else if (a == "--report")
      report = true;
    else if (a == "--mesh") {
      const std::string path = value();
      const nlohmann::json solution = read_solution_file(path);
      req.mesh = mesh_from_json(solution, path);
      req.mesh_degrees = mesh_degrees_from_json(solution, path);
    } else if (!a.empty() && a[0] == '-')
      throw InputError("unknown option '" + a + "' for solve; see 'lobatto help'");
    else if (req.problem.empty())
      req.problem = a;
    else
      throw InputError("solve takes one problem, got '" + req.problem + "' and '" + a + "'");
  }
  if (req.problem.empty()) throw InputError("solve needs a problem name; 'lobatto list' shows them");
  req.problem = resolve_problem(req.problem);  // a problem file: read and registered
  validate(req);
  if (plot || report) gnuplot::require();
  // The output folder last of the checks (a refused solve creates nothing), and before any work.
  check_output_folder(out);
  for (const auto& [file, want_folder] : {std::pair{"/solution.json", false}, std::pair{"/failed", true}}) {
    std::error_code ec;
    const auto st = std::filesystem::status(out + file, ec);
    if (std::filesystem::exists(st) && std::filesystem::is_directory(st) != want_folder)
      throw InputError("--out '" + out + "': " + out + file + " is " + (want_folder ? "a file" : "a folder") +
                       "; the solution could not be written there");
  }
  InterruptScope interrupt;  // Ctrl-C from here on stops the solve and keeps its last iterate
  SolveOutcome o;
  if (refine.tolerance > 0) {
    const RefineResult r = solve_refined(req, refine, [](const RefinePass& p) {
      std::fprintf(stderr, "refine pass %d: segments", p.pass);
      for (int n : p.segments) std::fprintf(stderr, " %d", n);
      for (const auto& d : p.degrees)  // a transcription of a degree per segment: their range
        std::fprintf(stderr, " (degree %d-%d)", *std::min_element(d.begin(), d.end()),
                     *std::max_element(d.begin(), d.end()));
      std::fprintf(stderr, ", %d variables, max segment error", p.variables);
      for (double e : p.max_error) std::fprintf(stderr, " %.2e", e);
      std::fprintf(stderr, ", objective %.10g, %s, %d iterations, %.2f s\n", p.objective,
                   to_string(p.status).c_str(), p.iterations, p.seconds);
    });
    std::fprintf(stderr, "refine: %s after %zu passes\n", r.met ? "tolerance met" : "tolerance NOT met",
                 r.passes.size());
    o = r.outcome;
  } else {
    o = solve(req);
  }
  print_summary(stdout, o);
  std::fflush(stdout);  // the summary is out before anything can fail in writing
  const std::string target = out + "/solution.json";
  const std::string written = write_solution_keeping_converged(o, out, force);
  if (written != target)
    std::printf("written        %s (kept the converged %s; --force overwrites it)\n", written.c_str(),
                target.c_str());
  else
    std::printf("written        %s\n", target.c_str());
  // The report of the solution written (DIR/failed's when a converged one was kept), with its own
  // plots: --plot as well would only draw the same figures twice.
  const std::string report_dir = std::filesystem::path(written).parent_path().string();
  if (plot && !(report && report_dir == out)) {
    std::fflush(stdout);
    if (list_written([&] { return plot_solution(written, out + "/plots"); }, "plotting failed: ") != 0)
      return 1;
  }
  if (report) {
    std::fflush(stdout);
    if (list_written([&] { return report_solution(report_dir); }, "the report failed: ") != 0) return 1;
  }
  return o.converged() ? 0 : 1;
}

}  // namespace

std::string summary_text(const SolveOutcome& o) {
  char* buffer = nullptr;
  size_t size = 0;
  std::FILE* f = open_memstream(&buffer, &size);
  if (!f) throw std::runtime_error("open_memstream failed");
  print_summary(f, o);
  std::fclose(f);
  std::string text(buffer, size);
  std::free(buffer);
  return text;
}

int run_command(const std::vector<std::string>& arguments) {
  std::vector<std::string> args = arguments;
  if (args.empty() || args[0] == "help" || args[0] == "--help" || args[0] == "-h") {
    std::fputs(kUsage, args.empty() ? stderr : stdout);
    return args.empty() ? 2 : 0;
  }
  const std::string cmd = args[0];
  args.erase(args.begin());
  if (cmd == "version" || cmd == "--version") {
    if (!args.empty()) throw InputError(cmd + " takes no arguments, got '" + args[0] + "'");
    std::printf("%s\n", version_line().c_str());
    return 0;
  }
  if (cmd == "list") {
    if (!args.empty()) throw InputError("list takes no arguments, got '" + args[0] + "'");
    return cmd_list();
  }
  if (cmd == "solve") return cmd_solve(args);
  if (cmd == "bench") return run_bench(args);
  if (cmd == "plot") return run_plot(args);
  if (cmd == "compare") return run_compare(args);
  if (cmd == "sweep") return run_sweep(args);
  if (cmd == "report") return run_report(args);
  throw InputError("unknown command '" + cmd +
                   "'; commands: list, solve, bench, plot, report, compare, sweep, version, help");
}

int run_cli(int argc, char** argv) {
  // Output to a closed pipe (`lobatto solve ... | head -1`) is an error of that write, not the
  // end of the process: the solve goes on and its files are written.
  std::signal(SIGPIPE, SIG_IGN);
  // Likewise a file-size limit (ulimit -f): the write fails with EFBIG and is reported, instead of
  // a kill that leaves a temporary file behind.
  std::signal(SIGXFSZ, SIG_IGN);
  try {
    return run_command(std::vector<std::string>(argv + 1, argv + argc));
  } catch (const InputError& e) {
    // Under mpirun every rank reads the same arguments and finds the same mistake: rank 0 says it.
    const char* rank = std::getenv("OMPI_COMM_WORLD_RANK");
    if (!rank) rank = std::getenv("PMI_RANK");
    if (!rank || std::string(rank) == "0") std::fprintf(stderr, "lobatto: %s\n", e.what());
    return 2;
  }
}

}  // namespace lobatto
