// Automatic scaling: x = D_x y, scaled constraints D_g g, scaled objective d_f f.
// Variables by their typical magnitude (the guess, else the bounds), defects by their state's
// scale, every other constraint by the infinity norm of its Jacobian row at the guess.
#pragma once

#include <vector>

#include "framework/nlp.h"

namespace lobatto {

struct Scaling {
  std::vector<double> x;  // variable scale: x = scale * y
  std::vector<double> g;  // constraint multiplier: g_scaled = scale * g
  double f = 1.0;
};

Scaling identity_scaling(const Nlp& nlp);
Scaling automatic_scaling(Nlp& nlp, const std::vector<double>& x0, const std::vector<double>& variable_hint,
                          const std::vector<double>& constraint_hint);

// The NLP in scaled variables; multipliers and points convert back with the helpers.
class ScaledNlp : public Nlp {
 public:
  ScaledNlp(Nlp& inner, Scaling s);
  double objective(const double* y) override;
  void objective_gradient(const double* y, double* grad) override;
  void constraints(const double* y, double* g) override;
  void jacobian(const double* y, double* values) override;
  void hessian(const double* y, double sigma, const double* lambda, double* values) override;
  void expect_hessian_with_jacobian(bool yes) override { inner_.expect_hessian_with_jacobian(yes); }
  std::string variable_name(int i) const override { return inner_.variable_name(i); }
  std::string constraint_name(int j) const override { return inner_.constraint_name(j); }

  std::vector<double> to_scaled(const std::vector<double>& x) const;
  std::vector<double> from_scaled(const std::vector<double>& y) const;
  std::vector<double> multipliers_from_scaled(const std::vector<double>& lambda) const;
  // The same for the multipliers of the variables' bounds (z / (objective scale * variable scale)).
  std::vector<double> bound_multipliers_from_scaled(const std::vector<double>& z) const;
  // The inverses, for a warm start's multipliers.
  std::vector<double> multipliers_to_scaled(const std::vector<double>& lambda) const;
  std::vector<double> bound_multipliers_to_scaled(const std::vector<double>& z) const;
  const Scaling& scaling() const { return s_; }

 private:
  const double* unscale(const double* y);
  Nlp& inner_;
  Scaling s_;
  std::vector<double> x_, lam_;
  std::vector<double> jac_factor_, hess_factor_;  // per non-zero: s_g[row] s_x[col], s_x[row] s_x[col]
};

}  // namespace lobatto
