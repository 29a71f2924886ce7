// Warm starts that carry multipliers (framework/multipliers.h): carried exactly to the same NLP and
// by place to another mesh; solves from them converge in fewer iterations than from the point
// alone, to the same optimum, with Ipopt and with the Ceres SQP; the solution file round-trips
// them; refinement passes and sweeps use them.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <map>

#include "apps/sweep_continuation.h"
#include "apps/sweep_ledger.h"
#include "driver/refine.h"
#include "driver/solution_io.h"
#include "driver/solve.h"
#include "framework/multipliers.h"
#include "tests/test_support.h"

using namespace lobatto;

namespace {

SolveRequest orbit_raising(const std::string& transcription, int segments) {
  return test::quiet_request("orbit-raising", transcription, {segments});
}

// A family of point shares (value = density * the point's span) on one grid is carried to another
// as the same density times the new spans; a density family as it is; a row of the whole problem
// by its name; one of a mesh's own (no tau) not at all.
TEST(CarryMultipliers, ByPlaceByNameAndNotAtAll) {
  SolutionMultipliers from;
  const auto density = [](double t) { return 2.0 + t; };
  for (double t : {0.0, 0.5, 1.0}) {
    const double span = t == 0.5 ? 0.5 : 0.25;
    from.constraints.push_back(
        {"path at " + std::to_string(t), density(t) * span, {"p", "path 0", t, false}});
    from.constraints.push_back({"defect at " + std::to_string(t), -density(t), {"p", "defect x", t, true}});
  }
  from.constraints.push_back({"p: boundary 'r'", 7.0, {}});
  from.constraints.push_back({"p: rate row 3", 9.0, {"", "control rows", NAN, false}});

  std::vector<std::string> names;
  std::vector<MultiplierPlace> places;
  for (double t : {0.0, 0.25, 0.5, 0.75, 1.0}) {
    names.push_back("new path " + std::to_string(t));
    places.push_back({"p", "path 0", t, false});
    names.push_back("new defect " + std::to_string(t));
    places.push_back({"p", "defect x", t, true});
  }
  names.push_back("p: boundary 'r'");
  places.push_back({});
  names.push_back("p: rate row 5");
  places.push_back({"", "control rows", NAN, false});

  const CarriedMultipliers c = carry_multipliers(from, names, places, {}, {});
  EXPECT_FALSE(c.same_nlp);
  for (int k = 0; k < 5; ++k) {
    const double t = 0.25 * k, span = (k == 0 || k == 4) ? 0.125 : 0.25;
    EXPECT_NEAR(c.lambda[2 * k], density(t) * span, 1e-14) << t;  // linear density: interpolated exactly
    EXPECT_NEAR(c.lambda[2 * k + 1], -density(t), 1e-14) << t;
  }
  EXPECT_EQ(c.lambda[10], 7.0);
  EXPECT_EQ(c.lambda[11], 0.0);
  EXPECT_EQ(c.by_place, 10);
  EXPECT_EQ(c.by_name, 1);
  EXPECT_EQ(c.missing, 1);
}

// From its own solution and multipliers a solve is done at once; from the point alone it is not.
TEST(WarmStart, TheSameNlpConvergesAtOnce) {
  for (const std::string t : {"trapezoid", "hermite-simpson", "gauss-lobatto-7", "radau"}) {
    const SolveOutcome cold = solve(orbit_raising(t, 20));
    ASSERT_TRUE(cold.converged()) << t;
    ASSERT_FALSE(cold.solution_multipliers.empty()) << t;
    SolveRequest w = orbit_raising(t, 20);
    w.guess = cold.trajectory;
    const SolveOutcome primal = solve(w);
    w.start_multipliers = cold.solution_multipliers;
    const SolveOutcome warm = solve(w);
    ASSERT_TRUE(warm.converged()) << t;
    EXPECT_EQ(warm.warm_start, "the same NLP") << t;
    EXPECT_LE(warm.result.iterations, 3) << t;
    EXPECT_LT(warm.result.iterations, primal.result.iterations) << t;
    EXPECT_NEAR(warm.objective, cold.objective, 1e-8) << t;
  }
}

// On a mesh of twice the segments the carried multipliers are those of the finer mesh's optimum
// to within a few per cent of each family's largest (the defects' estimate the costate, the
// bounds' and path rows' are shares of the span), and start the solve nearer than the point
// alone does: fewer iterations, the same optimum.
TEST(WarmStart, AnotherMeshByPlace) {
  for (const std::string t : {"trapezoid", "hermite-simpson", "gauss-lobatto-7", "radau"}) {
    const SolveOutcome coarse = solve(orbit_raising(t, 20));
    ASSERT_TRUE(coarse.converged()) << t;
    SolveRequest w = orbit_raising(t, 40);
    w.guess = coarse.trajectory;
    const SolveOutcome primal = solve(w);
    w.start_multipliers = coarse.solution_multipliers;
    const SolveOutcome warm = solve(w);
    ASSERT_TRUE(warm.converged()) << t;
    ASSERT_TRUE(primal.converged()) << t;
    EXPECT_NE(warm.warm_start.find("by place"), std::string::npos) << warm.warm_start;
    std::printf("%s: 20 -> 40 segments, from the point %d iterations, with the multipliers %d\n", t.c_str(),
                primal.result.iterations, warm.result.iterations);
    EXPECT_LT(warm.result.iterations, primal.result.iterations) << t;
    EXPECT_NEAR(warm.objective, primal.objective, 1e-7) << t;

    // The multipliers carried to the fine mesh against the fine mesh's own, by row.
    std::vector<std::string> names;
    std::vector<MultiplierPlace> places;
    for (const auto& c : warm.solution_multipliers.constraints)
      names.push_back(c.name), places.push_back(c.place);
    const CarriedMultipliers carried = carry_multipliers(coarse.solution_multipliers, names, places, {}, {});
    // (Scaled by the largest of the kind: theta's costate is 0, the others' are not.)
    std::map<std::string, double> largest, worst;
    auto kind = [](const MultiplierPlace& p) { return p.density ? std::string("defect") : p.family; };
    for (const auto& c : warm.solution_multipliers.constraints)
      largest[kind(c.place)] = std::max(largest[kind(c.place)], std::abs(c.value));
    for (size_t j = 0; j < names.size(); ++j) {
      const auto& c = warm.solution_multipliers.constraints[j];
      if (!c.place.along_phase()) continue;
      const double e = std::abs(carried.lambda[j] - c.value) / largest[kind(c.place)];
      worst[c.place.family] = std::max(worst[c.place.family], e);
    }
    // (The trapezoid's and Hermite-Simpson's costate estimates converge more slowly.)
    const double within = t == "trapezoid" || t == "hermite-simpson" ? 0.1 : 0.02;
    for (const auto& [family, e] : worst) {
      std::printf("  %-18s carried to within %.2e of the largest\n", family.c_str(), e);
      EXPECT_LT(e, within) << t << " " << family;
    }
  }
}

// The Ceres SQP starts from the given multipliers rather than its least-squares estimate at the
// point. Near an optimum that estimate is already good: no fewer iterations, but no more either,
// and the same optimum.
TEST(WarmStart, CeresSqpOnAnotherMesh) {
  SolveRequest r = orbit_raising("trapezoid", 20);
  r.solver = "ceres";
  const SolveOutcome coarse = solve(r);
  ASSERT_TRUE(coarse.converged());
  r.segments = {40};
  r.guess = coarse.trajectory;
  const SolveOutcome primal = solve(r);
  r.start_multipliers = coarse.solution_multipliers;
  const SolveOutcome warm = solve(r);
  ASSERT_TRUE(warm.converged());
  ASSERT_TRUE(primal.converged());
  EXPECT_NE(warm.warm_start.find("by place"), std::string::npos) << warm.warm_start;
  EXPECT_LE(warm.result.iterations, primal.result.iterations);
  EXPECT_NEAR(warm.objective, primal.objective, 1e-7);
}

// solution.json keeps every multiplier with its place: read back, they are the same NLP's.
TEST(WarmStart, TheSolutionFileRoundTrips) {
  const SolveOutcome o = solve(orbit_raising("gauss-lobatto-7", 8));
  ASSERT_TRUE(o.converged());
  const SolutionMultipliers back = multipliers_from_json(solution_json(o), "the test's");
  ASSERT_EQ(back.constraints.size(), o.solution_multipliers.constraints.size());
  ASSERT_EQ(back.bounds.size(), o.solution_multipliers.bounds.size());
  int defects = 0, placed = 0;
  for (const auto& c : back.constraints) {
    defects += c.defect;
    placed += c.place.along_phase();
  }
  EXPECT_EQ(defects, 8 * 3 * 4);  // segments x GL7's defects x states
  EXPECT_GE(placed, defects);
  SolveRequest w = orbit_raising("gauss-lobatto-7", 8);
  w.guess = o.trajectory;
  w.start_multipliers = back;
  const SolveOutcome warm = solve(w);
  EXPECT_EQ(warm.warm_start, "the same NLP");
  EXPECT_LE(warm.result.iterations, 3);
}

// Refinement passes after the first start from the pass before's multipliers: each takes at most
// a third of the first pass's iterations, and fewer in all than passes from the point alone.
TEST(WarmStart, RefinementPasses) {
  SolveRequest r;
  r.problem = "lunar-transfer";
  r.case_name = std::string("A");  // (a literal here trips GCC 12 -Wrestrict, GCC bug 105329)
  r.verify = false;
  r.solver_options.quiet = true;
  RefineOptions o;
  o.tolerance = 1e-6;
  const RefineResult warm = solve_refined(r, o);
  o.warm_start = false;
  const RefineResult primal = solve_refined(r, o);
  ASSERT_TRUE(warm.met);
  ASSERT_TRUE(primal.met);
  ASSERT_GT(warm.passes.size(), 1u);
  int warm_later = 0, primal_later = 0;
  for (size_t p = 1; p < warm.passes.size(); ++p) {
    EXPECT_LE(3 * warm.passes[p].iterations, warm.passes[0].iterations) << p;
    warm_later += warm.passes[p].iterations;
  }
  for (size_t p = 1; p < primal.passes.size(); ++p) primal_later += primal.passes[p].iterations;
  std::printf(
      "lunar case A, refine 1e-6: passes after the first %d iterations with multipliers, %d without\n",
      warm_later, primal_later);
  EXPECT_LT(warm_later, primal_later);
  EXPECT_NEAR(warm.outcome.objective, primal.outcome.objective, 1e-6 * primal.outcome.objective);
}

// Trapezoid refinement used to stall near its tolerance (segments just below it rising above once
// their neighbours were split, one or two a pass): the Van der Pol case from 20 segments to 1e-8.
TEST(Refine, TrapezoidDoesNotStallNearTheTolerance) {
  SolveRequest r = test::quiet_request("van-der-pol", "trapezoid", {20});
  RefineOptions o;
  o.tolerance = 1e-8;
  const RefineResult res = solve_refined(r, o);
  EXPECT_TRUE(res.met);
  EXPECT_EQ(res.outcome.result.status, SolveStatus::optimal);
  EXPECT_LE(static_cast<int>(res.passes.size()), o.max_passes + 1);
}

// With an objective criterion, a pass whose segments all meet the tolerance still refines until
// the objective settles.
TEST(Refine, TheObjectiveCriterion) {
  SolveRequest r = orbit_raising("hermite-simpson", 30);
  RefineOptions o;
  o.tolerance = 1e-5;
  const RefineResult plain = solve_refined(r, o);
  ASSERT_TRUE(plain.met);
  o.objective_tolerance = 1e-9;
  const RefineResult both = solve_refined(r, o);
  ASSERT_TRUE(both.met);
  ASSERT_GE(both.passes.size(), 2u);
  EXPECT_GT(both.passes.size(), plain.passes.size());
  const double last = both.passes.back().objective, before = both.passes[both.passes.size() - 2].objective;
  EXPECT_LE(std::abs(last - before), 1e-9 * (1 + std::abs(last)));
}

TEST(Continuation, MidwayBetweenGridPoints) {
  const GridSettings a = {{"isp", "5000"}, {"control", "angles"}, {"final_radius", "2"}};
  const GridSettings b = {{"isp", "5000"}, {"control", "angles"}, {"final_radius", "3"}};
  const auto mid = midway(a, b);
  ASSERT_TRUE(mid);
  EXPECT_EQ((*mid)[2].second, "2.5");
  EXPECT_EQ((*mid)[0].second, "5000");
  EXPECT_FALSE(midway(a, a));  // nothing to bisect
  const GridSettings c = {{"isp", "5000"}, {"control", "unit-vector"}, {"final_radius", "3"}};
  EXPECT_FALSE(midway(a, c));  // a setting that is not a number differs
  const GridSettings d = {{"isp", "5100"}, {"control", "angles"}, {"final_radius", "2.2"}};
  EXPECT_EQ((*midway(a, d))[2].second, "2.1");
}

}  // namespace

namespace {

// The hand-out order: a point waits while a running point is nearer to it than any converged one
// (the lunar robustness grid's case: the next inclination's first thrust level waits for this
// inclination's, rather than starting from another thrust level).
TEST(Continuation, APointWaitsWhileItsNearNeighbourRuns) {
  SolveRequest base;
  base.problem = "lunar-transfer";
  const std::string dir = testing::TempDir() + "lobatto-pick-" + std::to_string(::getpid());
  const SweepPlan plan = make_plan(base, {"isp=5000,5200", "gamma0=1e-4,2e-4,3e-4"}, dir);
  ASSERT_EQ(plan.points.size(),
            6u);  // (isp, gamma0) index: 0 (0,0), 1 (0,1), 2 (0,2), 3 (1,0), 4 (1,1), 5 (1,2)
  {
    SweepLedger ledger(plan);
    EXPECT_EQ(ledger.pick({0, 1, 2, 3, 4, 5}, {}), 0u);  // nothing converged or running: grid order
    EXPECT_EQ(ledger.pick({1, 2, 3, 4, 5}, {0}), 0u);    // nothing converged: grid order still
    PointRecord r;
    r.id = plan.points[1].id;
    r.settings = plan.points[1].settings;
    r.status = "optimal";
    r.sweep = plan.identity_hash();
    ledger.record(1, r);
    EXPECT_EQ(ledger.pick({2, 3, 4, 5}, {0}), 0u);  // 2: converged 1 at distance 1, running 0 at 4
    // 3 is nearer to the running 0 (1) than to the converged 1 (2): 4 goes first (converged 1 at 1)
    EXPECT_EQ(ledger.pick({3, 4, 5}, {0, 2}), 1u);
    EXPECT_EQ(ledger.pick({3}, {0, 2}), 0u);  // none qualifies: the first
    r.id = plan.points[2].id;
    r.settings = plan.points[2].settings;
    ledger.record(2, r);
    // 5's converged 2 and running 4 are both at distance 1: the tie goes to the earlier point, 2
    EXPECT_EQ(ledger.pick({3, 5}, {0, 4}), 1u);
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
