#include "framework/problem_registry.h"

namespace lobatto {

Registry<ProblemFactory>& problem_registry() {
  static Registry<ProblemFactory> r;
  return r;
}

ProblemInfo find_problem(const std::string& name) {
  ProblemInfo info = problem_registry().get("problem", name).factory();
  info.name = name;
  return info;
}

}  // namespace lobatto
