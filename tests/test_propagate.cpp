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
