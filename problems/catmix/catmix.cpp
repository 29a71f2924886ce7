// COPS catalyst mixing (Dolan, More & Munson, COPS 3.0, 2004; COPSBenchmark.jl catmix): a
// catalyst blend u in [0, 1] along a tubular reactor (length t in [0, 1]) drives
//   x1' = u (10 x2 - x1),  x2' = u (x1 - 10 x2) - (1 - u) x2,  x(0) = (1, 0),
// and the yield of the product, 1 - x1(1) - x2(1), is maximised: minimise -1 + x1(1) + x2(1).
// COPS: -4.80556e-2 for nh = 100 intervals of 3-point Gauss collocation (COPSBenchmark.jl; not
// the trapezoid), within 2e-6 of the converged -4.8055686e-2 (docs/library/catmix.md).
// The control is bang-singular-bang: the schemes with a control at the mesh points (trapezoid,
// Hermite-Simpson, gauss-lobatto-7) land below the continuous optimum on the singular arc.
#include "framework/errors.h"
#include "framework/problem_registry.h"

namespace lobatto {
namespace {

struct Catmix {
  template <class T>
  void operator()(const T* x, const T* u, const T&, T* dx) const {
    dx[0] = u[0] * (10.0 * x[1] - x[0]);
    dx[1] = u[0] * (x[0] - 10.0 * x[1]) - (1.0 - u[0]) * x[1];
  }
};

Problem make_catmix(const Settings&) {
  Phase phase("reactor", Catmix{});
  phase.states({{"x1", 0, 1}, {"x2", 0, 1}})
      .controls({{"u", 0, 1}})
      .time(0.0, 1.0)
      .initial({1, 0})
      .segments(100);
  Problem p;
  p.add(std::move(phase));
  p.minimize(endpoint_objective("-1 + x1(tf) + x2(tf)", [](const auto& e) {
    const auto* x = e.final_state(0);
    return -1.0 + x[0] + x[1];
  }));
  p.published_optimum(-4.80556e-2, "COPS 3.0 / COPSBenchmark.jl catmix, nh = 100: -4.80556e-2");
  return p;
}

ProblemInfo info() {
  ProblemInfo i;
  i.description = "COPS catalyst mixing: max yield 1 - x1(1) - x2(1) (COPS -4.80556e-2)";
  i.make = make_catmix;
  // Radau (controls inside the segments only) converges fast: 1.7e-6 on 40 segments. On the
  // singular arc Hermite-Simpson and gauss-lobatto-7 converge at first order (8e-4 on 60 and 6e-4
  // on 30 segments; from about 40 segments gauss-lobatto-7 stops at Ipopt's "acceptable"); the
  // trapezoid at second order, 1.1e-5 on 400.
  i.default_segments = {
      {"trapezoid", {400}}, {"hermite-simpson", {60}}, {"gauss-lobatto-7", {30}}, {"radau", {40}}};
  i.library = LibraryEntry{
      .relative = 5e-6,
      .relative_for = {{"trapezoid", 4e-5}, {"hermite-simpson", 2.5e-3}, {"gauss-lobatto-7", 2e-3}}};
  return i;
}

}  // namespace

LOBATTO_REGISTER_PROBLEM("catmix", "COPS catalyst mixing, bang-singular-bang control", info);

}  // namespace lobatto
