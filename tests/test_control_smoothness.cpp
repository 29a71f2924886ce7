// Control rates and continuity (Phase::control_rate, control_continuity, Problem::link_controls),
// end conditions that read controls (Phase::initial_point, final_point) and objectives that read
// them (Endpoints::final_control). The case: x' = u, 0 <= u <= 1, maximise x(1), with |du/dt| <= 2
// and u(0) = 0: u ramps up over [0, 0.5] and stays at 1, x(1) = 0.75. The mesh has a point at
// every kink, so each transcription's piecewise-polynomial control holds the optimum exactly.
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

const char* const kTranscriptions[] = {"trapezoid", "hermite-simpson", "gauss-lobatto-7", "radau"};

// The optima are vertices of many active bounds: an interior point stops about m mu from them
// (1e-6 at Ipopt's default tol 1e-8), so these solves ask for tol 1e-10.
SolveOutcome solved(const Problem& pr, const std::string& transcription) {
  return test::solve_with(pr, transcription, false, {{"tol", "1e-10"}});
}

Phase ramp_phase(const std::string& name, double t0, double tf, int segments) {
  Phase p(name, [](const auto*, const auto* u, const auto&, auto* dx) { dx[0] = u[0]; });
  p.states({{"x", -10, 10}}).controls({{"u", 0, 1}}).time(t0, tf).segments(segments);
  p.control_rate("u", -2, 2);
  return p;
}

Problem ramp(bool continuous) {
  Phase p = ramp_phase("ramp", 0, 1, 20);
  p.initial({0.0}).initial_point(
      "u starts at 0", [](const auto*, const auto* u, const auto&) { return u[0]; }, 0, 0);
  if (continuous) p.control_continuity("u");
  Problem pr;
  pr.add(std::move(p));
  pr.maximize(final_value("ramp", "x"));
  return pr;
}

TEST(ControlRates, BoundTheRampOnEveryTranscription) {
  for (const char* transcription : kTranscriptions) {
    const SolveOutcome o = solved(ramp(true), transcription);
    ASSERT_EQ(o.result.status, SolveStatus::optimal) << transcription << ": " << o.result.message;
    EXPECT_NEAR(o.objective, 0.75, 1e-6) << transcription;
    const PhaseTrajectory& ph = o.trajectory.phases[0];
    for (int k = 0; k < ph.size(); ++k)
      EXPECT_NEAR(ph.controls[k][0], std::min(1.0, 2 * ph.time[k]), 1e-6)
          << transcription << " at t " << ph.time[k];
  }
}

TEST(ControlRates, WithoutTheBoundTheControlJumps) {
  Phase p("ramp", [](const auto*, const auto* u, const auto&, auto* dx) { dx[0] = u[0]; });
  p.states({{"x", -10, 10}}).controls({{"u", 0, 1}}).time(0, 1).segments(20).initial({0.0});
  p.initial_control("u", 0);
  Problem jump;
  jump.add(std::move(p));
  jump.maximize(final_value("ramp", "x"));
  const SolveOutcome o = solved(jump, "hermite-simpson");
  ASSERT_EQ(o.result.status, SolveStatus::optimal) << o.result.message;
  EXPECT_GT(o.objective, 0.95);  // only the first half segment is short of u = 1
}

TEST(ControlContinuity, TiesRadausSegmentsTogether) {
  // Radau's control interpolants are separate polynomials through each segment's Radau points:
  // untied, every segment after the first starts its own ramp from wherever it likes.
  const SolveOutcome loose = solved(ramp(false), "radau");
  ASSERT_EQ(loose.result.status, SolveStatus::optimal) << loose.result.message;
  EXPECT_GT(loose.objective, 0.85);
  const SolveOutcome tied = solved(ramp(true), "radau");
  ASSERT_EQ(tied.result.status, SolveStatus::optimal) << tied.result.message;
  EXPECT_NEAR(tied.objective, 0.75, 1e-6);
  // The other schemes share the point between segments: the same optimum either way.
  const SolveOutcome shared = solved(ramp(false), "hermite-simpson");
  ASSERT_EQ(shared.result.status, SolveStatus::optimal) << shared.result.message;
  EXPECT_NEAR(shared.objective, 0.75, 1e-6);
}

TEST(ControlContinuity, OfTheRateSmoothsTheKink) {
  // A continuous rate forbids the kink at t = 0.5: the optimum is below 0.75, and the rates on
  // either side of every point between segments agree.
  for (const char* transcription : {"hermite-simpson", "radau"}) {
    Problem pr = ramp(true);
    pr.phase(0).control_continuity("u", true);
    const SolveOutcome o = solved(pr, transcription);
    ASSERT_EQ(o.result.status, SolveStatus::optimal) << transcription << ": " << o.result.message;
    // (Hermite-Simpson's quadratics lose 2e-4 or more; radau's quintics turn within one segment, 8e-5)
    EXPECT_LT(o.objective, 0.75 - 2e-5) << transcription;
    EXPECT_GT(o.objective, 0.70) << transcription;
    const PhaseTrajectory& ph = o.trajectory.phases[0];
    const double eps = 1e-6;
    for (size_t s = 1; s < ph.segments.size(); ++s) {
      const double t = ph.time[ph.segments[s].first];
      const double left =
          (ph.control_at(t, ph.segments[s - 1])[0] - ph.control_at(t - eps, ph.segments[s - 1])[0]) / eps;
      const double right =
          (ph.control_at(t + eps, ph.segments[s])[0] - ph.control_at(t, ph.segments[s])[0]) / eps;
      EXPECT_NEAR(left, right, 1e-3) << transcription << " at t " << t;
    }
  }
}

TEST(ControlLinks, CarryTheControlAcrossPhases) {
  // The ramp in two phases split at t = 0.25: linked, the control is continuous and the optimum
  // is the one-phase 0.75; unlinked, the second phase starts at u = 1 (0.0625 + 0.75).
  for (const bool linked : {true, false}) {
    Phase a = ramp_phase("first", 0, 0.25, 5), b = ramp_phase("second", 0.25, 1, 15);
    a.initial({0.0}).initial_control("u", 0).control_continuity("u");
    b.control_continuity("u");
    Problem pr;
    pr.add(std::move(a)).add(std::move(b)).link_continuity("first", "second");
    if (linked) pr.link_controls("first", "second");
    pr.maximize(final_value("second", "x"));
    for (const char* transcription : kTranscriptions) {
      const SolveOutcome o = solved(pr, transcription);
      ASSERT_EQ(o.result.status, SolveStatus::optimal) << transcription << ": " << o.result.message;
      EXPECT_NEAR(o.objective, linked ? 0.75 : 0.8125, 1e-6) << transcription << (linked ? " linked" : "");
    }
  }
}

TEST(EndPointConstraints, ReadTheControlsAndSoDoObjectives) {
  // maximise x(1) - u(1)/4 with the final control free: the ramp comes down to u(1) = 1 - 2/4 at
  // the end, x(1) = 0.75 - (1 - c)^2 / 4 at c = 0.5, the objective 0.5625. And a final_point
  // bound u(1) >= 0.75 moves it to c = 0.75: 0.75 - 1/64 - 0.1875.
  for (const bool bounded : {false, true}) {
    Problem pr = ramp(true);
    if (bounded)  // (40 segments: the ramp down then starts at t = 0.875, a point of the mesh)
      pr.phase(0).segments(40).final_point(
          "u ends high", [](const auto*, const auto* u, const auto&) { return u[0]; }, 0.75, kInf);
    pr.maximize(endpoint_objective(
        "x(1) - u(1)/4", [](const auto& e) { return e.final_state(0)[0] - 0.25 * e.final_control(0)[0]; }));
    for (const char* transcription : kTranscriptions) {
      const SolveOutcome o = solved(pr, transcription);
      ASSERT_EQ(o.result.status, SolveStatus::optimal) << transcription << ": " << o.result.message;
      EXPECT_NEAR(o.objective, bounded ? 0.75 - 1.0 / 64 - 0.1875 : 0.5625, 1e-6) << transcription;
      EXPECT_NEAR(o.trajectory.phases[0].controls.back()[0], bounded ? 0.75 : 0.5, 1e-5) << transcription;
    }
  }
}

TEST(ControlSmoothness, HasExactDerivatives) {
  for (const char* transcription : kTranscriptions) {
    Phase a = ramp_phase("first", 0, 0.25, 3), b = ramp_phase("second", 0.25, 1, 3);
    a.initial({0.0}).final_time(0.2, 0.5, 0.25).control_continuity("u", true);
    a.initial_point(
        "u0", [](const auto* x, const auto* u, const auto& t) { return u[0] * u[0] * x[0] + t; }, -1, 1);
    b.initial_time(0.2, 0.5, 0.25).final_time(0.8, 1.2, 1.0).control_continuity("u", true);
    b.final_point(
        "uf", [](const auto* x, const auto* u, const auto& t) { return u[0] * x[0] * t; }, -1, 1);
    Problem pr;
    pr.add(std::move(a))
        .add(std::move(b))
        .link_continuity("first", "second")
        .link_controls("first", "second");
    pr.maximize(endpoint_objective("mixed", [](const auto& e) {
      return e.final_state(1)[0] * e.final_control(1)[0] + e.initial_control(0)[0] * e.final_time(0);
    }));
    auto nlp = make_transcription(transcription)->transcribe(pr);
    test::expect_derivatives_match_finite_differences(*nlp,
                                                      std::string("control smoothness/") + transcription);
  }
}

TEST(ControlSmoothness, NamesAreChecked) {
  Phase p = ramp_phase("arc", 0, 1, 4);
  p.control_rate("v", -1, 1);
  EXPECT_EQ(
      test::error_adding(p),
      "phase 'arc': control_rate/control_continuity('v') names no control of the phase; controls are: u");
  EXPECT_THROW(ramp_phase("arc", 0, 1, 4).control_rate("u", 1, -1), InputError);
  Problem pr;
  pr.add(ramp_phase("a", 0, 1, 4)).add(ramp_phase("b", 1, 2, 4));
  try {
    pr.link_controls("a", "b", {"w"});
    FAIL() << "an unknown control was accepted";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "link_controls(a, b): phase 'a' has no control 'w'; its controls are: u");
  }
}

}  // namespace
