// A sparse nonlinear program: min f(x) s.t. g_l <= g(x) <= g_u, x_l <= x <= x_u, with exact
// sparse first derivatives and the Hessian of the Lagrangian sigma f + lambda^T g. The sparsity
// structure is fixed when the NLP is built, before any evaluation.
#pragma once

#include <string>
#include <vector>

namespace lobatto {

class Nlp {
 public:
  virtual ~Nlp() = default;

  int num_variables() const { return static_cast<int>(x_lower.size()); }
  int num_constraints() const { return static_cast<int>(g_lower.size()); }
  int jacobian_nonzeros() const { return static_cast<int>(jac_rows.size()); }
  int hessian_nonzeros() const { return static_cast<int>(hess_rows.size()); }

  virtual double objective(const double* x) = 0;
  virtual void objective_gradient(const double* x, double* grad) = 0;
  virtual void constraints(const double* x, double* g) = 0;
  virtual void jacobian(const double* x, double* values) = 0;  // at jacobian_rows()/cols()
  virtual void hessian(const double* x, double sigma, const double* lambda,
                       double* values) = 0;  // lower triangle
  // A back end that asks for the Hessian at every point where it asks for the Jacobian (Ipopt
  // with exact Hessians) says so; the NLP may then evaluate both orders of derivatives in one
  // pass at the Jacobian's point and keep them for the Hessian (the Jacobian then agrees with
  // a first-order pass to rounding, the Hessian is the same bits).
  virtual void expect_hessian_with_jacobian(bool) {}
  // The derivatives of the scaled NLP (x = D_x y, constraints D_g g): the Jacobian entry k times
  // row_scale[jac_rows[k]] col_scale[jac_cols[k]], the Hessian entry k times
  // col_scale[hess_rows[k]] col_scale[hess_cols[k]] (sigma and lambda as given). An NLP that can
  // apply the factors to its small dense blocks as it forms them overrides these and returns true;
  // the default returns false, and ScaledNlp then multiplies the entries in a pass of its own (two
  // passes over a few hundred kilobytes an iteration that the evaluation itself avoids).
  virtual bool scaled_jacobian(const double* /*x*/, const double* /*row_scale*/, const double* /*col_scale*/,
                               double* /*values*/) {
    return false;
  }
  virtual bool scaled_hessian(const double* /*x*/, double /*sigma*/, const double* /*lambda*/,
                              const double* /*col_scale*/, double* /*values*/) {
    return false;
  }
  virtual std::string variable_name(int i) const { return "x[" + std::to_string(i) + "]"; }
  virtual std::string constraint_name(int j) const { return "g[" + std::to_string(j) + "]"; }

  // The bounds of the variables and the constraints, and the structure of the derivatives, as
  // the NLP set them when it was built: row j, column i of each Jacobian entry, row >= column of
  // each Hessian entry (the lower triangle).
  const std::vector<double>& variable_lower() const { return x_lower; }
  const std::vector<double>& variable_upper() const { return x_upper; }
  const std::vector<double>& constraint_lower() const { return g_lower; }
  const std::vector<double>& constraint_upper() const { return g_upper; }
  const std::vector<int>& jacobian_rows() const { return jac_rows; }
  const std::vector<int>& jacobian_cols() const { return jac_cols; }
  const std::vector<int>& hessian_rows() const { return hess_rows; }
  const std::vector<int>& hessian_cols() const { return hess_cols; }

 protected:
  // Filled by the implementation while it is built; fixed before the first evaluation.
  std::vector<double> x_lower, x_upper, g_lower, g_upper;
  std::vector<int> jac_rows, jac_cols;
  std::vector<int> hess_rows, hess_cols;
};

// Throws InputError naming the first variable (phase, state or control, point) whose value in
// x is not finite.
void require_finite(const Nlp& nlp, const std::vector<double>& x, const std::string& what);

// Largest violation of the constraint and variable bounds at x (unscaled).
double max_violation(Nlp& nlp, const std::vector<double>& x);

// The k constraints with the largest violations, by name.
struct Violation {
  std::string name;
  double value;
};
std::vector<Violation> largest_violations(Nlp& nlp, const std::vector<double>& x, int k);

// Up to k values at x that are not finite (NaN or infinite), each named by its row and variable:
// the constraints, their Jacobian, the objective, its gradient and the Hessian of the Lagrangian
// with every multiplier 1 (so a non-finite second derivative of any row shows); the first of
// each of these kinds, then the others in that order.
// This is what "invalid number" from a back end was about.
struct NonFinite {
  std::string name;  // e.g. "Jacobian of 'phase: defect of v in segment 0' by 'phase: r at point 0'"
  double value;
};
std::vector<NonFinite> non_finite_values(Nlp& nlp, const std::vector<double>& x, int k);

}  // namespace lobatto
