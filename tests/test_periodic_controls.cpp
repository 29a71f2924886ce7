// A periodic control (VariableSpec::period) whose bounds cut the optimum off: the heading u of
// a unit-speed point, bounded to [0, pi], must point down (u = -pi/2 mod 2 pi) to reach (0, -1).
// solve() must notice the solution on the bound, widen the window by a period each way and
// re-solve to the minimum time 1; without a period the same problem cannot reach the target.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "framework/solve.h"

using namespace lobatto;

namespace {

Problem heading_problem(double period) {
  using std::numbers::pi;
  Phase ph("go", [](const auto* x, const auto* u, const auto&, auto* dx) {
    (void)x;
    dx[0] = cos(u[0]);
    dx[1] = sin(u[0]);
  });
  ph.states({{"x", -3, 3}, {"y", -3, 3}})
      .controls({{"u", 0.0, pi, 0.0, period}})
      .initial_time(0.0, 0.0)
      .final_time(0.1, 10.0, 2.0)
      .initial({0.0, 0.0})
      .final({0.0, -1.0})
      .segments(8);
  Problem p;
  p.add(ph);
  p.minimize(final_time("go"));
  return p;
}

SolveRequest request() {
  SolveRequest r;
  r.problem = "heading";
  r.transcription = "hermite-simpson";
  r.solver_options.quiet = true;
  r.verify = false;
  return r;
}

TEST(PeriodicControls, BoundsWidenWhenTheSolutionSitsOnThem) {
  const SolveOutcome o = solve(heading_problem(2 * std::numbers::pi), request());
  ASSERT_TRUE(o.converged()) << o.result.message;
  EXPECT_NEAR(o.objective, 1.0, 1e-6);
  EXPECT_NE(o.result.message.find("periodic control bounds widened: u of go"), std::string::npos) << o.result.message;
  for (const auto& u : o.trajectory.phases[0].controls)
    EXPECT_NEAR(std::sin(u[0]), -1.0, 1e-5);  // straight down, whichever window it landed in
}

TEST(PeriodicControls, WithoutAPeriodTheBoundsStand) {
  const SolveOutcome o = solve(heading_problem(0.0), request());
  EXPECT_FALSE(o.converged());
  EXPECT_EQ(o.result.message.find("widened"), std::string::npos);
}

}  // namespace
