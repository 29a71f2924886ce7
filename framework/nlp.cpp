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

}  // namespace lobatto
