// `lobatto sweep PROBLEM --grid KEY=... [...]`: every point of a grid of problem settings, each
// solved in its own process (apps/sweep_point.h), warm-started from its nearest converged
// neighbour, resumable (apps/sweep_ledger.h); --jobs N on one machine (apps/sweep_local.h) or
// under mpirun (apps/sweep_mpi.h). See docs/sweeps.md.
#include <cstdio>
#include <string>
#include <vector>

#include "apps/sweep_local.h"
#include "apps/sweep_mpi.h"
#include "apps/sweep_plan.h"
#include "driver/arguments.h"
#include "driver/output_folder.h"
#include "framework/errors.h"
#include "framework/problem_file.h"

namespace lobatto {

namespace {

const char* kSweepUsage =
    R"(usage: lobatto sweep PROBLEM --grid KEY=V1,V2,... [--grid KEY=START:STOP:COUNT ...] [options]
  --grid KEY=V1,V2,...     a problem setting and its values; KEY=START:STOP:COUNT gives COUNT evenly
                           spaced values, both ends included (repeatable: the grid is the product)
  --case NAME              a preset of settings defined by the problem
  --set KEY=VALUE          a setting for every point (repeatable; not a grid key)
  --transcription NAME     trapezoid | hermite-simpson | gauss-lobatto-7 | radau (default: the problem's)
  --solver NAME            NLP back end (default: ipopt)
  --segments N[,N...]      segments for every phase, or one value per phase (N:D: of degree D, radau)
  --solver-option KEY=VALUE
                           passed to the back end, checked first (repeatable)
  --presolve NAME          ceres-feasibility before each solve
  --no-verify              skip re-integration of the solutions
  --refine TOL             refine each point's mesh until every segment's re-integration error <= TOL
  --refine-passes N        at most N re-solves per point when refining (default 6)
  --refine-objective TOL   also refine until the objective changes by <= TOL from pass to pass
  --no-warm-start          neighbours (and refinement passes) give their states and controls only,
                           not their multipliers; no bisection steps (docs/sweeps.md)
  --threads N              threads for each solve's derivative evaluations (default 1)
  --dense N                dense output samples a segment in each point's solution (default 10,
                           not the phases' own, so that a sweep's files stay small)
  --max-memory BYTES       the memory each point's NLP may take (default: what is available)
  --out DIR                where sweep.csv and points/<id>/ go (default: .); a rerun resumes
  --jobs N                 points solved at once, each in its own process (default: 1; not under mpirun)
exit codes: 0 every point converged, 1 some did not (or Ctrl-C), 2 bad input (nothing solved)
)";

}  // namespace

int run_sweep(const std::vector<std::string>& args) {
  SolveRequest base;
  std::vector<std::string> grid;
  std::string out = ".";
  int jobs = 1;
  bool jobs_given = false;
  RefineOptions refine;
  refine.tolerance = 0;  // off
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= args.size()) throw InputError(a + " needs a value");
      return args[++i];
    };
    // One flag a line, as in the other commands.
    // clang-format off
    if (apply_request_flag(a, value, base, refine)) continue;
    if (a == "--grid") grid.push_back(value());
    else if (a == "--out") out = value();
    else if (a == "--jobs") jobs = positive_integer(a, value()), jobs_given = true;
    else if (a == "--help") {
      std::fputs(kSweepUsage, stdout);
      return 0;
    } else if (!a.empty() && a[0] == '-') throw InputError("unknown option '" + a + "' for sweep; see 'lobatto sweep --help'");
    else if (base.problem.empty()) base.problem = a;
    else throw InputError("sweep takes one problem, got '" + base.problem + "' and '" + a + "'");
    // clang-format on
  }
  if (base.dense == 0) base.dense = 10;  // a lunar point at its phases' 250 writes 5.7 MB
  if (base.problem.empty()) throw InputError("sweep needs a problem name; 'lobatto list' shows them");
  base.problem = resolve_problem(base.problem);
  if (out.empty()) throw InputError("--out needs a folder name");
  base.solver_options.quiet = true;  // many solves at once: progress per point, not per iteration
  SweepPlan plan = make_plan(base, grid, out);
  plan.refine = refine;
  // Last of the checks, so a refused sweep creates no folder (under mpirun rank 0 checks --jobs first).
  if (!launched_by_mpi()) check_output_folder(out);
  return launched_by_mpi() ? run_sweep_mpi(plan, jobs, jobs_given) : run_sweep_local(plan, jobs);
}

}  // namespace lobatto
