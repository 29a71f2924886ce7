// Algebraic variables (docs/constraints.md): the DAE x' = z, 0 = z^3 + z - u, declared as PSOPT
// and GPOPS-II declare one (z with the controls, the algebraic equation an equality path
// constraint), has the optimum of the equivalent ODE x' = z with u = z^3 + z eliminated, on
// every transcription: the equation holds wherever the dynamics are evaluated.
#include <gtest/gtest.h>

#include "driver/solve.h"
#include "tests/test_support.h"

using namespace lobatto;

namespace {

// minimise the integral of u^2 + x^2, x(0) = 0, x(1) = 1
Problem dae() {
  Phase p("arc", [](const auto*, const auto* u, const auto&, auto* dx) { dx[0] = u[1]; });
  p.states({{"x", -5, 5}}).controls({{"u", -20, 20}, {"z", -5, 5}}).time(0, 1).initial({0.0}).final({1.0});
  p.path(
      "algebraic", [](const auto*, const auto* u, const auto&) { return u[1] * u[1] * u[1] + u[1] - u[0]; },
      0, 0);
  p.integral_cost([](const auto* x, const auto* u, const auto&) { return u[0] * u[0] + x[0] * x[0]; });
  p.segments(12);
  Problem pr;
  pr.add(std::move(p));
  return pr;
}

Problem ode() {
  Phase p("arc", [](const auto*, const auto* u, const auto&, auto* dx) { dx[0] = u[0]; });
  p.states({{"x", -5, 5}}).controls({{"z", -5, 5}}).time(0, 1).initial({0.0}).final({1.0});
  p.integral_cost([](const auto* x, const auto* u, const auto&) {
    const auto v = u[0] * u[0] * u[0] + u[0];
    return v * v + x[0] * x[0];
  });
  p.segments(12);
  Problem pr;
  pr.add(std::move(p));
  return pr;
}

TEST(AlgebraicVariables, GiveTheOptimumOfTheEquivalentOde) {
  for (const char* transcription : {"trapezoid", "hermite-simpson", "gauss-lobatto-7", "radau"}) {
    const SolveOutcome a = test::solve_with(dae(), transcription);
    const SolveOutcome b = test::solve_with(ode(), transcription);
    ASSERT_EQ(a.result.status, SolveStatus::optimal) << transcription << ": " << a.result.message;
    ASSERT_EQ(b.result.status, SolveStatus::optimal) << transcription << ": " << b.result.message;
    EXPECT_NEAR(a.objective, b.objective, 1e-7 * b.objective) << transcription;
    EXPECT_GT(a.objective, 4.0) << transcription;  // above the x-free optimum, u = 2 throughout
    // and the algebraic equation holds at every point
    for (const auto& u : a.trajectory.phases[0].controls)
      EXPECT_NEAR(u[1] * u[1] * u[1] + u[1], u[0], 1e-8) << transcription;
  }
}

}  // namespace
