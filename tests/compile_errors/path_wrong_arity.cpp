// expect: a path constraint takes (x, u, t) or (x, u, p, t) and returns its value
#include "framework/problem_registry.h"
using namespace lobatto;
Problem make() {
  Phase p("a", [](const auto* x, const auto* u, const auto&, auto* dx) { dx[0] = u[0] + x[0]; });
  p.path(
      "bad", [](const auto* x) { return x[0]; }, 0, 1);
  Problem pr;
  pr.add(std::move(p));
  return pr;
}
