// expect: link(from, to, name, outputs, f, lower, upper): f takes (xa, ta, xb, tb, out) or (xa, ta, xb, tb,
// p, out)
#include "framework/problem_registry.h"
using namespace lobatto;
Problem make() {
  Problem pr;
  pr.add(Phase("a", [](const auto* x, const auto*, const auto&, auto* dx) { dx[0] = x[0]; }));
  pr.add(Phase("b", [](const auto* x, const auto*, const auto&, auto* dx) { dx[0] = x[0]; }));
  pr.link("a", "b", "bad", 1, [](const auto* xa, const auto* xb, auto* out) { out[0] = xb[0] - xa[0]; }, {0},
          {0});
  return pr;
}
