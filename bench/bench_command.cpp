// `lobatto bench`: derivative-evaluation cost per segment and whole-solve times, per problem
// and transcription. Medians over --repeat runs (the machines are noisy), min and max beside.
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "driver/arguments.h"
#include "driver/csv_field.h"
#include "driver/output_folder.h"
#include "driver/solution_io.h"
#include "driver/solve.h"
#include "framework/errors.h"
#include "framework/parallel_for.h"
#include "framework/problem_file.h"
#include "framework/scaling.h"

namespace lobatto {

namespace {

using Clock = std::chrono::steady_clock;

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> r;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ','))
    if (!item.empty()) r.push_back(item);
  return r;
}

// The process's peak resident set so far (getrusage): rows run in one process, so a row's
// figure is the largest of it and every row before it.
double peak_rss_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024.0;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Median over `repeat` batches of the time of one call of f, in µs; a batch lasts about 20 ms.
template <class F>
double microseconds_per_call(F&& f, int repeat) {
  int calls = 1;
  for (;;) {  // size the batch
    const auto t = Clock::now();
    for (int i = 0; i < calls; ++i) f();
    if (std::chrono::duration<double>(Clock::now() - t).count() > 0.02 || calls > (1 << 24)) break;
    calls *= 2;
  }
  std::vector<double> us;
  for (int r = 0; r < std::max(repeat, 3); ++r) {
    const auto t = Clock::now();
    for (int i = 0; i < calls; ++i) f();
    us.push_back(1e6 * std::chrono::duration<double>(Clock::now() - t).count() / calls);
  }
  return median(us);
}

// One phase's dynamics at the middle point of the guess: the cost of a value, a Jacobian and
// all second derivatives (what a transcription asks for at every point).
struct PointCost {
  std::string phase;
  int inputs = 0, outputs = 0;
  double value_us = 0, jacobian_us = 0, hessians_us = 0;
};

std::vector<PointCost> point_costs(const Problem& pr, const Trajectory& guess, int repeat) {
  std::vector<PointCost> r;
  const int np = static_cast<int>(pr.parameters().size());
  for (int ip = 0; ip < pr.num_phases(); ++ip) {
    const auto fn = pr.phase(ip).dynamics(np);
    const PhaseTrajectory& pt = guess.phases[ip];
    const int k = static_cast<int>(pt.time.size()) / 2;
    std::vector<double> z = pt.states[k];
    z.insert(z.end(), pt.controls[k].begin(), pt.controls[k].end());
    for (int q = 0; q < np; ++q)
      z.push_back(q < static_cast<int>(guess.parameters.size()) ? guess.parameters[q] : 0.0);
    z.push_back(pt.time[k]);
    const int n = fn->inputs(), m = fn->outputs();
    if (static_cast<int>(z.size()) != n) continue;
    std::vector<double> out(m), J(m * n), H(m * fn->packed_size());
    PointCost c{pr.phase(ip).name(), n, m};
    c.value_us = microseconds_per_call([&] { fn->value(z.data(), out.data()); }, repeat);
    c.jacobian_us = microseconds_per_call([&] { fn->jacobian(z.data(), out.data(), J.data()); }, repeat);
    c.hessians_us =
        microseconds_per_call([&] { fn->hessians_packed(z.data(), out.data(), J.data(), H.data()); }, repeat);
    r.push_back(c);
  }
  return r;
}

// The problems of the library of published problems (framework/library_entry.h), by name.
std::vector<std::string> library_problems() {
  std::vector<std::string> names;
  for (const auto* e : problem_registry().list())
    if (e->factory().library) names.push_back(e->name);
  return names;
}

// "yes" or "no" for a library problem solved on its default mesh (its LibraryEntry's bound on
// the error to its published optimum), "" otherwise.
std::string library_verdict(const std::string& problem, const std::string& transcription,
                            const SolveOutcome& o) {
  const auto entry = find_problem(problem).library;
  const auto pub = o.problem.published_value();
  if (!entry || !pub || !o.request.segments.empty() || !o.request.case_name.empty()) return "";
  return o.converged() && entry->reached(o.objective, *pub, transcription) ? "yes" : "no";
}

const char* kBenchUsage = R"(usage: lobatto bench [options]
  --problems a,b|all       problems (default: orbit-raising); all: the library of published
                           problems (docs/problem-library.md), each on its default mesh
  --transcriptions a,b     transcriptions (default: all)
  --solvers a,b            back ends (default: ipopt); a back end may carry its own options,
                           NAME:KEY=VALUE[:KEY=VALUE...], e.g. ceres:method=al, so that one
                           run compares variants of a back end
  --case NAME              a case of the problems (e.g. A for lunar-transfer)
  --solver-option K=V      passed to every back end of the run (repeatable)
  --segments N             segments per phase (default: the problem's default mesh)
  --repeat N               repetitions of each measurement (default: 5)
  --threads N              threads for the per-point evaluations (default 1; 0: all)
  --out DIR                write bench.csv, points.csv and bench.md there
The second table is each phase's dynamics at one point of the guess: a value, a Jacobian and
all second derivatives (µs per call), the work a transcription does at every point.
)";

}  // namespace

int run_bench(const std::vector<std::string>& args) {
  std::vector<std::string> problems = {"orbit-raising"}, transcriptions, solvers = {"ipopt"};
  int segments = 0, repeat = 5, threads = 1;  // segments 0: each problem's default mesh
  std::string case_name;
  std::vector<std::pair<std::string, std::string>> solver_options;
  std::string out;
  for (const auto* e : transcription_registry().list()) transcriptions.push_back(e->name);
  for (size_t i = 0; i < args.size(); ++i) {
    auto value = [&]() -> std::string {
      if (i + 1 >= args.size()) throw InputError(args[i] + " needs a value");
      return args[++i];
    };
    const std::string& a = args[i];
    if (a == "--problems")
      problems = split(value());
    else if (a == "--transcriptions")
      transcriptions = split(value());
    else if (a == "--solvers")
      solvers = split(value());
    else if (a == "--segments")
      segments = positive_integer(a, value());
    else if (a == "--case")
      case_name = value();
    else if (a == "--solver-option")
      solver_options.push_back(key_value(a, value()));
    else if (a == "--repeat")
      repeat = positive_integer(a, value());
    else if (a == "--out")
      out = value();
    else if (a == "--threads")
      threads = thread_count(a, value());
    else if (a == "--help") {
      std::fputs(kBenchUsage, stdout);
      return 0;
    } else
      throw InputError("unknown option '" + a + "' for bench; see 'lobatto bench --help'");
  }
  if (problems == std::vector<std::string>{"all"}) problems = library_problems();
  for (auto& p : problems) p = resolve_problem(p);  // problem files read and registered
  for (const auto& p : problems) find_problem(p);
  for (const auto& t : transcriptions) make_transcription(t);
  // NAME[:KEY=VALUE...]: the back end and the options of its rows, checked before any solve.
  struct SolverSpec {
    std::string name;
    std::vector<std::pair<std::string, std::string>> options;
  };
  std::vector<SolverSpec> specs;
  for (const auto& s : solvers) {
    SolverSpec spec;
    std::istringstream parts(s);
    std::getline(parts, spec.name, ':');
    for (std::string kv; std::getline(parts, kv, ':');)
      spec.options.push_back(key_value("--solvers " + s, kv));
    SolverOptions check;
    check.values = solver_options;
    check.values.insert(check.values.end(), spec.options.begin(), spec.options.end());
    make_solver(spec.name)->check_options(check);
    specs.push_back(std::move(spec));
  }
  if (!out.empty()) check_output_folder(out);  // before any solve, after every other check

  std::ostringstream csv, md;
  csv << "problem,case,transcription,solver,algorithm,segments,variables,constraints,jacobian_nonzeros,"
         "jacobian_us_per_segment,hessian_us_per_segment,status,objective,relative_error,iterations,"
         "function_evaluations,median_s,min_s,max_s,eval_share,derivative_share,peak_rss_mb,threads,"
         "within_library_tolerance,factorization_share,backsolve_share\n";
  md << "| problem | transcription | solver (algorithm) | segments | NLP vars / cons / jac nnz | Jacobian "
        "µs/seg | "
        "Hessian µs/seg | status | objective | rel. error | iterations | evaluations | median s (min–max) | "
        "eval share | derivative share | factorisation share | back-solve share | peak RSS MB | within "
        "library "
        "tolerance |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  std::ostringstream points_csv, points_md;
  points_csv << "problem,case,phase,inputs,outputs,value_us,jacobian_us,hessians_us\n";
  points_md
      << "| problem | phase | inputs → outputs | value µs | Jacobian µs (× value) | second derivatives µs "
         "(× value) |\n|---|---|---|---|---|---|\n";
  for (const auto& problem : problems)
    for (const auto& tname : transcriptions) {
      SolveRequest req;
      req.problem = problem;
      req.transcription = tname;
      req.case_name = case_name;
      if (segments > 0) req.segments = {segments};
      req.verify = false;
      req.threads = threads;
      req.solver_options.quiet = true;
      Problem pr = build_problem(req);
      auto nlp = make_transcription(tname)->transcribe(pr);
      nlp->threads = threads;
      int total_segments = 0;
      std::string mesh;
      for (int s : nlp->segments())
        total_segments += s, mesh += (mesh.empty() ? "" : "+") + std::to_string(s);
      const auto x0 = nlp->initial_point();
      if (tname == transcriptions.front())
        for (const PointCost& c : point_costs(pr, nlp->trajectory(x0.data()), repeat)) {
          char line[512];
          std::snprintf(line, sizeof line, "%s,%s,%s,%d,%d,%.4f,%.4f,%.4f\n", csv_field(problem).c_str(),
                        csv_field(case_name).c_str(), csv_field(c.phase).c_str(), c.inputs, c.outputs,
                        c.value_us, c.jacobian_us, c.hessians_us);
          points_csv << line;
          std::snprintf(line, sizeof line, "| %s%s | %s | %d → %d | %.3f | %.2f (%.0f) | %.2f (%.0f) |\n",
                        problem.c_str(), case_name.empty() ? "" : (" " + case_name).c_str(), c.phase.c_str(),
                        c.inputs, c.outputs, c.value_us, c.jacobian_us, c.jacobian_us / c.value_us,
                        c.hessians_us, c.hessians_us / c.value_us);
          points_md << line;
        }
      std::vector<double> jac(nlp->jacobian_nonzeros()), hess(nlp->hessian_nonzeros()),
          lambda(nlp->num_constraints(), 1.0);
      std::vector<double> tj, th;
      for (int r = 0; r < std::max(repeat, 3); ++r) {
        auto t = Clock::now();
        nlp->jacobian(x0.data(), jac.data());
        tj.push_back(std::chrono::duration<double>(Clock::now() - t).count());
        t = Clock::now();
        nlp->hessian(x0.data(), 1.0, lambda.data(), hess.data());
        th.push_back(std::chrono::duration<double>(Clock::now() - t).count());
      }
      const double jus = 1e6 * median(tj) / total_segments, hus = 1e6 * median(th) / total_segments;
      for (const auto& spec : specs) {
        const std::string& sname = spec.name;
        req.solver = sname;
        req.solver_options.values = solver_options;
        req.solver_options.values.insert(req.solver_options.values.end(), spec.options.begin(),
                                         spec.options.end());
        std::string algorithm = sname == "ipopt"   ? "interior point, exact Hessian"
                                : sname == "nlopt" ? "LD_SLSQP"
                                : sname == "ceres" ? "SQP with filter line search"
                                                   : sname;
        for (const auto& [k, v] : req.solver_options.values)
          if (sname == "ceres" && k == "method")
            algorithm = v == "al" ? "augmented Lagrangian" : "SQP with filter line search";
          else if (k == "algorithm" || k == "hessian" || k == "objective")
            algorithm = k + "=" + v;
        // Per run: the shares are medians too (of the wall time; the back end's own are CPU seconds).
        std::vector<double> wall, eval_share, derivative_share, factorization_share, backsolve_share;
        SolveOutcome last;
        std::string failure;
        try {  // one failing row does not stop the others; its status says why
          for (int r = 0; r < repeat; ++r) {
            last = solve(req);
            const double w = last.result.wall_seconds;
            wall.push_back(w);
            eval_share.push_back(w > 0 ? last.result.eval_seconds / w : 0);
            derivative_share.push_back(w > 0 ? last.result.derivative_seconds / w : 0);
            factorization_share.push_back(w > 0 ? last.result.factorization_seconds / w : 0);
            backsolve_share.push_back(w > 0 ? last.result.backsolve_seconds / w : 0);
          }
        } catch (const std::exception& e) {
          failure = e.what();
        }
        char line[2048];
        if (!failure.empty()) {
          for (char& c : failure)
            if (c == '|' || c == '\n') c = ' ';
          std::snprintf(line, sizeof line, "%s,%s,%s,%s,%s,%s,,,,%.2f,%.2f,%s,,,,,,,,,,%.0f,%d,,,\n",
                        csv_field(problem).c_str(), csv_field(case_name).c_str(), csv_field(tname).c_str(),
                        csv_field(sname).c_str(), csv_field(algorithm).c_str(), csv_field(mesh).c_str(), jus,
                        hus, csv_field("error: " + failure).c_str(), peak_rss_mb(), resolve_threads(threads));
          csv << line;
          std::snprintf(line, sizeof line,
                        "| %s | %s | %s (%s) | %s | | %.1f | %.1f | error: %s | | | | | | | | | | %.0f | |\n",
                        problem.c_str(), tname.c_str(), sname.c_str(), algorithm.c_str(), mesh.c_str(), jus,
                        hus, failure.c_str(), peak_rss_mb());
          md << line;
          std::fprintf(stderr, "bench: %s %s %s failed: %s\n", problem.c_str(), tname.c_str(), sname.c_str(),
                       failure.c_str());
          continue;
        }
        const double med = median(wall);
        const auto pub = last.problem.published_value();
        // A library problem's row is compared with its reference for this transcription.
        const auto entry = find_problem(problem).library;
        const double ref = pub && entry ? entry->reference(tname, *pub) : pub ? *pub : NAN;
        const double rel = pub ? std::abs(last.objective - ref) / std::abs(ref) : NAN;
        const double es = median(eval_share), ds = median(derivative_share);
        const double fs = median(factorization_share), bs = median(backsolve_share);
        const std::string within = library_verdict(problem, tname, last);
        const auto [mn, mx] = std::minmax_element(wall.begin(), wall.end());
        std::snprintf(line, sizeof line,
                      "%s,%s,%s,%s,%s,%s,%d,%d,%d,%.2f,%.2f,%s,%.10g,%.3e,%d,%d,%.4f,%.4f,%.4f,%.3f,%.3f,%."
                      "0f,%d,%s,%.3f,%.3f\n",
                      csv_field(problem).c_str(), csv_field(case_name).c_str(), csv_field(tname).c_str(),
                      csv_field(sname).c_str(), csv_field(algorithm).c_str(), csv_field(mesh).c_str(),
                      last.variables, last.constraints, last.jacobian_nonzeros, jus, hus,
                      csv_field(to_string(last.result.status)).c_str(), last.objective, rel,
                      last.result.iterations, last.result.function_evaluations, med, *mn, *mx, es, ds,
                      peak_rss_mb(), resolve_threads(threads), within.c_str(), fs, bs);
        csv << line;
        std::snprintf(
            line, sizeof line,
            "| %s%s | %s | %s (%s) | %s | %d / %d / %d | %.1f | %.1f | %s | %.8g | %.1e | %d | %d | "
            "%.3f (%.3f–%.3f) | %.0f%% | %.0f%% | %.0f%% | %.0f%% | %.0f | %s |\n",
            problem.c_str(), case_name.empty() ? "" : (" " + case_name).c_str(), tname.c_str(), sname.c_str(),
            algorithm.c_str(), mesh.c_str(), last.variables, last.constraints, last.jacobian_nonzeros, jus,
            hus, to_string(last.result.status).c_str(), last.objective, rel, last.result.iterations,
            last.result.function_evaluations, med, *mn, *mx, 100 * es, 100 * ds, 100 * fs, 100 * bs,
            peak_rss_mb(), within.c_str());
        md << line;
        std::fprintf(stderr, "bench: %s %s %s done (median %.3f s)\n", problem.c_str(), tname.c_str(),
                     sname.c_str(), med);
      }
    }
  std::fputs(md.str().c_str(), stdout);
  std::fputs(("\n" + points_md.str()).c_str(), stdout);
  if (!out.empty()) {
    OutputSet set(out, "bench.files.json", "lobatto bench");
    set.add("bench.csv", csv.str());
    set.add("points.csv", points_csv.str());
    set.add("bench.md", "Medians over " + std::to_string(repeat) + " runs, " +
                            std::to_string(resolve_threads(threads)) + " evaluation thread(s).\n\n" +
                            md.str() +
                            "\nPer point (each phase's dynamics at the middle of the guess, one "
                            "thread):\n\n" +
                            points_md.str());
    set.commit();
  }
  return 0;
}

}  // namespace lobatto
