// Bounds on a control at a phase's first or last point (Phase::initial_control/final_control):
// the cart-pole's force must end at zero, with every transcription (Radau's first-point control
// is its polynomial's value there, a variable tied by a row); a control the phase lacks, or a
// value outside the control's bounds, is refused before solving.
#include <gtest/gtest.h>

#include "driver/solve.h"
#include "framework/errors.h"
#include "tests/test_support.h"

using namespace lobatto;

namespace {

TEST(ControlEndBounds, TheCartPolesForceEndsAtZeroOnEveryTranscription) {
  for (const char* transcription : {"trapezoid", "hermite-simpson", "gauss-lobatto-7", "radau"}) {
    SolveRequest r;
    r.problem = "cart-pole";
    r.transcription = transcription;
    r.verify = false;
    r.solver_options.quiet = true;
    const SolveOutcome o = solve(r);
    ASSERT_EQ(o.result.status, SolveStatus::optimal) << transcription << ": " << o.result.message;
    const auto& controls = o.trajectory.phases[0].controls;
    EXPECT_NEAR(controls.back()[0], 0.0, 1e-9) << transcription;
    // Elsewhere the force is far from zero: the swing-up pushes hard.
    double largest = 0;
    for (const auto& u : controls) largest = std::max(largest, std::abs(u[0]));
    EXPECT_GT(largest, 5.0) << transcription;
  }
}

TEST(ControlEndBounds, AreCheckedWhenThePhaseIsAdded) {
  const auto added = test::error_adding;
  auto phase = [] {
    Phase p("arc", [](const auto* x, const auto* u, const auto&, auto* dx) { dx[0] = u[0] + 0 * x[0]; });
    p.states({{"x", -1, 1}}).controls({{"u", -2, 2}}).time(0, 1);
    return p;
  };
  EXPECT_EQ(added(phase().final_control("u", 0).initial_control("u", 1, 2)), "");
  EXPECT_EQ(added(phase().final_control("F", 0)),
            "phase 'arc': final_control('F') names no control of the phase; controls are: u");
  EXPECT_EQ(added(phase().initial_control("u", 3)),
            "phase 'arc': initial_control('u') (3) is outside the control's bounds [-2, 2]");
}

}  // namespace
