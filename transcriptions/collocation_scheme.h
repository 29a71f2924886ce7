// The coefficients of a local collocation scheme on one segment s in [0, 1] of length h.
// Points k = 0..P-1 at s_k; nodes carry state variables, the other points (collocation points)
// get their state from the Hermite interpolant through the nodes:
//   x_c = sum_i A(c, i) X_i + h sum_i B(c, i) F_i          (i over nodes)
// and each defect j (one state vector each) is
//   d_j = sum_i D(j, i) X_i + h sum_k E(j, k) F_k          (k over all points)
// with F_k = f(x_k, u_k, p, t_k). Trapezoid, Hermite-Simpson and Gauss-Lobatto 7 are all of
// this form, so one NLP builder serves every scheme.
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

namespace lobatto {

struct CollocationScheme {
  std::string name;
  std::vector<double> s;           // point locations, s[0] = 0, s[P-1] = 1
  std::vector<bool> is_node;       // state is an NLP variable at this point
  std::vector<int> nodes, colloc;  // point indices of each kind
  Eigen::MatrixXd A, B;            // colloc x nodes
  Eigen::MatrixXd D, E;            // defects x nodes, defects x points
  std::vector<double> quadrature;  // weights on [0, 1] per point (integral costs)
  int order = 0;                   // order of accuracy at segment ends
  // The polynomial degree of a scheme chosen per segment (Radau); 0 for the fixed schemes.
  int degree = 0;
  // Whether f at the segment's start enters its defects. Radau's does not: its start belongs
  // to the segment before (or, in a phase's first segment, to no collocation point).
  bool collocates_start = true;
  // Without it, the control at the start is the collocation points' control polynomial there:
  // u_0 = sum_j start_control[j] u_j (per point, 0 at the start itself).
  std::vector<double> start_control;
  // The NLP gets the exact sparsity of a segment's Hessian block rather than a dense block
  // (Radau, whose points are independent; the dense blocks of the others factorise faster).
  bool exact_pattern = false;

  int points() const { return static_cast<int>(s.size()); }
  int defects() const { return static_cast<int>(D.rows()); }
};

// Hermite collocation: a polynomial of degree 2n-1 matching state and slope (h f) at the n
// nodes; at each collocation point c the defect is w_c (P'(s_c) - h f_c), w_c the quadrature
// weight of the point (the Herman-Conway scaling), so that the defects sum to the quadrature.
CollocationScheme hermite_collocation(std::string name, const std::vector<double>& s,
                                      const std::vector<bool>& is_node, int order);

// The separated form of a compressed scheme: every point a node, the collocation points' states
// NLP variables tied to the Hermite interpolant by one more defect each,
//   X_c - sum_i A(c, i) X_i - h sum_i B(c, i) F_i,
// after the scheme's own defects. The same discretisation (eliminating X_c gives the compressed
// NLP back), with more variables and a sparser Jacobian; the KKT study (docs/solvers.md) compares
// the two. Named "<name>-separated"; a scheme without collocation points comes back unchanged.
CollocationScheme separated_form(const CollocationScheme& compressed);

CollocationScheme trapezoid_scheme();
CollocationScheme hermite_simpson_scheme();
CollocationScheme gauss_lobatto7_scheme();

// Legendre-Gauss-Radau collocation of the given degree N (flipped form): the segment's start and
// the N Radau points on (0, 1], 1 included, all with state variables; the N defects at the Radau
// points, w_j (sum_i D(j, i) X_i - h f_j), with D the Lagrange differentiation matrix; quadrature
// on the Radau points. Exact for states of degree N; order 2N - 1 at the segment ends.
inline constexpr int kMaxRadauDegree = 20;
CollocationScheme radau_scheme(int degree);

// Interpolatory quadrature weights on [0, 1] for the given points.
std::vector<double> quadrature_weights(const std::vector<double>& s);

}  // namespace lobatto
