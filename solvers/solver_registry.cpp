#include "solvers/solver_registry.h"

namespace lobatto {

Registry<SolverFactory>& solver_registry() {
  static Registry<SolverFactory> r;
  return r;
}

std::unique_ptr<Solver> make_solver(const std::string& name) {
  return solver_registry().get("solver", name).factory();
}

}  // namespace lobatto
