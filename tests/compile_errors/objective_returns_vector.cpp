// expect: endpoint_objective(description, f): f must return its value, one scalar
#include <vector>

#include "framework/problem_registry.h"
using namespace lobatto;
Objective make() {
  return endpoint_objective("bad", [](const auto& e) { return std::vector<double>{e.final_time(0)}; });
}
