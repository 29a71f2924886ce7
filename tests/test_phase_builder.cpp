// The phase builder's calls may come in any order (docs/tutorial.md): end bounds given before the
// states are declared wait for them, a guess given before them is checked when the phase is added
// to a problem, and what does not fit is refused with the call that was wrong.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "framework/errors.h"
#include "framework/phase.h"
#include "framework/problem.h"
#include "tests/test_support.h"

using namespace lobatto;

namespace {

auto dynamics = [](const auto* x, const auto* u, const auto&, auto* dx) {
  dx[0] = x[1];
  dx[1] = u[0];
};

const std::vector<VariableSpec> kStates = {{"x", -10, 10}, {"v", -3, 3}};
const std::vector<VariableSpec> kControls = {{"u", -1, 1}};

void expect_same_bounds(const Phase& a, const Phase& b) {
  EXPECT_EQ(a.initial_lower(), b.initial_lower());
  EXPECT_EQ(a.initial_upper(), b.initial_upper());
  EXPECT_EQ(a.final_lower(), b.final_lower());
  EXPECT_EQ(a.final_upper(), b.final_upper());
}

PhaseTrajectory guess_with(int states, int controls) {
  PhaseTrajectory g;
  g.time = {0.0, 1.0};
  g.states = {std::vector<double>(states, 0.0), std::vector<double>(states, 1.0)};
  g.controls = {std::vector<double>(controls, 0.0), std::vector<double>(controls, 0.0)};
  return g;
}

}  // namespace

TEST(PhaseBuilder, EndBoundsBeforeTheStatesAreTheSameAsAfter) {
  Phase usual("p", dynamics);
  usual.states(kStates).controls(kControls).initial({0, 0}).final({1, kFree}).final_state("v", -0.5, 0.5);
  Phase reversed("p", dynamics);
  reversed.final_state("v", -0.5, 0.5).final({1, kFree}).initial({0, 0}).controls(kControls).states(kStates);
  expect_same_bounds(usual, reversed);
  EXPECT_EQ(reversed.initial_lower(), (std::vector<double>{0, 0}));
  EXPECT_EQ(reversed.final_lower(), (std::vector<double>{1, -0.5}));
  EXPECT_EQ(reversed.final_upper(), (std::vector<double>{1, 0.5}));
  // Later calls win, as they do after states(): here the named bound came first, then final()
  // left v free (kFree), so v keeps the named bound.
  Phase later("p", dynamics);
  later.states(kStates).initial({0, 0}).final_state("v", -0.5, 0.5).final({1, kFree});
  expect_same_bounds(later, reversed);
}

TEST(PhaseBuilder, StatesDeclaredAnewKeepTheEndBounds) {
  Phase p("p", dynamics);
  p.states({{"x"}, {"v"}}).initial({0, 0}).states(kStates);
  EXPECT_EQ(p.initial_lower(), (std::vector<double>{0, 0}));
  EXPECT_EQ(p.initial_upper(), (std::vector<double>{0, 0}));
  EXPECT_EQ(p.final_lower(), (std::vector<double>{-10, -3}));
}

TEST(PhaseBuilder, EndBoundsThatDoNotFitTheStatesAreRefusedNamingTheCall) {
  Phase p("p", dynamics);
  p.initial({0, 0, 0});
  try {
    p.states(kStates);
    FAIL() << "initial() with three values accepted for two states";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("initial() takes 2 values"), std::string::npos) << e.what();
  }
  Phase q("q", dynamics);
  q.final_state("speed", 0.0, 1.0);
  try {
    q.states(kStates);
    FAIL() << "a final bound on an unknown state accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no state 'speed'; states are: x, v"), std::string::npos)
        << e.what();
  }
  Phase r("r", dynamics);
  EXPECT_THROW(r.states(kStates).final({1}), InputError);
}

TEST(PhaseBuilder, AGuessBeforeTheStatesIsCheckedWhenThePhaseIsAdded) {
  Phase good("p", dynamics);
  good.guess(guess_with(2, 1)).states(kStates).controls(kControls).time(0, 1);
  Problem ok;
  EXPECT_NO_THROW(ok.add(good));
  Phase bad("p", dynamics);
  bad.guess(guess_with(3, 1)).states(kStates).controls(kControls).time(0, 1);
  Problem refused;
  try {
    refused.add(bad);
    FAIL() << "a guess with three states accepted for two";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("guess point 0 has 3 states and 1 controls, the phase 2 and 1"),
              std::string::npos)
        << e.what();
  }
  // Declared first, the sizes are checked at once.
  Phase early("p", dynamics);
  early.states(kStates).controls(kControls);
  EXPECT_THROW(early.guess(guess_with(2, 0)), InputError);
}

namespace {
Phase phase_with(const std::string& name, const std::vector<std::string>& states) {
  Phase p(name, [n = states.size()](const auto* x, const auto*, const auto&, auto* dx) {
    for (size_t i = 0; i < n; ++i) dx[i] = 0.0 * x[i];
  });
  std::vector<VariableSpec> specs;
  for (const auto& s : states) specs.push_back({s});
  p.states(specs).time(0, 1);
  return p;
}
}  // namespace

// link_continuity links the states both phases name alike and warns of every other one (a
// mistyped name was silently left unlinked); with the names given it links those alone.
TEST(PhaseBuilder, ContinuityWarnsOfEveryStateLeftUnlinked) {
  Problem coast;
  coast.add(phase_with("burn", {"r", "v", "m"}))
      .add(phase_with("coast", {"r", "v"}))
      .link_continuity("burn", "coast");
  ASSERT_EQ(coast.linkages().size(), 1u);
  EXPECT_EQ(coast.linkages()[0].outputs, 3);  // r, v and the time
  ASSERT_EQ(coast.warnings().size(), 1u);
  EXPECT_NE(coast.warnings()[0].find("state 'm' of phase 'burn' has no state of that name in phase 'coast'"),
            std::string::npos)
      << coast.warnings()[0];

  Problem typo;
  typo.add(phase_with("a", {"x", "v"})).add(phase_with("b", {"x", "vel"})).link_continuity("a", "b");
  EXPECT_EQ(typo.warnings().size(), 2u);  // 'v' of a and 'vel' of b
  EXPECT_EQ(typo.linkages()[0].outputs, 2);

  Problem named;
  named.add(phase_with("burn", {"r", "v", "m"}))
      .add(phase_with("coast", {"r", "v"}))
      .link_continuity("burn", "coast", {"r", "v"});
  EXPECT_TRUE(named.warnings().empty());
  EXPECT_EQ(named.linkages()[0].outputs, 3);

  Problem wrong;
  wrong.add(phase_with("burn", {"r", "v", "m"})).add(phase_with("coast", {"r", "v"}));
  EXPECT_THROW(wrong.link_continuity("burn", "coast", {"r", "m"}), InputError);
}

// An end value outside its state's bounds, or an empty end interval, or times that cannot be
// ordered, is refused when the phase is added (before any solve), naming the state and both.
TEST(PhaseBuilder, EndValuesOutsideTheStateBoundsAreRefusedBeforeSolving) {
  const auto refused = test::error_adding;
  Phase fine("p", dynamics);
  fine.states(kStates).controls(kControls).time(0, 1).initial({0, 0}).final_state("x", 5, 20);
  EXPECT_EQ(refused(fine), "");
  Phase outside("p", dynamics);
  outside.states(kStates).controls(kControls).time(0, 1).initial({11, 0});
  EXPECT_EQ(
      refused(outside),
      "phase 'p': the initial value of state 'x' (11) is outside the state's bounds [-10, 10]; widen the "
      "state's bounds or change the end value");
  Phase above("p", dynamics);
  above.states(kStates).controls(kControls).time(0, 1).final_state("v", 4, 5);
  EXPECT_NE(
      refused(above).find("the final value of state 'v' ([4, 5]) is outside the state's bounds [-3, 3]"),
      std::string::npos);
  Phase empty("p", dynamics);
  empty.states(kStates).controls(kControls).time(0, 1).final_state("x", 2, 1);
  EXPECT_NE(refused(empty).find("has a lower bound above its upper bound ([2, 1])"), std::string::npos);
  Phase times("p", dynamics);
  times.states(kStates).controls(kControls).initial_time(5, 6).final_time(1, 2);
  EXPECT_NE(
      refused(times).find("the initial time's lower bound (5) is above the final time's upper bound (2)"),
      std::string::npos);
}
