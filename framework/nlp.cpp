#include "framework/nlp.h"

#include <algorithm>
#include <cmath>

#include "framework/errors.h"

namespace lobatto {

namespace {
double excess(double v, double lo, double hi) {
  if (std::isnan(v)) return INFINITY;
  return std::max({0.0, lo - v, v - hi});
}
}  // namespace

void require_finite(const Nlp& nlp, const std::vector<double>& x, const std::string& what) {
  for (int i = 0; i < static_cast<int>(x.size()); ++i)
    if (!std::isfinite(x[i]))
      throw InputError(what + " is not finite: " + nlp.variable_name(i) + " = " + std::to_string(x[i]));
}

double max_violation(Nlp& nlp, const std::vector<double>& x) {
  std::vector<double> g(nlp.num_constraints());
  nlp.constraints(x.data(), g.data());
  double m = 0;
  for (int j = 0; j < nlp.num_constraints(); ++j)
    m = std::max(m, excess(g[j], nlp.constraint_lower()[j], nlp.constraint_upper()[j]));
  for (int i = 0; i < nlp.num_variables(); ++i)
    m = std::max(m, excess(x[i], nlp.variable_lower()[i], nlp.variable_upper()[i]));
  return m;
}

std::vector<Violation> largest_violations(Nlp& nlp, const std::vector<double>& x, int k) {
  std::vector<double> g(nlp.num_constraints());
  nlp.constraints(x.data(), g.data());
  std::vector<std::pair<double, int>> v;
  for (int j = 0; j < nlp.num_constraints(); ++j) {
    const double e = excess(g[j], nlp.constraint_lower()[j], nlp.constraint_upper()[j]);
    if (e > 0) v.push_back({e, j});
  }
  const int n = std::min<int>(k, static_cast<int>(v.size()));
  std::partial_sort(v.begin(), v.begin() + n, v.end(), std::greater<>());
  std::vector<Violation> r;
  for (int i = 0; i < n; ++i) r.push_back({nlp.constraint_name(v[i].second), v[i].first});
  return r;
}

std::vector<NonFinite> non_finite_values(Nlp& nlp, const std::vector<double>& x, int k) {
  // Per kind, those rows first that name a function: constraint values, their Jacobian, the
  // objective, its gradient, the Hessian.
  std::vector<std::vector<NonFinite>> kinds(5);
  auto note = [&](int kind, double v, auto&& name) {
    if (!std::isfinite(v) && static_cast<int>(kinds[kind].size()) < k) kinds[kind].push_back({name(), v});
  };
  auto quoted = [](const std::string& s) { return "'" + s + "'"; };
  const int n = nlp.num_variables(), m = nlp.num_constraints();
  std::vector<double> g(m);
  nlp.constraints(x.data(), g.data());
  for (int j = 0; j < m; ++j) note(0, g[j], [&] { return "constraint " + quoted(nlp.constraint_name(j)); });
  std::vector<double> jac(nlp.jacobian_nonzeros());
  nlp.jacobian(x.data(), jac.data());
  for (size_t e = 0; e < jac.size(); ++e)
    note(1, jac[e], [&] {
      return "Jacobian of " + quoted(nlp.constraint_name(nlp.jacobian_rows()[e])) + " by " +
             quoted(nlp.variable_name(nlp.jacobian_cols()[e]));
    });
  note(2, nlp.objective(x.data()), [] { return std::string("the objective"); });
  std::vector<double> grad(n);
  nlp.objective_gradient(x.data(), grad.data());
  for (int i = 0; i < n; ++i)
    note(3, grad[i], [&] { return "the objective's gradient by " + quoted(nlp.variable_name(i)); });
  std::vector<double> ones(m, 1.0), hess(nlp.hessian_nonzeros());
  nlp.hessian(x.data(), 1.0, ones.data(), hess.data());
  for (size_t e = 0; e < hess.size(); ++e)
    note(4, hess[e], [&] {
      return "Hessian of the Lagrangian by " + quoted(nlp.variable_name(nlp.hessian_rows()[e])) + " and " +
             quoted(nlp.variable_name(nlp.hessian_cols()[e]));
    });
  // The first of each kind, then the others in order, k in all.
  std::vector<NonFinite> r;
  for (const auto& kind : kinds)
    if (!kind.empty() && static_cast<int>(r.size()) < k) r.push_back(kind.front());
  for (const auto& kind : kinds)
    for (size_t i = 1; i < kind.size() && static_cast<int>(r.size()) < k; ++i) r.push_back(kind[i]);
  return r;
}

}  // namespace lobatto
