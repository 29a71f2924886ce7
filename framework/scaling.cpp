#include "framework/scaling.h"

#include <algorithm>
#include <cmath>

namespace lobatto {

Scaling identity_scaling(const Nlp& nlp) {
  return {std::vector<double>(nlp.num_variables(), 1.0), std::vector<double>(nlp.num_constraints(), 1.0),
          1.0};
}

Scaling automatic_scaling(Nlp& nlp, const std::vector<double>& x0, const std::vector<double>& variable_hint,
                          const std::vector<double>& constraint_hint) {
  Scaling s = identity_scaling(nlp);
  for (int i = 0; i < nlp.num_variables(); ++i)
    if (i < static_cast<int>(variable_hint.size()) && variable_hint[i] > 0) s.x[i] = variable_hint[i];
  std::vector<double> jv(nlp.jacobian_nonzeros());
  nlp.jacobian(x0.data(), jv.data());
  std::vector<double> norm(nlp.num_constraints(), 0.0);
  for (int k = 0; k < nlp.jacobian_nonzeros(); ++k)
    norm[nlp.jacobian_rows()[k]] =
        std::max(norm[nlp.jacobian_rows()[k]], std::abs(jv[k] * s.x[nlp.jacobian_cols()[k]]));
  for (int j = 0; j < nlp.num_constraints(); ++j) {
    const double hint = j < static_cast<int>(constraint_hint.size()) ? constraint_hint[j] : 0.0;
    if (hint > 0) {
      s.g[j] = 1.0 / hint;
    } else if (std::isfinite(norm[j]) && norm[j] > 0) {
      s.g[j] = std::clamp(1.0 / norm[j], 1e-8, 1e8);
    }
  }
  std::vector<double> grad(nlp.num_variables());
  nlp.objective_gradient(x0.data(), grad.data());
  double gmax = 0;
  for (int i = 0; i < nlp.num_variables(); ++i) gmax = std::max(gmax, std::abs(grad[i] * s.x[i]));
  if (std::isfinite(gmax) && gmax > 0) s.f = std::clamp(1.0 / gmax, 1e-6, 1e6);
  return s;
}

ScaledNlp::ScaledNlp(Nlp& inner, Scaling s) : inner_(inner), s_(std::move(s)) {
  const int n = inner.num_variables(), m = inner.num_constraints();
  x_lower.resize(n);
  x_upper.resize(n);
  for (int i = 0; i < n; ++i) {
    x_lower[i] = inner.variable_lower()[i] / s_.x[i];
    x_upper[i] = inner.variable_upper()[i] / s_.x[i];
  }
  g_lower.resize(m);
  g_upper.resize(m);
  for (int j = 0; j < m; ++j) {
    g_lower[j] = inner.constraint_lower()[j] * s_.g[j];
    g_upper[j] = inner.constraint_upper()[j] * s_.g[j];
  }
  jac_rows = inner.jacobian_rows();
  jac_cols = inner.jacobian_cols();
  hess_rows = inner.hessian_rows();
  hess_cols = inner.hessian_cols();
  x_.resize(n);
  lam_.resize(m);
  // Each non-zero's factor once, so that scaling a Jacobian or Hessian is one contiguous multiply
  // per entry (these run after every derivative evaluation, in one thread).
  jac_factor_.resize(jac_rows.size());
  for (size_t k = 0; k < jac_rows.size(); ++k) jac_factor_[k] = s_.g[jac_rows[k]] * s_.x[jac_cols[k]];
  hess_factor_.resize(hess_rows.size());
  for (size_t k = 0; k < hess_rows.size(); ++k) hess_factor_[k] = s_.x[hess_rows[k]] * s_.x[hess_cols[k]];
}

const double* ScaledNlp::unscale(const double* y) {
  for (size_t i = 0; i < x_.size(); ++i) x_[i] = y[i] * s_.x[i];
  return x_.data();
}

double ScaledNlp::objective(const double* y) { return s_.f * inner_.objective(unscale(y)); }

void ScaledNlp::objective_gradient(const double* y, double* grad) {
  inner_.objective_gradient(unscale(y), grad);
  for (size_t i = 0; i < x_.size(); ++i) grad[i] *= s_.f * s_.x[i];
}

void ScaledNlp::constraints(const double* y, double* g) {
  inner_.constraints(unscale(y), g);
  for (size_t j = 0; j < lam_.size(); ++j) g[j] *= s_.g[j];
}

void ScaledNlp::jacobian(const double* y, double* values) {
  const double* x = unscale(y);
  if (inner_.scaled_jacobian(x, s_.g.data(), s_.x.data(), values)) return;
  inner_.jacobian(x, values);
  for (size_t k = 0; k < jac_factor_.size(); ++k) values[k] *= jac_factor_[k];
}

void ScaledNlp::hessian(const double* y, double sigma, const double* lambda, double* values) {
  for (size_t j = 0; j < lam_.size(); ++j) lam_[j] = lambda[j] * s_.g[j];
  const double* x = unscale(y);
  if (inner_.scaled_hessian(x, sigma * s_.f, lam_.data(), s_.x.data(), values)) return;
  inner_.hessian(x, sigma * s_.f, lam_.data(), values);
  for (size_t k = 0; k < hess_factor_.size(); ++k) values[k] *= hess_factor_[k];
}

std::vector<double> ScaledNlp::to_scaled(const std::vector<double>& x) const {
  std::vector<double> y(x.size());
  for (size_t i = 0; i < x.size(); ++i) y[i] = x[i] / s_.x[i];
  return y;
}

std::vector<double> ScaledNlp::from_scaled(const std::vector<double>& y) const {
  std::vector<double> x(y.size());
  for (size_t i = 0; i < y.size(); ++i) x[i] = y[i] * s_.x[i];
  return x;
}

std::vector<double> ScaledNlp::multipliers_from_scaled(const std::vector<double>& lambda) const {
  std::vector<double> l(lambda.size());
  for (size_t j = 0; j < lambda.size(); ++j) l[j] = lambda[j] * s_.g[j] / s_.f;
  return l;
}

std::vector<double> ScaledNlp::multipliers_to_scaled(const std::vector<double>& lambda) const {
  std::vector<double> l(lambda.size());
  for (size_t j = 0; j < lambda.size(); ++j) l[j] = lambda[j] * s_.f / s_.g[j];
  return l;
}

std::vector<double> ScaledNlp::bound_multipliers_to_scaled(const std::vector<double>& z) const {
  std::vector<double> r(z.size());
  for (size_t i = 0; i < z.size(); ++i) r[i] = z[i] * s_.f * s_.x[i];
  return r;
}

std::vector<double> ScaledNlp::bound_multipliers_from_scaled(const std::vector<double>& z) const {
  std::vector<double> r(z.size());
  for (size_t i = 0; i < z.size(); ++i) r[i] = z[i] / (s_.f * s_.x[i]);
  return r;
}

}  // namespace lobatto
