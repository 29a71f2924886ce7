// The back-end interface: solve an Nlp from a starting point with options.
#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "framework/nlp.h"

namespace lobatto {

// refinement_not_met is the driver's (driver/refine.h), never a back end's: the last pass solved
// to optimality and some segment's error was still above the refinement's tolerance.
enum class SolveStatus {
  optimal,
  acceptable,
  infeasible,
  iteration_limit,
  time_limit,
  interrupted,
  failed,
  refinement_not_met
};
std::string to_string(SolveStatus s);

struct SolverOptions {
  std::vector<std::pair<std::string, std::string>> values;  // key=value, in the order given
  bool quiet = false;
  // Called by the back end once an iteration with its iterate (the NLP's variables) and its
  // dual infeasibility: a non-empty answer stops the solve there, with status failed and the
  // answer in the message (the driver's watch for a solve stalled against a periodic time
  // window, driver/solve.h). Ipopt calls it; the other back ends do not.
  std::function<std::string(const double* x, double dual_infeasibility)> stop_early = nullptr;
};

struct NlpResult {
  SolveStatus status = SolveStatus::failed;
  std::string message;            // the back end's own words
  std::vector<double> x, lambda;  // last iterate and constraint multipliers
  // The multipliers of the variables' lower and upper bounds (Ipopt's z_L, z_U, both >= 0);
  // empty from a back end without them.
  std::vector<double> bound_lower, bound_upper;
  double objective = 0.0;
  double max_violation = 0.0;
  int iterations = 0;
  int function_evaluations = 0;  // constraint evaluations
  double wall_seconds = 0.0;
  double eval_seconds = 0.0;        // inside NLP function and derivative evaluations
  double derivative_seconds = 0.0;  // of which Jacobian and Hessian evaluations
  // The back end's own linear algebra, CPU seconds from its timing statistics (Ipopt's): its
  // linear solves with the KKT matrix but the back solves (forming, ordering and factorising
  // it), and the back solves; 0 from a back end that does not report them.
  double factorization_seconds = 0.0;
  double backsolve_seconds = 0.0;
  // Every option of the back end in force for this solve, defaults included, as text (recorded in
  // solution.json's provenance, so that a solve can be repeated exactly).
  std::map<std::string, std::string> options_in_force;
};

// The evaluations are compiled for this machine (-march=native), the back ends by Debian for
// baseline x86-64 (SSE2): returning into their code with the upper halves of the vector registers
// in use makes their SSE instructions pay a transition penalty (docs/solvers.md), so every back
// end's callbacks clear them on the way out.
inline void clear_upper_vector_state() {
#ifdef __AVX__
  __builtin_ia32_vzeroupper();
#endif
}

// A starting point with multipliers, for a warm start (framework/multipliers.h carries them
// from a solution): the rows' (Ipopt's sign, L = f + lambda^T g) and the bounds' (both >= 0).
struct NlpStart {
  std::vector<double> x, lambda, bound_lower, bound_upper;
};

class Solver {
 public:
  virtual ~Solver() = default;
  // Throws InputError for an unknown option or a bad value, naming the valid ones.
  virtual void check_options(const SolverOptions& options) const = 0;
  virtual NlpResult solve(Nlp& nlp, const std::vector<double>& x0, const SolverOptions& options) = 0;
  // A warm start: a back end that can start from multipliers overrides both (Ipopt, Ceres); the
  // default solves from the point alone.
  virtual bool takes_multipliers() const { return false; }
  virtual NlpResult solve_warm(Nlp& nlp, const NlpStart& start, const SolverOptions& options) {
    return solve(nlp, start.x, options);
  }
  // The version of the library behind the back end (e.g. "3.11.9"); "" when it has none.
  virtual std::string version() const { return ""; }
};

}  // namespace lobatto
