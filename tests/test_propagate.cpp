// Propagation with Boost.Odeint: accuracy against a closed form, stop events, and guesses
// made by propagation.
#include <gtest/gtest.h>

#include <cmath>

#include "framework/errors.h"
#include "framework/propagate.h"
#include "framework/registry.h"
#include "tests/test_support.h"

using namespace lobatto;

namespace {

Problem kepler() {
  Phase ph("orbit", test::TwoBody{});
  ph.states({{"x"}, {"y"}, {"vx"}, {"vy"}});
  Problem p;
  p.add(ph);
  return p;
}

TEST(Propagate, FollowsTheClosedFormAndStopsAtTheEvent) {
  const Problem p = kepler();
  auto none = [](double, const std::vector<double>&) { return std::vector<double>{}; };
  const auto tr = propagate(p, 0, {}, {1, 0, 0, 1}, 0.0, 10.0, none);
  EXPECT_NEAR(tr.final_time(), 10.0, 1e-12);
  EXPECT_NEAR(tr.states.back()[0], std::cos(10.0), 1e-9);
  EXPECT_NEAR(tr.states.back()[1], std::sin(10.0), 1e-9);
  // stop where y crosses 0.5 going up: t = asin(0.5) = pi/6
  const auto st = propagate(p, 0, {}, {1, 0, 0, 1}, 0.0, 10.0, none,
                            [](double, const std::vector<double>& x) { return x[1] - 0.5; });
  EXPECT_NEAR(st.final_time(), M_PI / 6, 1e-8);
  EXPECT_NEAR(st.states.back()[1], 0.5, 1e-8);
}

// The simulation of verify (solution.json's phases[i].simulation): at the points and the output
// times asked for, and where the integration diverges it ends at its last finite state.
TEST(Verify, RecordsTheSimulationAndEndsItWhereItDiverges) {
  Phase ph("blowup", [](const auto* x, const auto*, const auto&, auto* dx) { dx[0] = x[0] * x[0]; });
  ph.states({{"x"}});
  Problem p;
  p.add(ph);
  Trajectory t;
  PhaseTrajectory pt;
  pt.name = "blowup";
  pt.state_names = {"x"};
  for (double tk : {0.0, 0.5, 1.5, 2.0}) {  // x = 1 / (1 - t) blows up at t = 1
    pt.time.push_back(tk);
    pt.states.push_back({tk < 1 ? 1.0 / (1.0 - tk) : 0.0});
    pt.controls.push_back({});
  }
  t.phases.push_back(pt);
  const auto v = verify(p, t, {}, {{0.1, 0.2, 0.3, 0.6, 0.9, 1.2}});
  ASSERT_EQ(v.size(), 1u);
  EXPECT_TRUE(std::isinf(v[0].max_error[0]));
  EXPECT_TRUE(std::isinf(v[0].final_error[0]));
  const std::vector<double> expected_times = {0.0, 0.1, 0.2, 0.3, 0.5, 0.6, 0.9};
  ASSERT_EQ(v[0].simulated_time, expected_times);
  for (size_t k = 0; k < expected_times.size(); ++k) {
    ASSERT_TRUE(std::isfinite(v[0].simulated_states[k][0])) << k;
    EXPECT_NEAR(v[0].simulated_states[k][0], 1.0 / (1.0 - expected_times[k]),
                1e-8 / (1.0 - expected_times[k]));
  }
}

TEST(Propagate, BackwardInTime) {
  const Problem p = kepler();
  auto none = [](double, const std::vector<double>&) { return std::vector<double>{}; };
  const auto tr = propagate(p, 0, {}, {1, 0, 0, 1}, 0.0, -2.0, none);
  EXPECT_NEAR(tr.final_time(), -2.0, 1e-12);
  EXPECT_NEAR(tr.states.back()[1], std::sin(-2.0), 1e-9);
}

TEST(Propagate, AGuessByPropagationSolves) {
  // Orbit raising from a guess propagated under tangential thrust.
  SolveRequest r;
  r.problem = "orbit-raising";
  Problem p = build_problem(r);
  auto tangential = [](double, const std::vector<double>& x) {
    const double v = std::hypot(x[2], x[3]);
    return std::vector<double>{x[2] / v, x[3] / v};
  };
  p.phase(0).guess(propagate(p, 0, {}, {1, 0, 0, 1}, 0.0, 3.32, tangential));
  const auto o = test::solve_with(p, "hermite-simpson");
  EXPECT_EQ(o.result.status, SolveStatus::optimal);
  EXPECT_NEAR(o.objective, 1.52528, 1e-4);
}

TEST(Phase, AMissingFinalTimeIsAnError) {
  Problem p = kepler();  // states and dynamics, but no time() or final_time()
  try {
    make_transcription("trapezoid")->transcribe(p);
    FAIL() << "a phase without a final time was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("phase 'orbit' has no final time"), std::string::npos) << e.what();
  }
}

TEST(Guess, ANonFiniteGuessIsRefusedByName) {
  SolveRequest r;
  r.problem = "orbit-raising";
  Problem p = build_problem(r);
  PhaseTrajectory g = *p.phase(0).guess();
  g.states[0][2] = std::nan("");  // vr at the first point
  p.phase(0).guess(g);
  try {
    test::solve_with(p, "trapezoid");
    FAIL() << "a NaN guess was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("the initial guess is not finite: transfer: vr at point 0"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
