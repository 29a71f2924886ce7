// docs/multi-phase.md's worked example (docs/examples/burn_coast_burn): three phases with
// different states, linked by name and across the coast, on every transcription. The Hohmann
// transfer's delta-v bounds every finite-thrust transfer from below; at the example's thrust the
// finite burns cost a little more.
#include <gtest/gtest.h>

#include <cmath>

#include "driver/solve.h"

using namespace lobatto;

namespace {

double hohmann_delta_v(double rf) {
  const double a = (1 + rf) / 2;
  return (std::sqrt(2 - 1 / a) - 1) + (std::sqrt(1 / rf) - std::sqrt(2 / rf - 1 / a));
}

class BurnCoastBurn : public ::testing::TestWithParam<std::string> {};

TEST_P(BurnCoastBurn, CostsALittleMoreThanHohmann) {
  SolveRequest r;
  r.problem = "burn-coast-burn";
  r.transcription = GetParam();
  r.solver_options.quiet = true;
  const SolveOutcome o = solve(r);
  ASSERT_EQ(o.result.status, SolveStatus::optimal) << o.result.message;
  EXPECT_TRUE(o.problem.warnings().empty()) << o.problem.warnings().front();
  const double delta_v = std::log(1.0 / o.objective);  // c = 1
  const double hohmann = hohmann_delta_v(1.5);
  std::printf("%s: final mass %.8f, delta-v %.6f vs Hohmann %.6f (+%.2f%%), %d iterations\n",
              GetParam().c_str(), o.objective, delta_v, hohmann, 100 * (delta_v / hohmann - 1),
              o.result.iterations);
  EXPECT_GT(delta_v, hohmann);
  EXPECT_LT(delta_v, 1.01 * hohmann);
  // The mass link holds across the coast, which has no mass of its own.
  const auto& burn1 = o.trajectory.phases[0];
  const auto& burn2 = o.trajectory.phases[2];
  EXPECT_NEAR(burn1.states.back()[4], burn2.states.front()[4], 1e-8);
  // Re-integrated from each phase's start, within what each default mesh resolves.
  const double resolved = GetParam() == "trapezoid" ? 1e-3 : GetParam() == "hermite-simpson" ? 1e-5 : 1e-7;
  ASSERT_EQ(o.verification.size(), 3u);
  for (const auto& v : o.verification)
    for (double e : v.max_error) EXPECT_LT(e, resolved) << v.phase;
}

// Finite burns lose more against Hohmann's impulses the longer they last.
TEST(BurnCoastBurnThrust, TheLossToHohmannShrinksAsTheThrustGrows) {
  std::vector<double> delta_v;
  for (const char* thrust : {"0.02", "0.1", "0.5"}) {
    SolveRequest r;
    r.problem = "burn-coast-burn";
    r.settings = {{"thrust", thrust}};
    r.verify = false;
    r.solver_options.quiet = true;
    const SolveOutcome o = solve(r);
    ASSERT_EQ(o.result.status, SolveStatus::optimal) << thrust << ": " << o.result.message;
    delta_v.push_back(std::log(1.0 / o.objective));
    std::printf("thrust %s: delta-v %.6f\n", thrust, delta_v.back());
  }
  const double hohmann = hohmann_delta_v(1.5);
  EXPECT_GT(delta_v[0], delta_v[1]);
  EXPECT_GT(delta_v[1], delta_v[2]);
  EXPECT_GT(delta_v[2], hohmann);
  EXPECT_LT(delta_v[2], 1.0001 * hohmann);
}

// Every link is checked again with its first phase re-integrated (LinkVerification): on GL7's
// mesh the junctions hold to rounding, on a coarse trapezoid mesh the coast's drift shows.
TEST(BurnCoastBurnLinks, HoldAfterReintegrationOnlyWhereTheMeshResolvesThePhases) {
  auto links = [](const char* transcription, int segments) {
    SolveRequest r;
    r.problem = "burn-coast-burn";
    r.transcription = transcription;
    r.segments = {segments};
    r.solver_options.quiet = true;
    const SolveOutcome o = solve(r);
    EXPECT_EQ(o.result.status, SolveStatus::optimal) << transcription;
    EXPECT_EQ(o.link_verification.size(), 3u);
    return o.link_verification;
  };
  for (const auto& l : links("gauss-lobatto-7", 10)) EXPECT_LT(l.violation, 1e-10) << l.name;
  const auto coarse = links("trapezoid", 10);
  ASSERT_EQ(coarse[1].from, "coast");
  EXPECT_GT(coarse[1].violation, 1e-4) << "the coast re-integrated on 10 trapezoid segments";
}

INSTANTIATE_TEST_SUITE_P(EveryTranscription, BurnCoastBurn,
                         ::testing::Values("trapezoid", "hermite-simpson", "gauss-lobatto-7", "radau"),
                         [](const auto& info) {
                           std::string s = info.param;
                           for (char& ch : s)
                             if (ch == '-') ch = '_';
                           return s;
                         });

}  // namespace
