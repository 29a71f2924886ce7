// A periodic control (VariableSpec::period) whose bounds cut the optimum off: the heading u of
// a unit-speed point, bounded to [0, pi], must point down (u = -pi/2 mod 2 pi) to reach (0, -1).
// solve() must notice the solution on the bound, widen the window by a period each way and
// re-solve to the minimum time 1; without a period the same problem cannot reach the target.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "framework/errors.h"
#include "framework/solve.h"

using namespace lobatto;

namespace {

Phase heading_phase(double lower, double upper, double period, double tf_guess) {
  Phase ph("go", [](const auto* x, const auto* u, const auto&, auto* dx) {
    (void)x;
    dx[0] = cos(u[0]);
    dx[1] = sin(u[0]);
  });
  ph.states({{"x", -3, 3}, {"y", -3, 3}})
      .controls({{"u", lower, upper, 0.0, period}})
      .initial_time(0.0, 0.0)
      .final_time(0.1, 10.0, tf_guess)
      .initial({0.0, 0.0})
      .final({0.0, -1.0})
      .segments(8);
  return ph;
}

Problem heading_problem(double period) {
  Phase ph = heading_phase(0.0, std::numbers::pi, period, 2.0);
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
  EXPECT_NE(o.result.message.find("periodic control bounds widened: u of go"), std::string::npos)
      << o.result.message;
  for (const auto& u : o.trajectory.phases[0].controls)
    EXPECT_NEAR(std::sin(u[0]), -1.0, 1e-5);  // straight down, whichever window it landed in
}

TEST(PeriodicControls, WithoutAPeriodTheBoundsStand) {
  const SolveOutcome o = solve(heading_problem(0.0), request());
  EXPECT_FALSE(o.converged());
  EXPECT_EQ(o.result.message.find("widened"), std::string::npos);
}

// A periodic control whose values jump by whole periods between neighbouring points is the same
// NLP solution as the unwrapped one, but its interpolant spins through every direction: the
// returned trajectory must be unwrapped, so that re-integration reproduces the final state.
TEST(PeriodicControls, TheSolutionIsUnwrappedAlongThePhase) {
  using std::numbers::pi;
  Phase ph = heading_phase(-2 * pi, 3 * pi, 2 * pi, 1.0);
  PhaseTrajectory guess;  // the optimum, with u alternating between -pi/2 and 3 pi/2
  for (int k = 0; k <= 16; ++k) {
    guess.time.push_back(k / 16.0);
    guess.states.push_back({0.0, -k / 16.0});
    guess.controls.push_back({k % 2 ? 1.5 * pi : -0.5 * pi});
  }
  ph.guess(guess);
  Problem p;
  p.add(ph);
  p.minimize(final_time("go"));
  SolveRequest r = request();
  r.verify = true;
  const SolveOutcome o = solve(p, r);
  ASSERT_TRUE(o.converged()) << o.result.message;
  EXPECT_NEAR(o.objective, 1.0, 1e-6);
  const auto& u = o.trajectory.phases[0].controls;
  for (size_t k = 1; k < u.size(); ++k) EXPECT_LT(std::abs(u[k][0] - u[k - 1][0]), pi) << "point " << k;
  ASSERT_EQ(o.verification.size(), 1u);
  EXPECT_LT(o.verification[0].final_error[1], 1e-6);
}

// Periodic time (Phase::time_period): a unit-length phase whose gain dx/dt = sin(pi (t + 1.1))
// repeats every 2 time units; the final x is smallest for t0 = -0.1 (mod 2). From t0 = 0.2 the
// descent runs into the window's lower bound 0; with the period declared, solve() must shift
// the solution by one period and reach the interior minimum t0 = 1.9 (x(tf) = -2/pi).
Problem timing_problem(double period, double t0 = 0.2) {
  using std::numbers::pi;
  Phase ph("wait", [](const auto* x, const auto* u, const auto& t, auto* dx) {
    (void)x;
    dx[0] = sin(pi * (t + 1.1)) + 0.0 * u[0];
  });
  ph.states({{"x", -3, 3}})
      .controls({{"u", -1, 1}})
      .initial_time(0.0, 2.5, t0)
      .final_time(0.0, 4.0, t0 + 1.0)
      .initial({0.0})
      .boundary(
          "unit length",
          [](const auto*, const auto& t0, const auto*, const auto& tf, const auto*) { return tf - t0; }, 1.0,
          1.0)
      .integral_cost([](const auto*, const auto* u, const auto&) { return 1e-3 * u[0] * u[0]; })
      .segments(20);
  PhaseTrajectory guess;  // the exact state for the initial window
  for (int k = 0; k <= 20; ++k) {
    const double t = t0 + k / 20.0;
    guess.time.push_back(t);
    guess.states.push_back({(cos(pi * (t0 + 1.1)) - cos(pi * (t + 1.1))) / pi});
    guess.controls.push_back({0.0});
  }
  ph.guess(guess);
  if (period > 0) ph.time_period(period);
  Problem p;
  p.add(ph);
  p.minimize(final_value("wait", "x"));
  return p;
}

TEST(PeriodicTime, ASolutionOnATimeBoundIsShiftedByAPeriod) {
  const SolveOutcome o = solve(timing_problem(2.0), request());
  ASSERT_TRUE(o.converged()) << o.result.message;
  EXPECT_NEAR(o.trajectory.phases[0].time.front(), 1.9, 1e-5);
  EXPECT_NEAR(o.objective, -2.0 / std::numbers::pi, 1e-6);
  EXPECT_NE(o.result.message.find("periodic time: the initial time of wait on its lower bound 0"),
            std::string::npos)
      << o.result.message;
}

TEST(PeriodicTime, WithoutAPeriodTheWindowStands) {
  const SolveOutcome o = solve(timing_problem(0.0), request());
  ASSERT_TRUE(o.converged()) << o.result.message;
  EXPECT_NEAR(o.trajectory.phases[0].time.front(), 0.0, 1e-6);  // the local minimum on the bound
  EXPECT_EQ(o.result.message.find("periodic time"), std::string::npos);
}

TEST(PeriodicTime, APeriodMustBePositive) {
  Phase ph("p", [](const auto* x, const auto*, const auto&, auto* dx) { dx[0] = 0.0 * x[0] + 1.0; });
  EXPECT_THROW(ph.time_period(0.0), InputError);
  EXPECT_THROW(ph.time_period(-1.0), InputError);
}

}  // namespace

// A converged solution whose periodic control sits on its bound is a result: when the re-solve
// in the widened window fails, solve() keeps the converged one and says so. The running cost
// (u + 0.3)^2 pulls u below the window [0, pi], and the dynamics cannot be evaluated below
// u = -0.1 (a square root of a negative number), so the re-solve cannot converge.
TEST(PeriodicControls, AFailedReSolveDoesNotReplaceAConvergedSolution) {
  Phase ph("go", [](const auto* x, const auto* u, const auto&, auto* dx) {
    (void)x;
    using std::sqrt;
    dx[0] = cos(u[0]) + 0.0 * sqrt(u[0] + 0.1);
    dx[1] = sin(u[0]);
  });
  ph.states({{"x", -3, 3}, {"y", -3, 3}})
      .controls({{"u", 0.0, std::numbers::pi, 0.5, 2 * std::numbers::pi}})
      .initial_time(0.0, 0.0)
      .final_time(1.0, 1.0, 1.0)
      .initial({0.0, 0.0})
      .integral_cost([](auto, auto u, auto) { return (u[0] + 0.3) * (u[0] + 0.3); })
      .segments(8);
  Problem p;
  p.add(ph);
  p.minimize(integral_costs_only());
  SolveRequest r = request();
  r.solver_options.values = {{"max_iter", "300"}};
  const SolveOutcome o = solve(p, r);
  std::printf("%s\n", o.result.message.c_str());
  ASSERT_TRUE(o.converged()) << o.result.message;
  EXPECT_NEAR(o.objective, 0.09, 1e-6);  // u = 0, on the window's lower bound
  EXPECT_NE(o.result.message.find("kept the converged solution before it"), std::string::npos)
      << o.result.message;
  for (const auto& u : o.trajectory.phases[0].controls) EXPECT_NEAR(u[0], 0.0, 1e-6);
}
