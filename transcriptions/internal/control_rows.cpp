#include "transcriptions/internal/control_rows.h"

#include <algorithm>
#include <cmath>

namespace lobatto::collocation {

Eigen::MatrixXd lagrange_derivatives(const std::vector<double>& points, const std::vector<double>& at) {
  const int n = static_cast<int>(points.size());
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(static_cast<int>(at.size()), n);
  for (size_t j = 0; j < at.size(); ++j)
    for (int i = 0; i < n; ++i)
      // l_i'(t) = sum_{m != i} 1 / (p_i - p_m) prod_{k != i, m} (t - p_k) / (p_i - p_k)
      for (int m = 0; m < n; ++m) {
        if (m == i) continue;
        double term = 1.0 / (points[i] - points[m]);
        for (int k = 0; k < n; ++k)
          if (k != i && k != m) term *= (at[j] - points[k]) / (points[i] - points[k]);
        D(static_cast<int>(j), i) += term;
      }
  return D;
}

namespace {

// Segment s's control interpolant: the points it passes through (positions in the segment).
std::vector<int> interpolant_points(const CollocationScheme& sc) {
  std::vector<int> r;
  for (int j = sc.collocates_start ? 0 : 1; j < sc.points(); ++j) r.push_back(j);
  return r;
}

struct SegmentRates {
  std::vector<int> support;  // the interpolant's points
  std::vector<int> at;       // the points its rate is taken at
  Eigen::MatrixXd D;         // at x support, by the segment's own s in [0, 1]
};

SegmentRates segment_rates(const CollocationScheme& sc) {
  SegmentRates r;
  r.support = interpolant_points(sc);
  // A line has one rate: one row, not one per point.
  if (r.support.size() <= 2)
    r.at = {0};
  else
    for (int j = 0; j < sc.points(); ++j) r.at.push_back(j);
  std::vector<double> ps, as;
  for (const int j : r.support) ps.push_back(sc.s[j]);
  for (const int j : r.at) as.push_back(sc.s[j]);
  r.D = r.support.size() < 2 ? Eigen::MatrixXd::Zero(static_cast<int>(as.size()), 1)
                             : lagrange_derivatives(ps, as);
  return r;
}

// The rate's row of point `at_index` of segment s, times h (so linear): D u.
LinearRow rate_times_h(const PhaseLayout& L, int s, const SegmentRates& sr, int at_index, int r) {
  LinearRow row;
  for (size_t i = 0; i < sr.support.size(); ++i) {
    row.c.push_back(sr.D(at_index, static_cast<int>(i)));
    row.vars.push_back(L.control_variable(L.point(s, sr.support[i]), r));
  }
  return row;
}

// Bounds on control r's rate: D u - bound sigma (tf - t0), >= 0 for a lower bound, <= 0 for an upper.
void add_rate_bounds(const PhaseLayout& L, const std::vector<SegmentRates>& rates, int r,
                     const Phase::ControlSmoothness& c, const std::string& what,
                     std::vector<LinearRow>& rows) {
  for (int s = 0; s < L.S; ++s) {
    const SegmentRates& sr = rates[s];
    const double sigma = L.seg_len[s];
    for (size_t a = 0; a < sr.at.size(); ++a)
      for (const bool lower : {true, false}) {
        const double bound = lower ? c.rate_lower : c.rate_upper;
        if (!std::isfinite(bound)) continue;
        LinearRow row = rate_times_h(L, s, sr, static_cast<int>(a), r);
        row.c.push_back(bound * sigma);
        row.vars.push_back(L.t0v);
        row.c.push_back(-bound * sigma);
        row.vars.push_back(L.tfv);
        row.lower = lower ? 0.0 : -kInf;
        row.upper = lower ? kInf : 0.0;
        row.name = what + (lower ? "rate lower bound" : "rate upper bound") + " in segment " +
                   std::to_string(s) + " at point " + std::to_string(L.point(s, sr.at[a]));
        rows.push_back(std::move(row));
      }
  }
}

// Radau: segment s's interpolant through its Radau points meets the point before,
// u_0 = sum_j start_control[j] u_j.
LinearRow meeting_row(const PhaseLayout& L, int s, int r, const std::string& what) {
  const CollocationScheme& sc = L.scheme(s);
  LinearRow row;
  row.name = what + "continuous into segment " + std::to_string(s);
  row.c.push_back(1.0);
  row.vars.push_back(L.control_variable(L.point(s, 0), r));
  for (int j = 1; j < sc.points(); ++j) {
    row.c.push_back(-sc.start_control[j]);
    row.vars.push_back(L.control_variable(L.point(s, j), r));
  }
  return row;
}

// rate(s - 1, end) = rate(s, start), times tf - t0: D u / sigma on each side.
LinearRow rate_meeting_row(const PhaseLayout& L, const std::vector<SegmentRates>& rates, int s, int r,
                           const std::string& what) {
  const SegmentRates &left = rates[s - 1], &right = rates[s];
  LinearRow a = rate_times_h(L, s - 1, left, static_cast<int>(left.at.size()) - 1, r);
  const LinearRow b = rate_times_h(L, s, right, 0, r);
  for (double& v : a.c) v /= L.seg_len[s - 1];
  for (size_t i = 0; i < b.c.size(); ++i) {
    a.c.push_back(-b.c[i] / L.seg_len[s]);
    a.vars.push_back(b.vars[i]);
  }
  a.name = what + "rate continuous into segment " + std::to_string(s);
  return a;
}

}  // namespace

std::vector<LinearRow> control_rows(const Phase& ph, const PhaseLayout& L) {
  std::vector<LinearRow> rows;
  std::vector<SegmentRates> rates;
  for (int s = 0; s < L.S; ++s) rates.push_back(segment_rates(L.scheme(s)));
  const auto& us = ph.control_specs();
  for (const Phase::ControlSmoothness& c : ph.control_smoothness()) {
    int r = 0;
    while (r < L.nu && us[r].name != c.control) ++r;
    if (r == L.nu) continue;  // (Phase::check_complete refused it)
    const std::string what = ph.name() + ": control '" + c.control + "' ";
    add_rate_bounds(L, rates, r, c, what, rows);
    for (int s = 1; s < L.S; ++s) {
      if (c.continuous && !L.scheme(s).collocates_start) rows.push_back(meeting_row(L, s, r, what));
      if (c.rate_continuous) rows.push_back(rate_meeting_row(L, rates, s, r, what));
    }
  }
  return rows;
}

}  // namespace lobatto::collocation
