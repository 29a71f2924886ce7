// Integral (isoperimetric) constraints, Phase::integral_constraint: minimise the integral of u^2
// for x' = u, x(0) = x(1) = 0, with the integral of x fixed at 1. The optimum is x = 6 t (1 - t),
// u = 6 (1 - 2t), J = 12; the constraint's multiplier enters the Hamiltonian, which is constant
// only with it. Exact derivatives are checked against finite differences on every transcription.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "driver/solve.h"
#include "framework/errors.h"
#include "tests/derivative_check.h"
#include "tests/test_support.h"
#include "transcriptions/transcription_registry.h"

using namespace lobatto;

namespace {

Problem area_problem(double area = 1.0) {
  Phase p("arc", [](const auto*, const auto* u, const auto&, auto* dx) { dx[0] = u[0]; });
  p.states({{"x", -10, 10}})
      .controls({{"u", -20, 20}})
      .time(0, 1)
      .initial({0.0})
      .final({0.0})
      .integral_cost([](const auto*, const auto* u, const auto&) { return u[0] * u[0]; })
      .integral_constraint(
          "area", [](const auto* x, const auto*, const auto&) { return x[0]; }, area, area)
      .segments(16);
  Problem pr;
  pr.add(std::move(p));
  return pr;
}

TEST(IntegralConstraints, ReachTheIsoperimetricOptimumOnEveryTranscription) {
  for (const char* transcription : {"trapezoid", "hermite-simpson", "gauss-lobatto-7", "radau"}) {
    const SolveOutcome o = test::solve_with(area_problem(), transcription);
    ASSERT_EQ(o.result.status, SolveStatus::optimal) << transcription << ": " << o.result.message;
    // The trapezoid's quadrature of x is second order (16 segments: 12 (1 + O(h^2))); the others
    // integrate the quadratic x exactly.
    const double tolerance = std::string(transcription) == "trapezoid" ? 2e-2 : 1e-6;
    EXPECT_NEAR(o.objective, 12.0, tolerance * 12.0) << transcription;
    const PhaseTrajectory& ph = o.trajectory.phases[0];
    for (int k = 0; k < ph.size(); ++k) {
      const double t = ph.time[k];
      if (!ph.states[k].empty()) {
        EXPECT_NEAR(ph.states[k][0], 6 * t * (1 - t), 3 * tolerance) << transcription;
      }
    }
    // The multiplier is reported by name, and it is not zero: the constraint binds.
    const auto it = std::find_if(o.multipliers.begin(), o.multipliers.end(),
                                 [](const auto& m) { return m.name == "arc: integral 'area'"; });
    ASSERT_NE(it, o.multipliers.end()) << transcription;
    EXPECT_GT(std::abs(it->value), 1.0) << transcription;
  }
}

TEST(IntegralConstraints, MoveTheOptimumWithTheirBound) {
  // J scales with the area squared: 12 a^2.
  const SolveOutcome o = test::solve_with(area_problem(0.5), "hermite-simpson");
  ASSERT_EQ(o.result.status, SolveStatus::optimal) << o.result.message;
  EXPECT_NEAR(o.objective, 3.0, 1e-6);
}

TEST(IntegralConstraints, EnterTheHamiltonianThroughTheirMultiplier) {
  // H = u^2 + nu x + lambda u is constant along the optimum (autonomous); without nu x it would be
  // -u^2, which runs from -36 to 0.
  const SolveOutcome o = test::solve_with(area_problem(), "radau");
  ASSERT_EQ(o.result.status, SolveStatus::optimal) << o.result.message;
  const auto& H = o.trajectory.phases[0].hamiltonian;
  ASSERT_FALSE(H.empty());
  const auto [lo, hi] = std::minmax_element(H.begin(), H.end());
  EXPECT_LT(*hi - *lo, 1e-4 * std::max(1.0, std::abs(*lo)));
}

TEST(IntegralConstraints, HaveExactDerivatives) {
  for (const char* transcription : {"trapezoid", "hermite-simpson", "gauss-lobatto-7", "radau"}) {
    Problem pr = area_problem();
    // A nonlinear integrand of every input, and free times, so that every term is exercised.
    pr.phase(0)
        .integral_constraint(
            "mixed",
            [](const auto* x, const auto* u, const auto& t) {
              using std::sin;
              return x[0] * x[0] * u[0] + sin(t * u[0]);
            },
            -5, 5)
        .final_time(0.5, 2, 1)
        .segments(3);
    auto nlp = make_transcription(transcription)->transcribe(pr);
    test::expect_derivatives_match_finite_differences(*nlp, std::string("integral/") + transcription);
  }
}

TEST(IntegralConstraints, WithCrossedBoundsAreRefused) {
  Phase p("arc", [](const auto*, const auto* u, const auto&, auto* dx) { dx[0] = u[0]; });
  p.states({{"x", -1, 1}}).controls({{"u", -1, 1}}).time(0, 1);
  p.integral_constraint(
      "area", [](const auto* x, const auto*, const auto&) { return x[0]; }, 2, 1);
  EXPECT_EQ(test::error_adding(p),
            "phase 'arc': constraint 'area' has bounds [2, 1]: the lower bound must not be above the upper");
}

}  // namespace
