// Costates from the Radau multipliers (the transformed adjoint mapping) against analytic costates.
#include <gtest/gtest.h>

#include <cmath>

#include "tests/test_support.h"

using namespace lobatto;

namespace {

// min (1/2) int_0^T x^2 + u^2 dt, x' = u, x(0) = 1, x(T) free: x = cosh(T - t) / cosh T, and the
// costate lambda = -u = sinh(T - t) / cosh T, with H = 1 / (2 cosh^2 T) along the phase.
SolveOutcome linear_quadratic(int segments, int degree, double T) {
  Phase ph("lq", [](const auto*, const auto* u, const auto&, auto* dx) { dx[0] = u[0]; });
  ph.states({{"x", -5, 5}}).controls({{"u", -5, 5}}).time(0.0, T).initial({1.0}).segments(segments);
  ph.segment_degrees({degree});
  ph.integral_cost(
      [](const auto* x, const auto* u, const auto&) { return 0.5 * (x[0] * x[0] + u[0] * u[0]); });
  Problem p;
  p.add(ph);
  return test::solve_with(p, "radau", false, {{"tol", "1e-12"}});
}

double costate_error(const SolveOutcome& o, double T, double* hamiltonian_error) {
  const auto& tr = o.trajectory.phases[0];
  EXPECT_EQ(tr.costates.size(), tr.time.size());
  EXPECT_EQ(tr.hamiltonian.size(), tr.time.size());
  double e = 0, eh = 0;
  for (int k = 0; k < tr.size(); ++k) {
    const double t = tr.time[k];
    e = std::max(e, std::abs(tr.costates[k][0] - std::sinh(T - t) / std::cosh(T)));
    eh = std::max(eh, std::abs(tr.hamiltonian[k] - 0.5 / (std::cosh(T) * std::cosh(T))));
  }
  *hamiltonian_error = eh;
  return e;
}

TEST(Costates, LinearQuadraticMatchesTheAnalyticCostateAndTightensWithTheMesh) {
  const double T = 2.0;
  double previous = INFINITY;
  for (const auto& [segments, degree] :
       {std::pair{2, 3}, std::pair{4, 3}, std::pair{4, 6}, std::pair{8, 8}}) {
    const SolveOutcome o = linear_quadratic(segments, degree, T);
    ASSERT_EQ(o.result.status, SolveStatus::optimal) << o.result.message;
    double eh = 0;
    const double e = costate_error(o, T, &eh);
    std::printf("lq radau %d segments of degree %d: costate error %.2e, Hamiltonian error %.2e\n", segments,
                degree, e, eh);
    EXPECT_LT(e, previous) << segments << ":" << degree;
    previous = e;
  }
  EXPECT_LT(previous, 1e-9);
}

// Minimum time: lambda_x and lambda_y are constant, lambda_v(tf) = 0 (v free), H = -1 along the
// phase, and dH/dtheta = 0 at the collocation points. (The multipliers are as accurate as the
// NLP's dual tolerance: at Ipopt's default tol the spread of lambda_x is 4e-3 of it.)
TEST(Costates, BrachistochroneHasConstantPositionCostatesAndHamiltonianMinusOne) {
  SolveRequest r;
  r.problem = "brachistochrone";
  r.transcription = "radau";
  r.verify = false;
  r.solver_options.quiet = true;
  r.solver_options.values = {{"tol", "1e-12"}};
  const SolveOutcome o = solve(r);
  ASSERT_EQ(o.result.status, SolveStatus::optimal);
  const auto& tr = o.trajectory.phases[0];
  ASSERT_EQ(tr.costates.size(), tr.time.size());
  const double g = 9.80665;
  double spread_x = 0, spread_y = 0, h = 0, stationarity = 0;
  for (int k = 0; k < tr.size(); ++k) {
    const auto& l = tr.costates[k];
    spread_x = std::max(spread_x, std::abs(l[0] - tr.costates.back()[0]));
    spread_y = std::max(spread_y, std::abs(l[1] - tr.costates.back()[1]));
    h = std::max(h, std::abs(tr.hamiltonian[k] + 1.0));
    if (k == 0) continue;  // the start is not collocated
    const double th = tr.controls[k][0], v = tr.states[k][2];
    stationarity = std::max(
        stationarity, std::abs(l[0] * v * std::cos(th) + l[1] * v * std::sin(th) - l[2] * g * std::sin(th)));
  }
  std::printf(
      "brachistochrone radau: lambda_x spread %.2e, lambda_y spread %.2e, |H + 1| %.2e, dH/dtheta %.2e, "
      "lambda_v(tf) %.2e\n",
      spread_x, spread_y, h, stationarity, tr.costates.back()[2]);
  EXPECT_LT(spread_x, 1e-6);
  EXPECT_LT(spread_y, 1e-6);
  EXPECT_LT(h, 1e-6);
  EXPECT_LT(stationarity, 1e-6);
  EXPECT_LT(std::abs(tr.costates.back()[2]), 1e-6);
  EXPECT_GT(std::abs(tr.costates[0][0]), 0.01);  // not trivially zero
}

// The same checks on every transcription (the fixed schemes by their own rule, docs/
// transcriptions.md), each against its analytic costates on three meshes, each finer than the
// last: the error must fall with the mesh and end below the scheme's stated bound.
struct MeshCase {
  std::string transcription;
  std::vector<int> segments;  // three meshes, coarse to fine
  double final_bound;         // on the finest mesh
};

SolveOutcome solve_request(const std::string& problem, const std::string& transcription, int segments) {
  SolveRequest r;
  r.problem = problem;
  r.transcription = transcription;
  r.segments = {segments};
  r.verify = false;
  r.solver_options.quiet = true;
  r.solver_options.values = {{"tol", "1e-12"}};
  return solve(r);
}

// The largest |costate - analytic| and |H - analytic H| over the points accepted by `use`.
struct CostateErrors {
  double costate = 0, hamiltonian = 0;
};
template <class Analytic, class Use>
CostateErrors errors_against(const PhaseTrajectory& tr, Analytic analytic, double h_exact, Use use) {
  EXPECT_EQ(tr.costates.size(), tr.time.size());
  EXPECT_EQ(tr.hamiltonian.size(), tr.time.size());
  CostateErrors e;
  for (int k = 0; k < tr.size() && k < static_cast<int>(tr.costates.size()); ++k) {
    if (!use(tr.time[k])) continue;
    const std::vector<double> l = analytic(tr.time[k]);
    for (size_t r = 0; r < l.size(); ++r) e.costate = std::max(e.costate, std::abs(tr.costates[k][r] - l[r]));
    e.hamiltonian = std::max(e.hamiltonian, std::abs(tr.hamiltonian[k] - h_exact));
  }
  return e;
}

// min (1/2) int_0^T x^2 + u^2 dt, x' = -x + u, x(0) = 1, x(T) = 1.5 (the linear hypersensitive
// problem): x = c1 e^{at} + c2 e^{-at}, a = sqrt 2, u = -lambda, lambda = -(x' + x).
SolveOutcome linear_hypersensitive(const std::string& transcription, int segments, double T) {
  Phase ph("arc", [](const auto* x, const auto* u, const auto&, auto* dx) { dx[0] = -x[0] + u[0]; });
  ph.states({{"x", -10, 10}}).controls({{"u", -10, 10}}).time(0.0, T).initial({1.0}).final({1.5});
  ph.segments(segments).integral_cost(
      [](const auto* x, const auto* u, const auto&) { return 0.5 * (x[0] * x[0] + u[0] * u[0]); });
  Problem p;
  p.add(ph);
  return test::solve_with(p, transcription, false, {{"tol", "1e-12"}});
}

class CostatesOnEveryTranscription : public ::testing::TestWithParam<std::string> {};

TEST_P(CostatesOnEveryTranscription, LinearHypersensitiveTightensWithTheMesh) {
  const double T = 10, a = std::sqrt(2.0);
  const double c1 = (1.5 - std::exp(-a * T)) / (std::exp(a * T) - std::exp(-a * T)), c2 = 1 - c1;
  const auto lambda = [&](double t) {
    return std::vector<double>{-(a + 1) * c1 * std::exp(a * t) + (a - 1) * c2 * std::exp(-a * t)};
  };
  // H is constant; at t = 0: x = 1, u = -lambda(0).
  const double l0 = lambda(0)[0], h_exact = 0.5 * (1 + l0 * l0) + l0 * (-1 - l0);
  const std::string tr = GetParam();
  const MeshCase c = tr == "radau"             ? MeshCase{tr, {4, 8, 16}, 2e-4}
                     : tr == "gauss-lobatto-7" ? MeshCase{tr, {5, 10, 20}, 1e-2}
                                               : MeshCase{tr, {20, 40, 80}, 5e-2};
  double previous = INFINITY, previous_h = INFINITY;
  CostateErrors last;
  for (int n : c.segments) {
    const SolveOutcome o = linear_hypersensitive(tr, n, T);
    ASSERT_EQ(o.result.status, SolveStatus::optimal) << o.result.message;
    last = errors_against(o.trajectory.phases[0], lambda, h_exact, [](double) { return true; });
    std::printf("hypersensitive %s %d segments: costate error %.2e, Hamiltonian error %.2e\n", tr.c_str(), n,
                last.costate, last.hamiltonian);
    EXPECT_LT(last.costate, previous) << n;
    EXPECT_LT(last.hamiltonian, previous_h) << n;
    previous = last.costate;
    previous_h = last.hamiltonian;
  }
  EXPECT_LT(last.costate, c.final_bound);
  EXPECT_LT(last.hamiltonian, 2 * c.final_bound);
}

TEST_P(CostatesOnEveryTranscription, BrysonDenhamUnconstrainedArcs) {
  // l = 1/9: on t <= 3l, lambda_x = 2/(9 l^2) and lambda_v = (2/(3l))(1 - t/(3l)); mirrored
  // (lambda_x negated) on t >= 1 - 3l; H = 0. The constrained arc between is left out, with a
  // margin at the junctions, where the multipliers of x <= l enter. The optimal x is cubic on
  // those arcs, so Hermite-Simpson, Gauss-Lobatto and Radau (degree >= 3) hold it exactly: what
  // is left is the interior point's, its barrier's pull on the many active rows of the
  // constrained arc (it grows with their number, shrinks with tol), so for them the bound is on
  // every mesh; the trapezoid's must fall with the mesh. Ipopt's bound relaxation (1e-8 of each
  // bound) is off, else it moves lambda_x by 1e-4.
  const double l = 1.0 / 9.0;
  const auto lambda = [&](double t) {
    if (t <= 0.5) return std::vector<double>{2 / (9 * l * l), (2 / (3 * l)) * (1 - t / (3 * l))};
    return std::vector<double>{-2 / (9 * l * l), (2 / (3 * l)) * (1 - (1 - t) / (3 * l))};
  };
  const auto unconstrained = [&](double t) { return t < 3 * l - 0.05 || t > 1 - 3 * l + 0.05; };
  const std::string tr = GetParam();
  const bool exact = tr != "trapezoid";
  const MeshCase c = exact ? MeshCase{tr, {6, 12, 24}, 1e-4} : MeshCase{tr, {30, 60, 120}, 3e-2};
  double previous = INFINITY;
  for (int n : c.segments) {
    SolveRequest r;
    r.problem = "bryson-denham";
    r.transcription = tr;
    r.segments = {n};
    r.verify = false;
    r.solver_options.quiet = true;
    r.solver_options.values = {{"tol", "1e-12"}, {"bound_relax_factor", "0"}};
    const SolveOutcome o = solve(r);
    ASSERT_EQ(o.result.status, SolveStatus::optimal) << o.result.message;
    const CostateErrors e = errors_against(o.trajectory.phases[0], lambda, 0.0, unconstrained);
    std::printf("bryson-denham %s %d segments: costate error %.2e, Hamiltonian error %.2e\n", tr.c_str(), n,
                e.costate, e.hamiltonian);
    if (exact) {
      EXPECT_LT(e.costate, c.final_bound) << n;
      EXPECT_LT(e.hamiltonian, c.final_bound) << n;
    } else {
      EXPECT_LT(e.costate, previous) << n;
    }
    previous = e.costate;
  }
  EXPECT_LT(previous, c.final_bound);
}

TEST_P(CostatesOnEveryTranscription, BrachistochroneConstantPositionCostates) {
  const std::string tr = GetParam();
  // lambda_x, lambda_y constant on every mesh; H -> -1 and lambda_v(tf) -> 0 with the mesh.
  const MeshCase c = tr == "radau"             ? MeshCase{tr, {4, 8, 16}, 1e-7}
                     : tr == "gauss-lobatto-7" ? MeshCase{tr, {4, 8, 16}, 5e-6}
                                               : MeshCase{tr, {10, 20, 40}, 2e-3};
  double previous_h = INFINITY, previous_v = INFINITY;
  for (int n : c.segments) {
    const SolveOutcome o = solve_request("brachistochrone", tr, n);
    ASSERT_EQ(o.result.status, SolveStatus::optimal) << o.result.message;
    const auto& p = o.trajectory.phases[0];
    ASSERT_EQ(p.costates.size(), p.time.size());
    double spread_x = 0, spread_y = 0, h = 0;
    for (int k = 0; k < p.size(); ++k) {
      spread_x = std::max(spread_x, std::abs(p.costates[k][0] - p.costates.back()[0]));
      spread_y = std::max(spread_y, std::abs(p.costates[k][1] - p.costates.back()[1]));
      h = std::max(h, std::abs(p.hamiltonian[k] + 1.0));
    }
    std::printf(
        "brachistochrone %s %d segments: lambda_x spread %.2e, lambda_y spread %.2e, |H + 1| %.2e, "
        "lambda_v(tf) %.2e\n",
        tr.c_str(), n, spread_x, spread_y, h, p.costates.back()[2]);
    EXPECT_LT(spread_x, 1e-6) << n;
    EXPECT_LT(spread_y, 1e-6) << n;
    EXPECT_GT(std::abs(p.costates[0][0]), 0.01) << n;  // not trivially zero
    // (falling until the dual tolerance's floor, 1e-7)
    EXPECT_LT(h, std::max(previous_h, 1e-7)) << n;
    EXPECT_LT(std::abs(p.costates.back()[2]), std::max(previous_v, 1e-7)) << n;
    previous_h = h;
    previous_v = std::abs(p.costates.back()[2]);
  }
  EXPECT_LT(previous_h, c.final_bound);
  EXPECT_LT(previous_v, c.final_bound);
}

INSTANTIATE_TEST_SUITE_P(Transcriptions, CostatesOnEveryTranscription,
                         ::testing::Values("trapezoid", "hermite-simpson", "gauss-lobatto-7", "radau"),
                         [](const auto& info) {
                           std::string n = info.param;
                           for (char& c : n)
                             if (c == '-') c = '_';
                           return n;
                         });

}  // namespace
