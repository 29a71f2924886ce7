// Ipopt back end: exact sparse Jacobian and, by default, the exact sparse Hessian of the
// Lagrangian. Any Ipopt option passes through (checked against Ipopt's own registry first).
#pragma once

#include "solvers/solver.h"

namespace lobatto {

// What a warm start sets before the caller's options: Ipopt starts from the given multipliers,
// pushes neither them nor the point off their bounds (a nearby solution's active bounds stay
// near active), and starts its barrier parameter small, as near a solution it should.
inline const std::vector<std::pair<std::string, std::string>> kWarmStartOptions = {
    {"warm_start_init_point", "yes"},        {"mu_init", "1e-6"},
    {"warm_start_bound_push", "1e-9"},       {"warm_start_bound_frac", "1e-9"},
    {"warm_start_slack_bound_push", "1e-9"}, {"warm_start_slack_bound_frac", "1e-9"},
    {"warm_start_mult_bound_push", "1e-9"}};

class IpoptSolver : public Solver {
 public:
  void check_options(const SolverOptions& options) const override;
  NlpResult solve(Nlp& nlp, const std::vector<double>& x0, const SolverOptions& options) override;
  // With Ipopt's warm-start options (kWarmStartOptions, under any the caller gives).
  bool takes_multipliers() const override { return true; }
  NlpResult solve_warm(Nlp& nlp, const NlpStart& start, const SolverOptions& options) override;
  std::string version() const override;

 private:
  NlpResult solve_from(Nlp& nlp, const NlpStart& start, const SolverOptions& options, bool warm);
};

// The closest names to `name` among `candidates` (edit distance), for "did you mean" hints.
std::vector<std::string> closest_names(const std::string& name, const std::vector<std::string>& candidates,
                                       int how_many = 3);

}  // namespace lobatto
