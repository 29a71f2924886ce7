// The NLP back ends by name (--solver): each registers itself from its own file with
// LOBATTO_REGISTER_SOLVER.
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "framework/named_registry.h"
#include "solvers/solver.h"

namespace lobatto {

using SolverFactory = std::function<std::unique_ptr<Solver>()>;
Registry<SolverFactory>& solver_registry();
// Throws InputError naming the registered back ends.
std::unique_ptr<Solver> make_solver(const std::string& name);

}  // namespace lobatto

#define LOBATTO_REGISTER_SOLVER(name, description, factory)     \
  static const bool LOBATTO_CONCAT(lobatto_solver_, __LINE__) = \
      ::lobatto::solver_registry().add(name, description, factory)
