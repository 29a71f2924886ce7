// expect: dynamics take (x, u, t, dx) or (x, u, p, t, dx), writing dx
#include "framework/problem_registry.h"
using namespace lobatto;
Problem make() {
  Phase p("a", [](const auto* x, auto* dx) { dx[0] = x[0]; });
  Problem pr;
  pr.add(std::move(p));
  return pr;
}
