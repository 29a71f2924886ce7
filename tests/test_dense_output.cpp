// Dense output (framework/dense_output.h): the samples are the points' own values at the points
// and each segment's interpolants between them, formed here independently of the library; and
// they are dense enough that re-flying lunar case A under their linear interpolation lands where
// the solution does.
#include <gtest/gtest.h>

#include <cmath>

#include "framework/dense_output.h"
#include "tests/test_support.h"

using namespace lobatto;

namespace {

// The samples of a solved phase at its points: every point's time is a sample, with its values.
void expect_points_among_samples(const PhaseTrajectory& p, const PhaseTrajectory& d) {
  size_t j = 0;
  for (int k = 0; k < p.size(); ++k) {
    while (j < d.time.size() && d.time[j] < p.time[k]) ++j;
    ASSERT_LT(j, d.time.size()) << "point " << k;
    ASSERT_EQ(d.time[j], p.time[k]) << "point " << k;
    EXPECT_EQ(d.states[j], p.states[k]) << "point " << k;
    EXPECT_EQ(d.controls[j], p.controls[k]) << "point " << k;
  }
}

double lagrange(const std::vector<double>& t, const std::vector<double>& v, double x) {
  double r = 0;
  for (size_t i = 0; i < t.size(); ++i) {
    double w = 1;
    for (size_t j = 0; j < t.size(); ++j)
      if (j != i) w *= (x - t[j]) / (t[i] - t[j]);
    r += w * v[i];
  }
  return r;
}

TEST(DenseOutput, HermiteSimpsonSamplesAreTheCubicHermiteStatesAndQuadraticControls) {
  const SolveOutcome o = test::solve_named("brachistochrone", "hermite-simpson", {8});
  ASSERT_EQ(o.result.status, SolveStatus::optimal);
  const PhaseTrajectory& p = o.trajectory.phases[0];
  const PhaseTrajectory d = dense_samples(p, 10);
  ASSERT_EQ(p.segments.size(), 8u);
  EXPECT_EQ(d.time.size(), 8u * 10 + 1);  // 10 steps a segment; the midpoints are among them
  expect_points_among_samples(p, d);
  double state_error = 0, control_error = 0;
  for (size_t j = 0; j < d.time.size(); ++j) {
    const double t = d.time[j];
    int s = 0;
    while (s + 1 < 8 && t > p.time[p.segments[s].last]) ++s;
    const int a = p.segments[s].first, m = a + 1, b = p.segments[s].last;
    const double h = p.time[b] - p.time[a], x = (t - p.time[a]) / h;
    // the cubic Hermite basis on [0, 1]
    const double h00 = 2 * x * x * x - 3 * x * x + 1, h10 = x * x * x - 2 * x * x + x;
    const double h01 = -2 * x * x * x + 3 * x * x, h11 = x * x * x - x * x;
    for (int r = 0; r < 3; ++r) {
      const double cubic = h00 * p.states[a][r] + h10 * h * p.derivatives[a][r] + h01 * p.states[b][r] +
                           h11 * h * p.derivatives[b][r];
      state_error = std::max(state_error, std::abs(d.states[j][r] - cubic));
    }
    const double quadratic = lagrange({p.time[a], p.time[m], p.time[b]},
                                      {p.controls[a][0], p.controls[m][0], p.controls[b][0]}, t);
    control_error = std::max(control_error, std::abs(d.controls[j][0] - quadratic));
  }
  EXPECT_LT(state_error, 1e-12);
  EXPECT_LT(control_error, 1e-12);
}

TEST(DenseOutput, RadauSamplesAreTheLagrangeStatesAndCollocationPointControls) {
  const SolveOutcome o = test::solve_named("brachistochrone", "radau", {4});
  ASSERT_EQ(o.result.status, SolveStatus::optimal);
  const PhaseTrajectory& p = o.trajectory.phases[0];
  const PhaseTrajectory d = dense_samples(p, 7);
  expect_points_among_samples(p, d);
  double state_error = 0, control_error = 0, jump = 0;
  for (size_t j = 0; j < d.time.size(); ++j) {
    const double t = d.time[j];
    size_t s = 0;
    while (s + 1 < p.segments.size() && t > p.time[p.segments[s].last]) ++s;
    const auto& seg = p.segments[s];
    if (t == p.time[seg.first]) continue;  // a point: checked above
    std::vector<double> ts, xs, tc, uc;
    for (int k = seg.first; k <= seg.last; ++k) {
      ts.push_back(p.time[k]);
      xs.push_back(p.states[k][2]);
      if (k > seg.first) tc.push_back(p.time[k]), uc.push_back(p.controls[k][0]);
    }
    state_error = std::max(state_error, std::abs(d.states[j][2] - lagrange(ts, xs, t)));
    control_error = std::max(control_error, std::abs(d.controls[j][0] - lagrange(tc, uc, t)));
  }
  // Radau's controls jump at segment ends (each segment's polynomial is its own): the dense
  // output keeps the point's value there, which is the segment before's.
  for (size_t s = 1; s < p.segments.size(); ++s) {
    const auto& seg = p.segments[s];
    std::vector<double> tc, uc;
    for (int k = seg.first + 1; k <= seg.last; ++k) tc.push_back(p.time[k]), uc.push_back(p.controls[k][0]);
    jump = std::max(jump, std::abs(lagrange(tc, uc, p.time[seg.first]) - p.controls[seg.first][0]));
  }
  EXPECT_LT(state_error, 1e-12);
  EXPECT_LT(control_error, 1e-12);
  std::printf("radau control jump at segment ends: %.2e\n", jump);
}

// Re-flown from the dense samples, with only straight lines between them for the controls, lunar
// case A reaches the final semi-major axis of the solution to 1e-5 (the points alone miss by
// about 1e-2). The departure's segments span a revolution or more: it takes 250 samples a segment.
TEST(DenseOutput, LunarCaseAReflownFromTheDenseOutputLinearlyReachesTheFinalA) {
  SolveRequest r;
  r.problem = "lunar-transfer";
  r.case_name = "A";
  r.verify = false;
  r.solver_options.quiet = true;
  const SolveOutcome o = solve(r);
  ASSERT_EQ(o.result.status, SolveStatus::optimal);
  ASSERT_EQ(o.dense.size(), 2u);
  Trajectory dense{o.dense, o.trajectory.parameters};
  Trajectory points{{}, o.trajectory.parameters};
  for (const auto& p : o.trajectory.phases) {
    PhaseTrajectory q = p;
    q.segments.clear();  // linear between the points
    q.derivatives.clear();
    points.phases.push_back(q);
  }
  const auto from_dense = verify(o.problem, dense);
  const auto from_points = verify(o.problem, points);
  for (int ip = 0; ip < 2; ++ip) {
    const double a = o.trajectory.phases[ip].states.back()[0];
    const double e_dense = from_dense[ip].final_error[0] / a, e_points = from_points[ip].final_error[0] / a;
    std::printf("%s: final a re-flown from %zu dense samples %.2e, from %d points %.2e (relative)\n",
                o.trajectory.phases[ip].name.c_str(), o.dense[ip].time.size(), e_dense,
                o.trajectory.phases[ip].size(), e_points);
    EXPECT_LT(e_dense, 1e-5);
    EXPECT_GT(e_points, 10 * e_dense);  // the dense samples are what makes the difference
  }
}

}  // namespace
