// Ceres Solver back end: SQP (method=sqp, the default) or an augmented-Lagrangian method
// (method=al), whose subproblems are bound-constrained least squares solved by Ceres
// (Levenberg-Marquardt, sparse normal Cholesky). Exact sparse derivatives only. See the comment
// at the top of solvers/ceres_solver.cpp for the methods and their limits.
//
// Options (--solver-option KEY=VALUE):
//   method          sqp (filter line-search SQP, default) or al (augmented Lagrangian)
//   max_outer       al: multiplier/penalty updates (default 30); sqp: iterations (default 500)
//   max_inner       Ceres iterations per subproblem or QP (default 200)
//   constraint_tol  max |c| for convergence, scaled problem (default 1e-8)
//   dual_tol        max projected gradient of the Lagrangian for convergence (default 1e-6)
//   penalty0        al only: initial penalty rho (default 10)
//   qp_penalty      sqp only: the QP's penalty on its linearised rows, 1/regularisation (default 1e7)
//   objective       al only: model (default: Newton steps with the exact Hessian of the Lagrangian) or
//                   sqrt (Ceres's own Gauss-Newton on a square-root objective residual; slow)
#pragma once

#include "solvers/solver.h"

namespace lobatto {

class CeresSolver : public Solver {
 public:
  void check_options(const SolverOptions& options) const override;
  NlpResult solve(Nlp& nlp, const std::vector<double>& x0, const SolverOptions& options) override;
  // method=sqp: from the given multipliers rather than the least-squares estimate at x0 (the
  // bounds' are not used); method=al: as solve.
  bool takes_multipliers() const override { return true; }
  NlpResult solve_warm(Nlp& nlp, const NlpStart& start, const SolverOptions& options) override;
  std::string version() const override;
};

}  // namespace lobatto
