// The linear rows on a phase's controls: bounded rates (Phase::control_rate) and interpolants
// that meet where segments meet (Phase::control_continuity). Internal to transcriptions/
// (CollocationNlp).
#pragma once

#include <string>
#include <vector>

#include "framework/phase.h"
#include "transcriptions/internal/phase_layout.h"

namespace lobatto::collocation {

// lower <= sum_i c_i x[vars_i] <= upper.
struct LinearRow {
  std::string name;
  std::vector<double> c;
  std::vector<int> vars;
  double lower = 0, upper = 0;
};

// The rate of a segment's control interpolant at point j is sum_i D(j, i) u_i / h, over the
// interpolant's points i (every point, or Radau's points without the start) and h = sigma (tf -
// t0); a bound on it is the linear row D u - bound sigma (tf - t0) >= 0 (or <= 0). At a point
// between segments the two segments' rates are both bounded.
std::vector<LinearRow> control_rows(const Phase& phase, const PhaseLayout& layout);

// Lagrange differentiation on [0, 1]: D(j, i) = l_i'(at_j) for the polynomials l_i through `points`.
Eigen::MatrixXd lagrange_derivatives(const std::vector<double>& points, const std::vector<double>& at);

}  // namespace lobatto::collocation
