#include "transcriptions/collocation_scheme.h"

#include <cmath>

namespace lobatto {

namespace {
using LMatrix = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
using LVector = Eigen::Matrix<long double, Eigen::Dynamic, 1>;
using LRow = Eigen::Matrix<long double, 1, Eigen::Dynamic>;

// Computed in long double on tau = 2 s - 1 in [-1, 1], where monomials are well conditioned.
long double power(long double x, int p) { return p <= 0 ? 1.0L : std::pow(x, p); }
}  // namespace

std::vector<double> quadrature_weights(const std::vector<double>& s) {
  const int n = static_cast<int>(s.size());
  LMatrix V(n, n);
  LVector moments(n);
  for (int k = 0; k < n; ++k) {
    for (int i = 0; i < n; ++i) V(k, i) = power(2.0L * s[i] - 1.0L, k);
    moments(k) = (k % 2 == 0) ? 1.0L / (k + 1) : 0.0L;  // (1/2) integral of tau^k over [-1, 1]
  }
  const LVector w = V.fullPivLu().solve(moments);
  std::vector<double> r(n);
  for (int i = 0; i < n; ++i) r[i] = static_cast<double>(w(i));
  return r;
}

CollocationScheme hermite_collocation(std::string name, const std::vector<double>& s,
                                      const std::vector<bool>& is_node, int order) {
  CollocationScheme sc;
  sc.name = std::move(name);
  sc.s = s;
  sc.is_node = is_node;
  sc.order = order;
  for (int k = 0; k < static_cast<int>(s.size()); ++k) (is_node[k] ? sc.nodes : sc.colloc).push_back(k);
  const int n = static_cast<int>(sc.nodes.size()), nc = static_cast<int>(sc.colloc.size());
  const int deg = 2 * n;  // coefficients of the degree 2n-1 Hermite polynomial in tau

  // Rows: value and slope conditions at each node, data ordered (X_0, hF_0, X_1, hF_1, ...);
  // dP/ds = 2 dP/dtau = h f.
  LMatrix M(deg, deg);
  for (int i = 0; i < n; ++i) {
    const long double ti = 2.0L * s[sc.nodes[i]] - 1.0L;
    for (int p = 0; p < deg; ++p) {
      M(2 * i, p) = power(ti, p);
      M(2 * i + 1, p) = p == 0 ? 0.0L : 2.0L * p * power(ti, p - 1);
    }
  }
  const LMatrix Minv = M.fullPivLu().inverse();  // coefficients = Minv * data

  sc.quadrature = quadrature_weights(s);
  sc.A.resize(nc, n);
  sc.B.resize(nc, n);
  sc.D.resize(nc, n);
  sc.E.setZero(nc, static_cast<int>(s.size()));
  for (int c = 0; c < nc; ++c) {
    const long double tc = 2.0L * s[sc.colloc[c]] - 1.0L;
    LRow val(deg), der(deg);
    for (int p = 0; p < deg; ++p) {
      val(p) = power(tc, p);
      der(p) = p == 0 ? 0.0L : 2.0L * p * power(tc, p - 1);  // d/ds
    }
    const LRow a = val * Minv, d = der * Minv;
    const double w = sc.quadrature[sc.colloc[c]];
    for (int i = 0; i < n; ++i) {
      sc.A(c, i) = static_cast<double>(a(2 * i));
      sc.B(c, i) = static_cast<double>(a(2 * i + 1));
      sc.D(c, i) = static_cast<double>(w * d(2 * i));
      sc.E(c, sc.nodes[i]) = static_cast<double>(w * d(2 * i + 1));
    }
    sc.E(c, sc.colloc[c]) = -w;
  }
  return sc;
}

CollocationScheme separated_form(const CollocationScheme& c) {
  if (c.colloc.empty()) return c;
  const int P = c.points(), nd = c.defects(), nc = static_cast<int>(c.colloc.size());
  CollocationScheme sc;
  sc.name = c.name + "-separated";
  sc.s = c.s;
  sc.is_node.assign(P, true);
  for (int k = 0; k < P; ++k) sc.nodes.push_back(k);
  sc.A.resize(0, P);
  sc.B.resize(0, P);
  sc.D.setZero(nd + nc, P);
  sc.E.setZero(nd + nc, P);
  for (int j = 0; j < nd; ++j) {
    for (size_t i = 0; i < c.nodes.size(); ++i) sc.D(j, c.nodes[i]) = c.D(j, static_cast<int>(i));
    sc.E.row(j) = c.E.row(j);
  }
  for (int ci = 0; ci < nc; ++ci) {
    sc.D(nd + ci, c.colloc[ci]) = 1.0;
    for (size_t i = 0; i < c.nodes.size(); ++i) {
      sc.D(nd + ci, c.nodes[i]) = -c.A(ci, static_cast<int>(i));
      sc.E(nd + ci, c.nodes[i]) = -c.B(ci, static_cast<int>(i));
    }
  }
  sc.quadrature = c.quadrature;
  sc.order = c.order;
  sc.exact_pattern = c.exact_pattern;
  return sc;
}

CollocationScheme trapezoid_scheme() {
  CollocationScheme sc;
  sc.name = "trapezoid";
  sc.s = {0.0, 1.0};
  sc.is_node = {true, true};
  sc.nodes = {0, 1};
  sc.order = 2;
  sc.A.resize(0, 2);
  sc.B.resize(0, 2);
  sc.D.resize(1, 2);
  sc.D << -1.0, 1.0;
  sc.E.resize(1, 2);
  sc.E << -0.5, -0.5;
  sc.quadrature = {0.5, 0.5};
  return sc;
}

CollocationScheme hermite_simpson_scheme() {
  return hermite_collocation("hermite-simpson", {0.0, 0.5, 1.0}, {true, false, true}, 4);
}

CollocationScheme gauss_lobatto7_scheme() {
  // Interior roots of P6' (Legendre-Gauss-Lobatto points), closed form sqrt(495 -+ 66 sqrt 15)/33.
  const double a = std::sqrt(495.0 - 66.0 * std::sqrt(15.0)) / 33.0;
  const double b = std::sqrt(495.0 + 66.0 * std::sqrt(15.0)) / 33.0;
  const std::vector<double> s = {0.0, (1 - b) / 2, (1 - a) / 2, 0.5, (1 + a) / 2, (1 + b) / 2, 1.0};
  // 7-stage Lobatto IIIA collocation: order 2*7 - 2 = 12 at the segment ends.
  return hermite_collocation("gauss-lobatto-7", s, {true, false, true, false, true, false, true}, 12);
}

}  // namespace lobatto
