// Plain numbers in callbacks: integer and double constants in arithmetic with the dual numbers
// (`2 * x[0]`, `x[0] / 2`, `1 - u[0]`), comparisons with them, and `dx[i] = {}` for a zero
// derivative; and the shorter forms of the signatures (a link and a boundary() without p).
// Bryson-Denham written that way, split in two phases at t = 1/2, still reaches J* = 4 / (9 l).
#include <gtest/gtest.h>

#include "driver/solve.h"
#include "tests/test_support.h"

using namespace lobatto;

namespace {

Problem integer_bryson_denham(double l) {
  auto dynamics = [](const auto* x, const auto* u, const auto&, auto* dx) {
    dx[0] = 2 * x[1] / 2;         // int * dual, dual / int
    dx[1] = u[0] * 1 + 0 * u[0];  // dual * int, int * dual
    dx[2] = {};                   // a zero derivative: a constant state
  };
  auto arc = [&](const std::string& name) {
    Phase p(name, dynamics);
    p.states({{"x", -10, l}, {"v", -10, 10}, {"c", -1, 1}})
        .controls({{"u", -100, 100}})
        .path(
            "x limit", [](auto x, auto, auto) { return x[0] + 0; }, -kInf, l)
        .integral_cost([](auto, auto u, auto) { return u[0] * u[0] / 2; })
        .segments(15);
    return p;
  };
  Phase first = arc("first"), second = arc("second");
  first.time(0, 0.5).initial({0, 1, 0});
  second.time(0.5, 1).final_state("x", 0);
  // A boundary() function without p, with a comparison against an int.
  second.boundary(
      "v turns round",
      [](const auto* x0, const auto&, const auto* xf, const auto&) {
        return x0[1] < 0 ? xf[1] + 1 : xf[1] + 1 - 0 * x0[1];
      },
      0, 0);
  Problem p;
  p.add(std::move(first)).add(std::move(second));
  // A link without p: (xa, ta, xb, tb, out).
  p.link("first", "second", "junction", 3,
         [](const auto* xa, const auto&, const auto* xb, const auto&, auto* out) {
           for (int i = 0; i < 3; ++i) out[i] = xb[i] - xa[i];
         },
         {0, 0, 0}, {0, 0, 0});
  p.minimize(integral_costs_only());
  return p;
}

TEST(CallbackConstants, IntegersAndZeroDerivativesWork) {
  const double l = 1.0 / 9.0;
  for (const char* transcription : {"hermite-simpson", "gauss-lobatto-7", "radau"}) {
    const SolveOutcome o = test::solve_with(integer_bryson_denham(l), transcription);
    ASSERT_EQ(o.result.status, SolveStatus::optimal) << transcription << ": " << o.result.message;
    EXPECT_NEAR(o.objective, 4.0 / (9.0 * l), 1e-4) << transcription;
    EXPECT_NEAR(o.trajectory.phases[1].states.back()[1], -1.0, 1e-8) << transcription;
  }
}

}  // namespace
