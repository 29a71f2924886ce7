// One segment's share of a collocation NLP: its defects and path constraints, their derivatives by
// the segment's local variables v (the chain rule through the interpolated collocation states),
// its integral cost's quadrature, and its block of the Hessian of the Lagrangian (lower triangle).
// Dense, local to the segment: where the results go is collocation_assembly.h's business.
// Internal to transcriptions/ (CollocationNlp).
#pragma once

#include <Eigen/Dense>
#include <vector>

#include "transcriptions/collocation_scheme.h"
#include "transcriptions/internal/phase_layout.h"
#include "transcriptions/internal/point_evaluation.h"

namespace lobatto::collocation {

// Row-major: the chain's matrices are added and scaled a whole block of state rows at a time.
using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// One worker's buffers for the segments' maths, kept from pass to pass.
struct SegmentWorkspace {
  std::vector<const PointEval*> pe;  // by point of the segment
  Eigen::RowVectorXd dh, rr;
  Eigen::VectorXd omega, eta, BF, EF, gw, vscale, T0, Tf, rsum;
  RowMatrix Jd, W, C;
  Eigen::MatrixXd Hz, Hs;
  std::vector<double> hz_scratch;  // weighted_hessian's, for more than 16 inputs
  std::vector<Eigen::VectorXd> defect, alpha, wc;
  std::vector<RowMatrix> GZ;  // by point: G_j Zp_j, d q_j / d v
};

// Segment s of a phase at one x, with its points evaluated.
struct Segment {
  const PhaseLayout& layout;
  const SegmentShape& shape;
  const CollocationScheme& scheme;
  const PointFunctions& functions;
  int s;
  double sigma_s;        // its fraction of the phase
  double h;              // its length in time
  const PointEval* col;  // its collocation points' evaluations

  // Points the workspace's pe at the segment's point evaluations (nodes from `nodes`, by point of
  // the phase), and sets dh = d h / d v.
  void prepare(const std::vector<PointEval>& nodes, SegmentWorkspace& ws) const;
};

// The defects and the collocation points' path constraints, written to g when it is not null;
// returns the segment's quadrature of the integrand (0 without one), h times which is its cost.
double segment_values(const Segment& seg, const double* x, double* g, SegmentWorkspace& ws);

// The chain: for each point j, GZ[j] = d q_j / d v (first order only), and for each collocation
// point Zx = d x_c / d v, the dense rows of d z / d v, which the second order reuses.
void segment_chain(const Segment& seg, bool first_order, std::vector<RowMatrix>& Zx, SegmentWorkspace& ws);

// Defect jd's Jacobian block, nx x nv (unscaled), in ws.Jd; after segment_chain.
RowMatrix& defect_jacobian(const Segment& seg, int jd, SegmentWorkspace& ws);

// The gradient of the quadrature h * sum_j w_j L_j by v, given the quadrature (segment_values).
void integrand_gradient(const Segment& seg, double quadrature, const SegmentWorkspace& ws,
                        Eigen::RowVectorXd& out);

// The quadrature sum_j w_j q_j[row] of one row of q over the segment (h times it is its integral),
// and that integral's gradient by v given the quadrature, after segment_chain (first order).
double segment_quadrature(const Segment& seg, int row, const SegmentWorkspace& ws);
void quadrature_gradient(const Segment& seg, int row, double quadrature, const SegmentWorkspace& ws,
                         Eigen::Ref<Eigen::RowVectorXd> out);

// The segment's block of the Hessian of sum_j lambda_j^T d_j + lambda_path^T g_path(colloc) +
// sigma sign integral + lambda_int^T integrals, by v, lower triangle only, in ws.Hs; Zx from
// segment_chain.
void segment_hessian(const Segment& seg, double sigma_sign, const double* lambda,
                     const std::vector<RowMatrix>& Zx, SegmentWorkspace& ws);

}  // namespace lobatto::collocation
