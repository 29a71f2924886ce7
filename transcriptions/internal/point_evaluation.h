// The per-point functions of a phase, q = [f, path..., L] at z = [x, u, p, t], evaluated at every
// node and collocation point: all the automatic differentiation of a pass. Internal to
// transcriptions/ (CollocationNlp).
#pragma once

#include <Eigen/Dense>
#include <vector>

#include "framework/smooth_function.h"
#include "transcriptions/internal/evaluation_request.h"
#include "transcriptions/internal/phase_layout.h"

namespace lobatto::collocation {

// The stacked functions of a point: dynamics, then the path constraints, then the integrand, then
// the integral constraints' integrands.
struct PointFunctions {
  std::vector<SmoothFunctionPtr> pieces;
  int nq = 0;     // their outputs
  int lrow = -1;  // the integrand's row in q (-1: none)
  int irow = 0;   // the first integral constraint's row in q (PhaseLayout::nint of them)
};

// q at one point, with its derivatives as the order asks.
struct PointEval {
  Eigen::VectorXd q;
  Eigen::MatrixXd G;       // nq x m
  std::vector<double> Hp;  // nq packed lower triangles of m x m (SmoothFunction::hessians_packed)
};

// Hz = sum_q w_q H_q (m x m) from a point's packed Hessians; scratch: for m > 16 (the kernel's).
void weighted_hessian(const PointEval& e, const double* w, int nq, int m, Eigen::MatrixXd& Hz,
                      std::vector<double>& scratch);

// One worker's buffers for the point sweeps.
struct PointWorkspace {
  std::vector<double> z, J;
};

// The last evaluation of a phase's points (nodes by point, collocation points by segment), the x
// it is at and the order it holds (-1: none), reused by the next pass at the same x that needs the
// same order.
struct PointEvals {
  std::vector<PointEval> node, col;
  std::vector<double> x;
  int order = -1;
};

// Evaluates the phase's points at x to the given order (0, 1, 2) unless evals already holds
// that: nodes first, then the collocation points, whose states interpolate the nodes'. Returns
// whether evals was reused.
bool evaluate_points(const PhaseLayout& layout, const PointFunctions& functions, const double* x,
                     int num_variables, int order, int threads, std::vector<PointWorkspace>& workspaces,
                     PointEvals& evals);

}  // namespace lobatto::collocation
