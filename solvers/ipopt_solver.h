// Ipopt back end: exact sparse Jacobian and, by default, the exact sparse Hessian of the
// Lagrangian. Any Ipopt option passes through (checked against Ipopt's own registry first).
#pragma once

#include "solvers/solver.h"

namespace lobatto {

class IpoptSolver : public Solver {
 public:
  void check_options(const SolverOptions& options) const override;
  NlpResult solve(Nlp& nlp, const std::vector<double>& x0, const SolverOptions& options) override;
  std::string version() const override;
};

// The closest names to `name` among `candidates` (edit distance), for "did you mean" hints.
std::vector<std::string> closest_names(const std::string& name, const std::vector<std::string>& candidates,
                                       int how_many = 3);

}  // namespace lobatto
