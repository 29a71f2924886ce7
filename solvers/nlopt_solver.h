// NLopt back end (NLopt 2.7): SLSQP by default, or any NLopt algorithm that can take the
// problem's constraints (AUGLAG with an LBFGS or MMA local optimizer, COBYLA, ...). Exact
// gradients from the sparse Jacobian, filled into the dense arrays NLopt wants: this back end
// is meant for small meshes (SLSQP itself is dense, O(n^3) per iteration).
//
// Options (--solver-option KEY=VALUE):
//   algorithm       slsqp (default) | auglag | any NLopt name, e.g. LD_SLSQP, LD_AUGLAG_EQ, LN_COBYLA
//   local           lbfgs (default) | mma: the local optimizer of an AUGLAG algorithm
//   constraint_tol  absolute tolerance of every constraint row (default 1e-8, scaled problem)
//   xtol_rel        default 1e-10      ftol_rel   default 1e-12
//   maxeval         default 5000       maxtime    seconds, default 0 (none)
#pragma once

#include "solvers/solver.h"

namespace lobatto {

class NloptSolver : public Solver {
 public:
  void check_options(const SolverOptions& options) const override;
  NlpResult solve(Nlp& nlp, const std::vector<double>& x0, const SolverOptions& options) override;
  std::string version() const override;
};

}  // namespace lobatto
