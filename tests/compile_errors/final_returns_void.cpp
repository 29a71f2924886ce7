// expect: final(name, g, lower, upper): g must return its value, one scalar
#include "framework/problem_registry.h"
using namespace lobatto;
Problem make() {
  Phase p("a", [](const auto* x, const auto* u, const auto&, auto* dx) { dx[0] = u[0] + x[0]; });
  p.states({{"x", -1, 1}}).controls({{"u", -1, 1}}).time(0, 1);
  p.final(
      "wrong", [](const auto* x, const auto&) { (void)x; }, 0, 0);
  Problem pr;
  pr.add(std::move(p));
  return pr;
}
