// COPS hanging chain (Dolan, More & Munson, COPS 3.0, 2004; COPSBenchmark.jl chain): a chain of
// length L = 4 hangs between heights a = 1 and b = 3 over t in [0, 1]; its height x, slope u,
//   x' = u,  x(0) = a,  x(1) = b,
// minimise the potential energy, the integral of x sqrt(1 + u^2), subject to the isoperimetric
// constraint that the integral of sqrt(1 + u^2) (the length) is L.
// The optimum is the catenary's, 5.0684801110 in closed form (docs/library/hanging-chain.md).
// COPSBenchmark.jl lists 5.06891 for chain_model(800), which is nh = (800 - 4) / 4 = 199
// trapezoidal intervals: lobatto's trapezoid on 199 segments gives 5.068920863.
#include "framework/problem_registry.h"

namespace lobatto {
namespace {

constexpr double a = 1.0, b = 3.0, L = 4.0;

Problem make_chain(const Settings&) {
  Phase phase("chain", [](const auto*, const auto* u, const auto&, auto* dx) { dx[0] = u[0]; });
  phase.states({{"x", -10, 10}})
      .controls({{"u", -50, 50}})
      .time(0.0, 1.0)
      .initial({a})
      .final({b})
      .integral_cost([](const auto* x, const auto* u, const auto&) { return x[0] * sqrt(1.0 + u[0] * u[0]); })
      .integral_constraint(
          "length", [](const auto*, const auto* u, const auto&) { return sqrt(1.0 + u[0] * u[0]); }, L, L);
  // COPS's guess: the parabola x = 4 |b - a| t (t/2 - 1/4) + a, through both ends.
  PhaseTrajectory guess;
  guess.state_names = {"x"};
  guess.control_names = {"u"};
  for (int k = 0; k <= 20; ++k) {
    const double t = k / 20.0;
    guess.time.push_back(t);
    guess.states.push_back({4.0 * (b - a) * t * (0.5 * t - 0.25) + a});
    guess.controls.push_back({4.0 * (b - a) * (t - 0.25)});
  }
  phase.guess(guess);
  Problem p;
  p.add(std::move(phase));
  p.published_optimum(5.0684801110,
                      "closed form: the catenary through (0, 1) and (1, 3) of length 4 (COPS 3.0 "
                      "chain; COPSBenchmark.jl lists 5.06891 for 199 trapezoidal intervals)");
  return p;
}

ProblemInfo info() {
  ProblemInfo i;
  i.description = "COPS hanging chain: min potential energy at fixed length (the catenary, 5.0684801)";
  i.make = make_chain;
  // On coarse meshes every scheme but the trapezoid lands below the catenary (its quadrature of
  // the length exceeds the traced curve's): the meshes are where that has gone; the convergence
  // is in docs/library/hanging-chain.md.
  i.default_segments = {
      {"trapezoid", {800}}, {"hermite-simpson", {320}}, {"gauss-lobatto-7", {120}}, {"radau", {20}}};
  i.library = LibraryEntry{.relative = 1e-8,
                           .relative_for = {{"trapezoid", 3e-5},  // second order: 8.7e-6 on 800 segments
                                            {"hermite-simpson", 1e-7}}};
  return i;
}

}  // namespace

LOBATTO_REGISTER_PROBLEM("hanging-chain", "COPS hanging chain, an isoperimetric constraint", info);

}  // namespace lobatto
