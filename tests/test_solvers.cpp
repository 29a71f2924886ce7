// The NLopt and Ceres back ends: published optima for every transcription on small meshes,
// option checking, honest statuses, and the ceres-feasibility presolve.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "framework/errors.h"
#include "framework/solution_io.h"
#include "tests/test_support.h"

using namespace lobatto;

namespace {

SolveOutcome run(const std::string& solver, const std::string& problem, const std::string& transcription,
                 int segments, std::vector<std::pair<std::string, std::string>> options = {},
                 const std::string& presolve = "") {
  SolveRequest r = test::quiet_request(problem, transcription, {segments});
  r.solver = solver;
  r.presolve = presolve;
  r.solver_options.values = std::move(options);
  return solve(r);
}

// The InputError message of f(), or "" if it throws none.
template <class F>
std::string input_error(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

struct Case {
  std::string solver, problem, transcription;
  int segments;
  std::vector<std::pair<std::string, std::string>> options = {};
};
std::string label(const Case& c) {
  return c.options.empty() ? c.solver : c.solver + "-" + c.options[0].second;
}
void PrintTo(const Case& c, std::ostream* os) {
  *os << label(c) << "/" << c.problem << "/" << c.transcription;
}

class BackEndOptimum : public ::testing::TestWithParam<Case> {};

// Every case is held to the 1e-3 relative error against the published optimum; the
// meshes are the smallest that allow it: the trapezoid's own O(h^2) error needs 20/100/40
// segments (brachistochrone / Bryson-Denham / orbit raising: 3.0e-4, 8.8e-4, 5.2e-4, the same
// with Ipopt), Hermite-Simpson and Gauss-Lobatto are far inside it from 5-10 segments. The
// meshes are kept small because NLopt's SLSQP is dense, O(n^3) per iteration.
TEST_P(BackEndOptimum, ReachesThePublishedOptimum) {
  const Case c = GetParam();
  const auto o = run(c.solver, c.problem, c.transcription, c.segments, c.options);
  ASSERT_EQ(o.result.status, SolveStatus::optimal) << o.result.message;
  ASSERT_TRUE(o.problem.published_value());
  const double pub = *o.problem.published_value();
  const double rel = std::abs(o.objective - pub) / std::abs(pub);
  std::printf("%s %s %s N=%d: %.9f vs %.8g (rel %.2e), %d iterations, %.3f s\n", label(c).c_str(),
              c.problem.c_str(), c.transcription.c_str(), c.segments, o.objective, pub, rel,
              o.result.iterations, o.result.wall_seconds);
  EXPECT_LT(rel, 1e-3);
  EXPECT_LT(o.result.max_violation, 1e-6);
  // The same NLP solved by Ipopt: the back end found the same optimum. 1e-5 relative, because
  // every back end stops at violations of 1e-8..1e-7 and the objective moves with them
  // (Bryson-Denham's constrained arc most: about 1e-6 between the three back ends).
  const auto ref = run("ipopt", c.problem, c.transcription, c.segments);
  ASSERT_EQ(ref.result.status, SolveStatus::optimal);
  EXPECT_NEAR(o.objective, ref.objective, 1e-5 * std::abs(ref.objective));
}

std::vector<Case> cases() {
  std::vector<Case> r;
  // ceres twice: its SQP (the default) and its augmented Lagrangian (method=al).
  const std::vector<std::pair<std::string, std::vector<std::pair<std::string, std::string>>>> back_ends = {
      {"nlopt", {}}, {"ceres", {}}, {"ceres", {{"method", "al"}}}};
  for (const auto& [s, o] : back_ends) {
    r.push_back({s, "brachistochrone", "trapezoid", 20, o});
    r.push_back({s, "brachistochrone", "hermite-simpson", 10, o});
    r.push_back({s, "brachistochrone", "gauss-lobatto-7", 10, o});
    r.push_back({s, "bryson-denham", "trapezoid", 100, o});
    r.push_back({s, "bryson-denham", "hermite-simpson", 10, o});
    r.push_back({s, "bryson-denham", "gauss-lobatto-7", 10, o});
    r.push_back({s, "orbit-raising", "trapezoid", 40, o});
    r.push_back({s, "orbit-raising", "hermite-simpson", 10, o});
    r.push_back({s, "orbit-raising", "gauss-lobatto-7", 5, o});  // 10 segments: 9 s with SLSQP
  }
  return r;
}

INSTANTIATE_TEST_SUITE_P(Solvers, BackEndOptimum, ::testing::ValuesIn(cases()), [](const auto& info) {
  std::string s = label(info.param) + "_" + info.param.problem + "_" + info.param.transcription;
  for (char& ch : s)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return s;
});

TEST(SolverOptions, UnknownKeysAreRefusedWithTheValidOnes) {
  auto nlopt = make_solver("nlopt");
  std::string m = input_error([&] { nlopt->check_options({{{"maxevals", "3"}}}); });
  EXPECT_NE(m.find("unknown nlopt option 'maxevals'"), std::string::npos) << m;
  for (const char* k : {"algorithm", "local", "constraint_tol", "xtol_rel", "ftol_rel", "maxeval", "maxtime"})
    EXPECT_NE(m.find(k), std::string::npos) << k << " missing from: " << m;

  auto ceres = make_solver("ceres");
  m = input_error([&] { ceres->check_options({{{"max_iter", "3"}}}); });
  EXPECT_NE(m.find("unknown ceres option 'max_iter'"), std::string::npos) << m;
  for (const char* k : {"method", "max_outer", "max_inner", "constraint_tol", "penalty0", "qp_penalty"})
    EXPECT_NE(m.find(k), std::string::npos) << k << " missing from: " << m;

  EXPECT_NE(input_error([&] { nlopt->check_options({{{"maxeval", "abc"}}}); }), "");
  EXPECT_NE(input_error([&] { ceres->check_options({{{"method", "al"}, {"penalty0", "-1"}}}); }), "");
  m = input_error([&] { ceres->check_options({{{"method", "al"}, {"objective", "exact"}}}); });
  EXPECT_NE(m.find("model or sqrt"), std::string::npos) << m;
  m = input_error([&] { ceres->check_options({{{"method", "newton"}}}); });
  EXPECT_NE(m.find("al or sqp"), std::string::npos) << m;
  // An option the chosen method does not read is refused, not ignored.
  m = input_error([&] { ceres->check_options({{{"objective", "sqrt"}}}); });
  EXPECT_NE(m.find("is for method=al"), std::string::npos) << m;
  m = input_error([&] { ceres->check_options({{{"penalty0", "100"}}}); });
  EXPECT_NE(m.find("is for method=al"), std::string::npos) << m;
  m = input_error([&] { ceres->check_options({{{"method", "al"}, {"qp_penalty", "1e6"}}}); });
  EXPECT_NE(m.find("is for method=sqp"), std::string::npos) << m;
  EXPECT_EQ(input_error([&] { ceres->check_options({{{"qp_penalty", "1e6"}}}); }), "");
  EXPECT_EQ(input_error([&] { ceres->check_options({{{"method", "al"}, {"objective", "sqrt"}}}); }), "");
}

TEST(SolverOptions, UnknownAlgorithmsAreRefusedWithTheValidOnes) {
  auto nlopt = make_solver("nlopt");
  std::string m = input_error([&] { nlopt->check_options({{{"algorithm", "simplex"}}}); });
  EXPECT_NE(m.find("unknown algorithm 'simplex'"), std::string::npos) << m;
  for (const char* a : {"slsqp", "auglag", "LD_SLSQP", "LD_AUGLAG", "LD_AUGLAG_EQ", "LD_CCSAQ"})
    EXPECT_NE(m.find(a), std::string::npos) << a << " missing from: " << m;
  // A real NLopt algorithm that takes no constraints at all.
  m = input_error([&] { nlopt->check_options({{{"algorithm", "LD_LBFGS"}}}); });
  EXPECT_NE(m.find("cannot take the constraints"), std::string::npos) << m;
  // 'local' belongs to the AUGLAG family only.
  EXPECT_NE(input_error([&] { nlopt->check_options({{{"local", "mma"}}}); }), "");
  EXPECT_NE(input_error([&] { nlopt->check_options({{{"algorithm", "auglag"}, {"local", "bfgs"}}}); }), "");
  EXPECT_EQ(input_error([&] { nlopt->check_options({{{"algorithm", "auglag"}, {"local", "mma"}}}); }), "");
  // An inequality-only algorithm cannot take the defects, which are equalities.
  m = input_error([] { run("nlopt", "brachistochrone", "hermite-simpson", 5, {{"algorithm", "LD_CCSAQ"}}); });
  EXPECT_NE(m.find("inequality constraints only"), std::string::npos) << m;
}

TEST(SolverOptions, AuglagReachesTheOptimum) {
  // NLopt's AUGLAG with LBFGS, also through the LD_AUGLAG name (whose default local optimizer
  // crashes NLopt 2.7.1 unless the back end supplies one).
  for (const char* a : {"auglag", "LD_AUGLAG"}) {
    const auto o = run("nlopt", "brachistochrone", "hermite-simpson", 10, {{"algorithm", a}});
    EXPECT_EQ(o.result.status, SolveStatus::optimal) << a << ": " << o.result.message;
    EXPECT_NEAR(o.objective, 1.8016, 1e-3 * 1.8016) << a;
  }
}

TEST(SolverStatus, AnNloptRunCutShortIsNotOptimal) {
  const auto o = run("nlopt", "orbit-raising", "hermite-simpson", 10, {{"maxeval", "3"}});
  EXPECT_NE(o.result.status, SolveStatus::optimal) << o.result.message;
  EXPECT_EQ(o.result.status, SolveStatus::iteration_limit) << o.result.message;
  EXPECT_EQ(o.result.x.size(), static_cast<size_t>(o.variables));
  EXPECT_EQ(o.result.lambda.size(), static_cast<size_t>(o.constraints));
  EXPECT_LE(o.result.iterations, 3);
}

// SolverOptions::stop_early: Ipopt asks it once an iteration with its iterate; the first
// non-empty answer ends the solve there as a failure that says why.
TEST(SolverStatus, AnIpoptRunStoppedEarlyFailsWithTheReason) {
  SolveRequest r = test::quiet_request("orbit-raising", "hermite-simpson", {10});
  int calls = 0;
  size_t finite = 0;
  r.solver_options.stop_early = [&](const double* x, double dual) -> std::string {
    ++calls;
    finite += std::isfinite(x[0]) && std::isfinite(dual);
    return calls == 3 ? "three are enough" : "";
  };
  const auto o = solve(r);
  EXPECT_EQ(o.result.status, SolveStatus::failed) << o.result.message;
  EXPECT_EQ(o.result.message, "Ipopt: stopped early: three are enough");
  EXPECT_EQ(calls, 3);
  EXPECT_EQ(finite, 3u);
  EXPECT_LE(o.result.iterations, 3);
  EXPECT_EQ(o.result.x.size(), static_cast<size_t>(o.variables));
}

TEST(SolverStatus, ACeresAugmentedLagrangianRunCutShortIsNotOptimal) {
  const auto o = run("ceres", "orbit-raising", "hermite-simpson", 10, {{"method", "al"}, {"max_outer", "1"}});
  EXPECT_EQ(o.result.status, SolveStatus::iteration_limit) << o.result.message;
}

TEST(SolverStatus, ACeresSqpRunCutShortIsNotOptimal) {
  const auto o = run("ceres", "orbit-raising", "hermite-simpson", 10, {{"max_outer", "2"}});
  EXPECT_EQ(o.result.status, SolveStatus::iteration_limit) << o.result.message;
  EXPECT_EQ(o.result.iterations, 2);
  EXPECT_GT(o.result.max_violation, 1e-6);
}

TEST(SolverPresolve, CeresFeasibilityReducesTheViolationOfTheDefaultGuess) {
  const auto o = run("ipopt", "orbit-raising", "hermite-simpson", 10, {}, "ceres-feasibility");
  std::printf("presolve: scaled max violation %.3e -> %.3e\n", o.presolve_violation_before,
              o.presolve_violation_after);
  EXPECT_GT(o.presolve_violation_before, 0);
  EXPECT_GE(o.presolve_violation_after, 0);
  EXPECT_LT(o.presolve_violation_after, o.presolve_violation_before);
  EXPECT_EQ(o.result.status, SolveStatus::optimal) << o.result.message;
  EXPECT_NEAR(o.objective, 1.52528, 1e-3 * 1.52528);
  const auto j = solution_json(o);
  ASSERT_TRUE(j.contains("presolve"));
  EXPECT_EQ(j["presolve"]["name"], "ceres-feasibility");
  EXPECT_DOUBLE_EQ(j["presolve"]["violation_after"].get<double>(), o.presolve_violation_after);
  // Without a presolve the outcome says so and the JSON has no presolve object.
  const auto plain = run("ipopt", "orbit-raising", "hermite-simpson", 10);
  EXPECT_EQ(plain.presolve_violation_before, -1);
  EXPECT_FALSE(solution_json(plain).contains("presolve"));
}

TEST(SolverPresolve, UnknownPresolveIsRefusedWithTheValidOnes) {
  SolveRequest r;
  r.problem = "orbit-raising";
  r.presolve = "feasibility";
  const std::string m = input_error([&] { validate(r); });
  EXPECT_NE(m.find("unknown presolve 'feasibility'; valid: ceres-feasibility"), std::string::npos) << m;
}

}  // namespace

// The ceres augmented Lagrangian (method=al) starts from least-squares multipliers (min |grad f + C^T lambda|
// over the free variables). Started at Ipopt's optimum of the lunar transfer (case A, 10 + 5 segments) it
// must stay there: with zero multipliers its first, weakly penalised subproblems left that point
// for an infeasible 0.8-day transfer.
TEST(SolverStatus, CeresStartedAtAnOptimumStaysThere) {
  SolveRequest r;
  r.problem = "lunar-transfer";
  r.case_name = "A";
  r.segments = {10, 5};
  r.verify = false;
  r.solver_options.quiet = true;
  const auto ipopt = solve(r);
  ASSERT_EQ(ipopt.result.status, SolveStatus::optimal) << ipopt.result.message;
  r.solver = "ceres";
  r.solver_options.values = {{"method", "al"}};
  r.guess = ipopt.trajectory;
  const auto ceres = solve(r);
  EXPECT_EQ(ceres.result.status, SolveStatus::optimal) << ceres.result.message;
  EXPECT_NEAR(ceres.objective, ipopt.objective, 1e-7 * ipopt.objective);
  EXPECT_LE(ceres.result.iterations, 5) << ceres.result.message;
}

// The flagship with the Ceres SQP from the paper's guess (the uncoupled spirals), on the default
// mesh: it converges, to Ipopt's optimum (both reach TOF 33.7104 days; docs/solvers.md). About
// 30 s, so the suite's name keeps it out of the sanitizer run like the other back-end solves.
TEST(SolversLunar, CeresSqpSolvesCaseAFromThePapersGuess) {
  SolveRequest r;
  r.problem = "lunar-transfer";
  r.case_name = "A";
  r.verify = false;
  r.solver_options.quiet = true;
  const auto ipopt = solve(r);
  ASSERT_EQ(ipopt.result.status, SolveStatus::optimal) << ipopt.result.message;
  r.solver = "ceres";  // its default method, sqp
  const auto ceres = solve(r);
  ASSERT_EQ(ceres.result.status, SolveStatus::optimal) << ceres.result.message;
  // Optimal means the scaled rows within constraint_tol = 1e-8; the worst unscaled row is the
  // link's position (about 4e-6 moon radii, 7 m: its scale factor is small).
  EXPECT_LT(ceres.result.max_violation, 1e-5);
  EXPECT_NEAR(ceres.objective, ipopt.objective, 1e-6 * ipopt.objective);
  std::printf("ceres sqp: TOF %.6f days (ipopt %.6f), %d iterations, %.1f s\n",
              ceres.summary["tof_days"].get<double>(), ipopt.summary["tof_days"].get<double>(),
              ceres.result.iterations, ceres.result.wall_seconds);
}
