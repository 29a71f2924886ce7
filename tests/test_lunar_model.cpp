// Unit tests of problems/lunar_transfer/lunar_model.h (Herman & Conway 1998 physics).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "framework/second_order_jet.h"
#include "problems/lunar_transfer/lunar_model.h"

using namespace lobatto;
using namespace lobatto::lunar;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

double angle_diff(double a, double b) { return std::remainder(a - b, 2.0 * kPi); }

double kepler_residual(double K, double l, double P1, double P2) {
  return K + P1 * std::cos(K) - P2 * std::sin(K) - l;
}

void cross(const double a[3], const double b[3], double c[3]) {
  c[0] = a[1] * b[2] - a[2] * b[1];
  c[1] = a[2] * b[0] - a[0] * b[2];
  c[2] = a[0] * b[1] - a[1] * b[0];
}
double dot(const double a[3], const double b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
double norm(const double a[3]) { return std::sqrt(dot(a, a)); }

// Independent classical -> Cartesian (perifocal frame rotated by the 3-1-3 sequence Omega, i, w).
void cartesian_from_classical(const Classical& c, double mu, double r[3], double v[3]) {
  const double E = solve_kepler(c.M, c.e);
  const double p = c.a * (1.0 - c.e * c.e);
  const double f =
      2.0 * std::atan2(std::sqrt(1.0 + c.e) * std::sin(0.5 * E), std::sqrt(1.0 - c.e) * std::cos(0.5 * E));
  const double rn = p / (1.0 + c.e * std::cos(f));
  const double xp[2] = {rn * std::cos(f), rn * std::sin(f)};
  const double vs = std::sqrt(mu / p);
  const double vp[2] = {-vs * std::sin(f), vs * (c.e + std::cos(f))};
  const double cO = std::cos(c.raan), sO = std::sin(c.raan), cw = std::cos(c.argp), sw = std::sin(c.argp),
               ci = std::cos(c.i), si = std::sin(c.i);
  const double P[3] = {cO * cw - sO * sw * ci, sO * cw + cO * sw * ci, sw * si};
  const double Q[3] = {-cO * sw - sO * cw * ci, -sO * sw + cO * cw * ci, cw * si};
  for (int k = 0; k < 3; ++k) {
    r[k] = P[k] * xp[0] + Q[k] * xp[1];
    v[k] = P[k] * vp[0] + Q[k] * vp[1];
  }
}

const std::vector<Classical>& test_orbits() {
  static const std::vector<Classical> orbits = {
      {6.63, 0.0, 28.5 * kDeg, 0.0, 0.0, 1.0},
      {1.5, 0.3, 40 * kDeg, 30 * kDeg, 60 * kDeg, 1.0},
      {3.0, 0.7, 150 * kDeg, 200 * kDeg, 10 * kDeg, 4.0},
      {1.1, 0.01, 1 * kDeg, 100 * kDeg, 300 * kDeg, 5.5},
      {2.0, 0.9, 170 * kDeg, 320 * kDeg, 250 * kDeg, 0.2},
      {4.0, 0.5, 0.0, 0.0, 75 * kDeg, 2.5},
      {60.0, 0.05, 90 * kDeg, 45 * kDeg, 135 * kDeg, 6.0},
  };
  return orbits;
}

// ---------------------------------------------------------------------------------------------
// Augmented Kepler equation
// ---------------------------------------------------------------------------------------------
TEST(AugmentedKepler, ResidualAndBranchOverGrid) {
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  const double es[] = {0.0, 1e-9, 0.05, 0.3, 0.6, 0.9, 0.97, 0.99};
  int count = 0;
  for (double e : es) {
    for (double l = -50.0; l <= 50.0; l += 0.0731) {
      const double w = angle(rng);
      const double P1 = e * std::sin(w), P2 = e * std::cos(w);
      const double K = solve_eccentric_longitude(l, P1, P2);
      ASSERT_LT(std::abs(kepler_residual(K, l, P1, P2)), 1e-13) << l << " " << e << " " << w;
      ASSERT_LE(std::abs(K - l), e + 1e-12) << l << " " << e << " " << w;
      ++count;
    }
    // exact multiples of pi and the reduction boundaries
    for (int k = -16; k <= 16; ++k) {
      const double l = k * kPi;
      const double w = angle(rng);
      const double P1 = e * std::sin(w), P2 = e * std::cos(w);
      const double K = solve_eccentric_longitude(l, P1, P2);
      EXPECT_LT(std::abs(kepler_residual(K, l, P1, P2)), 1e-13);
      EXPECT_LE(std::abs(K - l), e + 1e-12);
    }
  }
  EXPECT_GT(count, 10000);
}

TEST(AugmentedKepler, NearParabolicPericenterNeedsTheSafeguard) {
  // Unsafeguarded Newton from the starter diverges here (mean anomaly l - varpi near 0).
  std::mt19937 rng(777);
  std::uniform_real_distribution<double> angle(-kPi, kPi), u(-1.0, 1.0);
  for (double e : {0.99, 0.999, 0.9999, 0.999999})
    for (int i = 0; i < 20000; ++i) {
      const double w = angle(rng);
      const double l = w + 0.1 * std::pow(u(rng), 3) + 2.0 * kPi * (i % 7 - 3);
      const double P1 = e * std::sin(w), P2 = e * std::cos(w);
      const double K = solve_eccentric_longitude(l, P1, P2);
      ASSERT_LT(std::abs(kepler_residual(K, l, P1, P2)), 1e-13) << l << " " << e << " " << w;
      ASSERT_LE(std::abs(K - l), e + 1e-12) << l << " " << e << " " << w;
    }
}

// The solver's sine and cosine of its root (carried over from its last iterate) are those of K.
TEST(AugmentedKepler, RootCarriesItsSineAndCosine) {
  std::mt19937 rng(4242);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  for (double e : {0.0, 0.0549, 0.3, 0.9, 0.999})
    for (double l = -60.0; l <= 60.0; l += 0.0917) {
      const double w = angle(rng);
      const double P1 = e * std::sin(w), P2 = e * std::cos(w);
      const KeplerRoot root = solve_eccentric_longitude_sc(l, P1, P2);
      ASSERT_EQ(root.K, solve_eccentric_longitude(l, P1, P2));
      // |K| <= 61: its own rounding (7e-15) bounds how far sin of the double K can be from the
      // sine of the reduced root the solver iterated on.
      ASSERT_NEAR(root.s, std::sin(root.K), 2e-14) << l << " " << e;
      ASSERT_NEAR(root.c, std::cos(root.K), 2e-14) << l << " " << e;
    }
}

// sin_cos_near gives sin and cos of a derivative type, value and derivatives, from the sine and
// cosine of a number within rounding of its value (and takes them anew beyond that).
TEST(AugmentedKepler, SineAndCosineNearAKnownAngle) {
  using S = SecondOrderJet<3>;
  const S a = S::variable(0.7, 0), b = S::variable(-1.3, 1), c = S::variable(2.1, 2);
  const S x = a * b + sin(c) * a + 0.3 * b * b;  // curvature in every pair
  for (double offset : {0.0, 3e-16, -2e-15, 1e-3}) {
    const double x0 = x.a + offset;
    S sx, cx;
    sin_cos_near(x, x0, std::sin(x0), std::cos(x0), sx, cx);
    const S sr = sin(x), cr = cos(x);
    EXPECT_NEAR(sx.a, sr.a, 1e-15) << offset;
    EXPECT_NEAR(cx.a, cr.a, 1e-15) << offset;
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(sx.v[i], sr.v[i], 1e-14) << offset;
      EXPECT_NEAR(cx.v[i], cr.v[i], 1e-14) << offset;
    }
    for (int k = 0; k < S::kPacked; ++k) {
      EXPECT_NEAR(sx.h[k], sr.h[k], 1e-14) << offset;
      EXPECT_NEAR(cx.h[k], cr.h[k], 1e-14) << offset;
    }
  }
  double sd, cd;
  sin_cos_near(0.4, 0.4, std::sin(0.4), std::cos(0.4), sd, cd);
  EXPECT_EQ(sd, std::sin(0.4));
  EXPECT_EQ(cd, std::cos(0.4));
}

TEST(AugmentedKepler, HugeMeanLongitudeStaysOnBranch) {
  for (double l : {1e4, -3.3e6, 7.77e9}) {
    const double P1 = 0.5, P2 = -0.4;
    const double K = solve_eccentric_longitude(l, P1, P2);
    EXPECT_LE(std::abs(K - l), std::hypot(P1, P2) + 1e-12 * std::abs(l));
    EXPECT_LT(std::abs(kepler_residual(K, l, P1, P2)), 1e-14 * std::abs(l));
  }
}

TEST(AugmentedKepler, KeplerEquation) {
  for (double e : {0.0, 0.0549, 0.5, 0.95, 0.999})
    for (double M = -20.0; M <= 20.0; M += 0.137) {
      const double E = solve_kepler(M, e);
      EXPECT_LT(std::abs(E - e * std::sin(E) - M), 1e-13);
      EXPECT_LE(std::abs(E - M), e + 1e-12);
    }
}

TEST(AugmentedKepler, FirstDerivativesMatchFiniteDifferences) {
  using J = Jet1<3>;
  const double pts[][3] = {{0.3, 0.1, 0.2}, {-7.0, -0.5, 0.3}, {2.9, 0.0, 0.0}, {40.0, 0.6, -0.3}};
  for (const auto& p : pts) {
    const J K = eccentric_longitude(J(p[0], 0), J(p[1], 1), J(p[2], 2));
    EXPECT_NEAR(K.a, solve_eccentric_longitude(p[0], p[1], p[2]), 1e-15);
    // analytic dK/dl = 1 / (1 - P1 sin K - P2 cos K)
    EXPECT_NEAR(K.v[0], 1.0 / (1.0 - p[1] * std::sin(K.a) - p[2] * std::cos(K.a)), 1e-14);
    for (int j = 0; j < 3; ++j) {
      const double h = 1e-6;
      double pp[3] = {p[0], p[1], p[2]}, pm[3] = {p[0], p[1], p[2]};
      pp[j] += h;
      pm[j] -= h;
      const double fd =
          (solve_eccentric_longitude(pp[0], pp[1], pp[2]) - solve_eccentric_longitude(pm[0], pm[1], pm[2])) /
          (2.0 * h);
      EXPECT_NEAR(K.v[j], fd, 1e-7 * std::max(1.0, std::abs(fd))) << j;
    }
  }
}

// d/dp_j of the Jet1 gradient, by central differences
template <int N, class F>
std::array<std::array<double, N>, N> fd_hessian(F grad, const std::array<double, N>& p, double h) {
  std::array<std::array<double, N>, N> H{};
  for (int j = 0; j < N; ++j) {
    auto pp = p, pm = p;
    pp[j] += h;
    pm[j] -= h;
    const auto gp = grad(pp), gm = grad(pm);
    for (int i = 0; i < N; ++i) H[i][j] = (gp[i] - gm[i]) / (2.0 * h);
  }
  return H;
}

// Kepler's equation through the same implicit-function step, against its closed-form
// derivatives: dE/dM = 1 / (1 - e cos E), d2E/dM2 = -e sin E / (1 - e cos E)^3, for mean
// anomalies on many branches (the moon's M = n t grows through the transfer).
TEST(AugmentedKepler, EccentricAnomalySecondDerivativesAreExact) {
  using S = SecondOrderJet<1>;
  for (double e : {0.0, 0.0549, 0.5, 0.9})
    for (double M : {-20.0, -3.0, 0.0, 0.4, 2.9, 31.4, 250.0}) {
      const S E = eccentric_anomaly(S::variable(M, 0), e);
      const double E0 = solve_kepler(M, e), den = 1.0 - e * std::cos(E0);
      EXPECT_NEAR(E.a, E0, 1e-15 * std::max(1.0, std::abs(M)));
      EXPECT_NEAR(E.v[0], 1.0 / den, 1e-13) << e << " " << M;
      EXPECT_NEAR(E.h[0], -e * std::sin(E0) / (den * den * den), 1e-11) << e << " " << M;
    }
}

TEST(AugmentedKepler, NestedJetSecondDerivativesMatchFiniteDifferences) {
  using J1 = Jet1<3>;
  using J2 = Jet2<3>;
  const auto grad = [](const std::array<double, 3>& p) {
    const J1 K = eccentric_longitude(J1(p[0], 0), J1(p[1], 1), J1(p[2], 2));
    return std::array<double, 3>{K.v[0], K.v[1], K.v[2]};
  };
  const double pts[][3] = {{0.3, 0.1, 0.2}, {-7.0, -0.5, 0.3}, {1.0, 0.7, 0.1}};
  for (const auto& q : pts) {
    const std::array<double, 3> p = {q[0], q[1], q[2]};
    J2 in[3];
    for (int j = 0; j < 3; ++j) {
      in[j].a = J1(p[j], j);
      in[j].v[j] = J1(1.0);
    }
    const J2 K = eccentric_longitude(in[0], in[1], in[2]);
    const auto g = grad(p);
    const auto H = fd_hessian<3>(grad, p, 1e-5);
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(K.v[i].a, g[i], 1e-14);  // outer first derivatives
      EXPECT_NEAR(K.a.v[i], g[i], 1e-14);  // inner first derivatives
      for (int j = 0; j < 3; ++j) {
        EXPECT_NEAR(K.v[i].v[j], H[i][j], 1e-7 * std::max(1.0, std::abs(H[i][j]))) << i << j;
        EXPECT_NEAR(K.v[i].v[j], K.v[j].v[i], 1e-13);
      }
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Geometry, frames and round trips
// ---------------------------------------------------------------------------------------------
TEST(Geometry, IdentitiesAndPaperInitialState) {
  for (const auto& c : test_orbits()) {
    const auto x = equinoctial_from_classical(c);
    const auto g = geometry(x.data(), 1.0);
    EXPECT_NEAR(g.sinL * g.sinL + g.cosL * g.cosL, 1.0, 1e-13);
    EXPECT_NEAR(g.r * g.a_over_r, c.a, 1e-12 * c.a);
    EXPECT_NEAR(g.h, std::sqrt(c.a * (1.0 - c.e * c.e)), 1e-13);
    EXPECT_NEAR(g.r_over_h, g.r / g.h, 1e-12 * g.r / g.h);  // p/r consistent with r(K)
    // true anomaly from L agrees with the one from Kepler's equation
    const double E = solve_kepler(c.M, c.e);
    const double f =
        2.0 * std::atan2(std::sqrt(1.0 + c.e) * std::sin(0.5 * E), std::sqrt(1.0 - c.e) * std::cos(0.5 * E));
    const double L = std::atan2(g.sinL, g.cosL);
    EXPECT_NEAR(angle_diff(L, c.raan + c.argp + f), 0.0, 1e-12);
  }
  // Paper's departure state: GEO at i = 28.5 deg gives Q2 = 0.254.
  const auto x0 = equinoctial_from_classical({6.63, 0.0, 28.5 * kDeg, 0.0, 0.0, 0.0});
  EXPECT_NEAR(x0[5], 0.254, 5e-4);
  EXPECT_EQ(x0[4], 0.0);
}

TEST(RoundTrip, ClassicalEquinoctialClassical) {
  for (const auto& c : test_orbits()) {
    if (c.e == 0.0 || c.i == 0.0) continue;  // angles undefined
    const auto x = equinoctial_from_classical(c);
    const Classical b = classical_from_equinoctial(x.data());
    EXPECT_NEAR(b.a, c.a, 1e-12 * c.a);
    EXPECT_NEAR(b.e, c.e, 1e-13);
    EXPECT_NEAR(b.i, c.i, 1e-12);
    EXPECT_NEAR(angle_diff(b.raan, c.raan), 0.0, 1e-12);
    EXPECT_NEAR(angle_diff(b.argp, c.argp), 0.0, 1e-11);
    EXPECT_NEAR(angle_diff(b.M, c.M), 0.0, 1e-11);
  }
}

TEST(RoundTrip, PositionVelocityMatchesClassicalFormulas) {
  for (const auto& c : test_orbits()) {
    for (double mu : {1.0, 0.0123}) {
      const auto x = equinoctial_from_classical(c);
      double r[3], v[3], rc[3], vc[3];
      position_velocity(x.data(), mu, r, v);
      cartesian_from_classical(c, mu, rc, vc);
      for (int k = 0; k < 3; ++k) {
        EXPECT_NEAR(r[k], rc[k], 1e-12 * c.a) << k;
        EXPECT_NEAR(v[k], vc[k], 1e-12 * std::sqrt(mu / c.a) * 10) << k;
      }
    }
  }
}

TEST(RoundTrip, EquinoctialCartesianEquinoctial) {
  for (const auto& c : test_orbits()) {
    for (double mu : {1.0, 81.3}) {
      const auto x = equinoctial_from_classical(c);
      double r[3], v[3];
      position_velocity(x.data(), mu, r, v);
      const auto y = equinoctial_from_cartesian(r, v, mu);
      EXPECT_NEAR(y[0], x[0], 1e-10 * x[0]);
      EXPECT_NEAR(angle_diff(y[1], x[1]), 0.0, 1e-10);
      for (int k = 2; k < 6; ++k) EXPECT_NEAR(y[k], x[k], 1e-10) << k;
    }
  }
}

TEST(Frames, RotationIsOrthogonalWithAngularMomentumThirdColumn) {
  const auto x = equinoctial_from_classical({2.0, 0.4, 65 * kDeg, 1.0, 2.0, 3.0});
  double R[9];
  rotation_R(x[4], x[5], R);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double s = 0;
      for (int k = 0; k < 3; ++k) s += R[3 * k + i] * R[3 * k + j];
      EXPECT_NEAR(s, i == j ? 1.0 : 0.0, 1e-14);
    }
  double r[3], v[3], h[3];
  position_velocity(x.data(), 1.0, r, v);
  cross(r, v, h);
  const double hn = norm(h);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(h[k] / hn, R[3 * k + 2], 1e-13);
}

TEST(Frames, ToLocal) {
  for (const auto& c : test_orbits()) {
    const auto x = equinoctial_from_classical(c);
    double r[3], v[3], h[3], lr[3], lv[3];
    position_velocity(x.data(), 1.0, r, v);
    to_local(x.data(), 1.0, r, lr);
    to_local(x.data(), 1.0, v, lv);
    cross(r, v, h);
    const double rn = norm(r);
    EXPECT_NEAR(lr[0], rn, 1e-12 * rn);
    EXPECT_NEAR(lr[1], 0.0, 1e-12 * rn);
    EXPECT_NEAR(lr[2], 0.0, 1e-12 * rn);
    EXPECT_NEAR(lv[0], dot(r, v) / rn, 1e-12);
    EXPECT_NEAR(lv[1], norm(h) / rn, 1e-12);  // transverse = along the motion
    EXPECT_NEAR(lv[2], 0.0, 1e-12);
    // angular momentum is purely normal; a generic vector keeps its length
    double lh[3], lw[3];
    to_local(x.data(), 1.0, h, lh);
    EXPECT_NEAR(lh[0], 0.0, 1e-12);
    EXPECT_NEAR(lh[1], 0.0, 1e-12);
    EXPECT_NEAR(lh[2], norm(h), 1e-12);
    const double w[3] = {0.3, -1.2, 0.7};
    to_local(x.data(), 1.0, w, lw);
    EXPECT_NEAR(norm(lw), norm(w), 1e-13);
    EXPECT_NEAR(lw[0], dot(w, r) / rn, 1e-13);
  }
}

// ---------------------------------------------------------------------------------------------
// Gauss variational equations against a Cartesian integration with a constant RTN acceleration
// ---------------------------------------------------------------------------------------------
using State = std::array<double, 6>;

State cartesian_rhs(const State& y, double mu, const double A[3]) {
  const double* r = y.data();
  const double* v = y.data() + 3;
  double h[3], N[3], Tt[3];
  cross(r, v, h);
  const double rn = norm(r), hn = norm(h);
  const double Rh[3] = {r[0] / rn, r[1] / rn, r[2] / rn};
  for (int k = 0; k < 3; ++k) N[k] = h[k] / hn;
  cross(N, Rh, Tt);
  const double g = -mu / (rn * rn * rn);
  State d;
  for (int k = 0; k < 3; ++k) {
    d[k] = v[k];
    d[3 + k] = g * r[k] + A[0] * Rh[k] + A[1] * Tt[k] + A[2] * N[k];
  }
  return d;
}

State equinoctial_rhs(const State& x, double mu, const double A[3]) {
  State d;
  gauss_rates(x.data(), mu, A[0], A[1], A[2], d.data());
  return d;
}

template <class F>
State rk4(F f, State y, double t_end, int steps) {
  const double h = t_end / steps;
  for (int s = 0; s < steps; ++s) {
    State k1 = f(y), y2, y3, y4;
    for (int i = 0; i < 6; ++i) y2[i] = y[i] + 0.5 * h * k1[i];
    State k2 = f(y2);
    for (int i = 0; i < 6; ++i) y3[i] = y[i] + 0.5 * h * k2[i];
    State k3 = f(y3);
    for (int i = 0; i < 6; ++i) y4[i] = y[i] + h * k3[i];
    State k4 = f(y4);
    for (int i = 0; i < 6; ++i) y[i] += h / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
  }
  return y;
}

const double kAccels[][3] = {{0.01, 0.0, 0.0}, {0.0, 0.01, 0.0}, {0.0, 0.0, 0.01}, {0.003, -0.007, 0.005}};

TEST(GaussEquations, RatesMatchCentralDifferenceOfCartesianFlow) {
  const double mu = 1.0;
  for (const auto& c : test_orbits()) {
    if (c.a > 10) continue;
    for (const auto& A : kAccels) {
      const auto x0 = equinoctial_from_classical(c);
      State y0;
      position_velocity(x0.data(), mu, y0.data(), y0.data() + 3);
      const auto f = [&](const State& y) { return cartesian_rhs(y, mu, A); };
      const double dt = 1e-3;
      const State yp = rk4(f, y0, dt, 20), ym = rk4(f, y0, -dt, 20);
      const auto xp = equinoctial_from_cartesian(yp.data(), yp.data() + 3, mu);
      const auto xm = equinoctial_from_cartesian(ym.data(), ym.data() + 3, mu);
      State rate;
      gauss_rates(x0.data(), mu, A[0], A[1], A[2], rate.data());
      for (int k = 0; k < 6; ++k) {
        const double diff = (k == 1) ? angle_diff(xp[k], xm[k]) : xp[k] - xm[k];
        const double fd = diff / (2.0 * dt);
        EXPECT_NEAR(rate[k], fd, 1e-6 * std::max(1.0, std::abs(fd)))
            << "element " << k << " a=" << c.a << " e=" << c.e << " A=" << A[0] << "," << A[1] << "," << A[2];
      }
      // the perturbation part of dl/dt, isolated
      const auto g = geometry(x0.data(), mu);
      EXPECT_NEAR(rate[1] - g.n, angle_diff(xp[1], xm[1]) / (2.0 * dt) - g.n, 1e-6);
    }
  }
}

TEST(GaussEquations, IntegratedElementsTrackCartesianFlow) {
  const double mu = 1.0;
  for (const auto& c : test_orbits()) {
    if (c.a > 10) continue;
    for (const auto& A : kAccels) {
      const auto x0 = equinoctial_from_classical(c);
      State y0, xs0;
      position_velocity(x0.data(), mu, y0.data(), y0.data() + 3);
      for (int k = 0; k < 6; ++k) xs0[k] = x0[k];
      const double T = 2.0;
      const State y1 = rk4([&](const State& y) { return cartesian_rhs(y, mu, A); }, y0, T, 4000);
      const State x1 = rk4([&](const State& x) { return equinoctial_rhs(x, mu, A); }, xs0, T, 4000);
      const auto xc = equinoctial_from_cartesian(y1.data(), y1.data() + 3, mu);
      EXPECT_NEAR(x1[0], xc[0], 1e-8 * xc[0]);
      EXPECT_NEAR(angle_diff(x1[1], xc[1]), 0.0, 1e-8);
      for (int k = 2; k < 6; ++k) EXPECT_NEAR(x1[k], xc[k], 1e-8) << k;
      // and the perturbation did change the orbit noticeably
      double change = 0.0;
      for (int k = 0; k < 6; ++k) change += std::abs(k == 1 ? 0.0 : x1[k] - x0[k]);
      EXPECT_GT(change, 1e-3);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Moon ephemeris
// ---------------------------------------------------------------------------------------------
TEST(Moon, PerigeeDistanceDirectionAndMeanMotion) {
  for (auto mode : {MoonMeanMotion::paper, MoonMeanMotion::consistent}) {
    const MoonOrbit m(mode);
    const double mu = mode == MoonMeanMotion::paper ? 1.0 : 1.0 + 0.0123000371;
    EXPECT_DOUBLE_EQ(m.mu_orbit, mu);
    EXPECT_NEAR(m.n, std::sqrt(mu / std::pow(60.27, 3)), 1e-18);
    double r[3], v[3], S[9];
    moon_state(m, 0.0, r, v);
    moon_plane_matrix(m, S);
    EXPECT_NEAR(norm(r), 60.27 * (1.0 - 0.0549), 1e-12);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(r[k] / norm(r), S[3 * k], 1e-14);  // along S e_x
    // vis-viva at perigee
    EXPECT_NEAR(dot(v, v), mu * (2.0 / norm(r) - 1.0 / 60.27), 1e-15);
    // a full period returns to perigee
    double r2[3], v2[3];
    moon_state(m, 2.0 * kPi / m.n, r2, v2);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(r2[k], r[k], 1e-9);
    // inclination of the moon's plane to the ECI equator is 25 deg
    EXPECT_NEAR(std::acos(S[8]), 25.0 * kDeg, 1e-15);
  }
}

TEST(Moon, VelocityIsDerivativeOfPositionAndAngularMomentumIsNormal) {
  MoonOrbit m(MoonMeanMotion::consistent);
  m.raan = 0.7;
  m.argp = 2.1;
  m.inclination = 18.2 * kDeg;
  m.set_mean_motion(MoonMeanMotion::consistent);
  for (const MoonOrbit& mo : {MoonOrbit(MoonMeanMotion::paper), m}) {
    double S[9];
    moon_plane_matrix(mo, S);
    for (double t : {0.0, 123.4, 1234.5, 2500.0, -800.0}) {
      double r[3], v[3], rp[3], vp[3], rm[3], vm[3], h[3];
      moon_state(mo, t, r, v);
      const double dt = 0.1;
      moon_state(mo, t + dt, rp, vp);
      moon_state(mo, t - dt, rm, vm);
      const double vn = norm(v);
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(v[k], (rp[k] - rm[k]) / (2 * dt), 1e-8 * vn) << t;
      cross(r, v, h);
      const double hn = norm(h);
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(h[k] / hn, S[3 * k + 2], 1e-13);
      EXPECT_NEAR(hn, std::sqrt(mo.mu_orbit * mo.a * (1 - mo.e * mo.e)), 1e-13);
      // MCNR basis = S^T ECI
      double rq[3], vq[3];
      moon_state_mcnr(mo, t, rq, vq);
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(S[k] * r[0] + S[3 + k] * r[1] + S[6 + k] * r[2], rq[k], 1e-12);
    }
  }
}

TEST(Moon, JetDerivativesInTime) {
  using J1 = Jet1<1>;
  using J2 = Jet2<1>;
  for (auto mode : {MoonMeanMotion::paper, MoonMeanMotion::consistent}) {
    const MoonOrbit m(mode);
    for (double t : {0.0, 400.0, 1900.0}) {
      J1 r[3], v[3];
      moon_state(m, J1(t, 0), r, v);
      double vp[3], vm[3], rr[3];
      const double dt = 0.1;
      moon_state(m, t + dt, rr, vp);
      moon_state(m, t - dt, rr, vm);
      for (int k = 0; k < 3; ++k) {
        EXPECT_NEAR(r[k].v[0], v[k].a, 1e-14);
        const double fd = (vp[k] - vm[k]) / (2 * dt);
        EXPECT_NEAR(v[k].v[0], fd, 1e-6 * std::abs(fd) + 1e-15);
      }
      // nested: d2r/dt2 = -mu r/|r|^3 (two-body motion with the mu that n uses)
      J2 tt;
      tt.a = J1(t, 0);
      tt.v[0] = J1(1.0);
      J2 r2[3], v2[3];
      moon_state(m, tt, r2, v2);
      const double rv[3] = {r2[0].a.a, r2[1].a.a, r2[2].a.a};
      const double rn = norm(rv);
      for (int k = 0; k < 3; ++k)
        EXPECT_NEAR(r2[k].v[0].v[0], -m.mu_orbit * rv[k] / (rn * rn * rn), 1e-12 / (rn * rn));
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Third body
// ---------------------------------------------------------------------------------------------
TEST(ThirdBody, MatchesBarycentricAccelerations) {
  const double muE = 1.0, muM = 0.0123000371;
  const double E[3] = {-0.7, 0.2, 0.1}, M[3] = {55.0, 20.0, -12.0};
  const double Ss[][3] = {{10.0, -3.0, 2.0}, {50.0, 15.0, -10.0}, {56.0, 21.5, -11.0}};
  const auto grav = [](double mu, const double from[3], const double to[3], double a[3]) {
    const double d[3] = {to[0] - from[0], to[1] - from[1], to[2] - from[2]};
    const double n = norm(d);
    for (int k = 0; k < 3; ++k) a[k] = -mu * d[k] / (n * n * n);
  };
  for (const auto& S : Ss) {
    double aSE[3], aSM[3], aEM[3], aME[3];
    grav(muE, E, S, aSE);  // on S by Earth
    grav(muM, M, S, aSM);  // on S by moon
    grav(muM, M, E, aEM);  // on Earth by moon
    grav(muE, E, M, aME);  // on moon by Earth
    double rES[3], rEM[3], rMS[3];
    for (int k = 0; k < 3; ++k) {
      rES[k] = S[k] - E[k];
      rEM[k] = M[k] - E[k];
      rMS[k] = S[k] - M[k];
    }
    double pE[3], pM[3];
    third_body_on_spacecraft_earth_phase(rES, rEM, muM, pE);
    third_body_on_spacecraft_moon_phase(rMS, rEM, muE, pM);
    for (int k = 0; k < 3; ++k) {
      // relative to Earth: a_S - a_E = Kepler(Earth) + perturbation
      EXPECT_NEAR(aSE[k] + aSM[k] - aEM[k], aSE[k] + pE[k], 1e-15);
      // relative to moon: a_S - a_M = Kepler(moon) + perturbation
      EXPECT_NEAR(aSE[k] + aSM[k] - aME[k], aSM[k] + pM[k], 1e-14);
    }
  }
}

// The local-frame form the dynamics use (third_body_local_*) against the inertial accelerations
// at the position of Eq. (24), resolved by Eqs. (29), (30), for spacecraft on every test orbit and
// moons near and far (the moon phase's distances are in moon units, so the moon is far).
TEST(ThirdBody, LocalFrameFormMatchesInertialAccelerationsResolved) {
  const double muM = 0.0123000371;
  const double moons[][3] = {{55.0, 20.0, -12.0}, {-40.0, 45.0, 3.0}, {1.2, -0.4, 0.9}};
  for (const auto& c : test_orbits()) {
    const auto x = equinoctial_from_classical(c);
    const auto g = geometry(x.data(), 1.0);
    double R[9], r[3];
    rotation_R(x[4], x[5], R);
    position(g, R, r);
    for (const auto& rm : moons) {
      double e[3];  // R^T r_EM
      for (int j = 0; j < 3; ++j) e[j] = R[j] * rm[0] + R[3 + j] * rm[1] + R[6 + j] * rm[2];
      const double rm2 = dot(rm, rm), inv3 = 1.0 / (rm2 * std::sqrt(rm2));
      for (const bool earth_phase : {true, false}) {
        const double mu = earth_phase ? muM : 1.0 / muM;
        double inertial[3], expected[3], local[3];
        if (earth_phase) {
          third_body_on_spacecraft_earth_phase(r, rm, mu, inertial);
          third_body_local_earth_phase(g.r, g.cosL, g.sinL, e, rm2, mu * inv3, mu, local);
        } else {
          third_body_on_spacecraft_moon_phase(r, rm, mu, inertial);
          third_body_local_moon_phase(g.r, g.cosL, g.sinL, e, rm2, mu * inv3, mu, local);
        }
        to_local(g, x.data(), inertial, expected);
        const double scale = norm(inertial);
        for (int k = 0; k < 3; ++k)
          EXPECT_NEAR(local[k], expected[k], 1e-12 * scale)
              << "a " << c.a << " e " << c.e << " moon " << rm[0] << " earth phase " << earth_phase;
      }
    }
  }
}

// ---------------------------------------------------------------------------------------------
// AD: Jet derivatives of the dynamics' building blocks against finite differences
// ---------------------------------------------------------------------------------------------
TEST(AD, GaussRatesJacobian) {
  using J = Jet1<9>;
  const auto eval = [](const std::array<double, 9>& p, double mu) {
    std::array<double, 6> d;
    gauss_rates(p.data(), mu, p[6], p[7], p[8], d.data());
    return d;
  };
  for (const auto& c : test_orbits()) {
    for (double mu : {1.0, 0.0123}) {
      const auto x = equinoctial_from_classical(c);
      std::array<double, 9> p = {x[0], x[1], x[2], x[3], x[4], x[5], 0.003, -0.007, 0.005};
      J in[9], d[6];
      for (int j = 0; j < 9; ++j) in[j] = J(p[j], j);
      gauss_rates(in, mu, in[6], in[7], in[8], d);
      for (int j = 0; j < 9; ++j) {
        const double h = 1e-5 * std::max(1.0, std::abs(p[j]));
        auto pp = p, pm = p;
        pp[j] += h;
        pm[j] -= h;
        const auto dp = eval(pp, mu), dm = eval(pm, mu);
        for (int i = 0; i < 6; ++i) {
          const double fd = (dp[i] - dm[i]) / (2 * h);
          EXPECT_NEAR(d[i].v[j], fd, 1e-6 * std::abs(fd) + 1e-9) << i << "," << j << " e=" << c.e;
        }
      }
    }
  }
}

// A dynamics-like scalar built from every templated function (Earth phase and moon phase), so
// that nested Jets compile through all of them and the Hessian is checked against finite
// differences of the Jet1 gradient. Inputs: x (6) and t.
template <class T>
T composite(const T* p, const MoonOrbit& m) {
  const double muE = 1.0;
  const T* x = p;
  const T& t = p[6];
  const auto g = geometry(x, muE);
  T r[3], v[3], rM[3], vM[3], acc[3], loc[3], accM[3], d[6];
  position_velocity(g, x, muE, r, v);
  moon_state(m, t, rM, vM);
  third_body_on_spacecraft_earth_phase(r, rM, m.mu_moon, acc);
  T rMS[3];
  for (int k = 0; k < 3; ++k) rMS[k] = r[k] - rM[k];
  third_body_on_spacecraft_moon_phase(rMS, rM, muE, accM);
  for (int k = 0; k < 3; ++k) acc[k] = acc[k] + 1e-3 * accM[k] + 1e-4 * vM[k];
  to_local(g, x, acc, loc);
  gauss_rates(g, x, muE, loc[0], loc[1] + 1e-2, loc[2], d);
  T s = d[0];
  const double w[6] = {1.0, 3.0, -2.0, 0.5, 1.5, -1.0};
  for (int k = 1; k < 6; ++k) s = s + w[k] * d[k];
  return s;
}

TEST(AD, NestedJetHessianOfCompositeDynamics) {
  using J1 = Jet1<7>;
  using J2 = Jet2<7>;
  const MoonOrbit m(MoonMeanMotion::consistent);
  const auto x = equinoctial_from_classical({30.0, 0.3, 35 * kDeg, 0.4, 1.2, 2.0});
  const std::array<double, 7> p = {x[0], x[1], x[2], x[3], x[4], x[5], 150.0};
  const auto grad = [&](const std::array<double, 7>& q) {
    J1 in[7];
    for (int j = 0; j < 7; ++j) in[j] = J1(q[j], j);
    const J1 s = composite(in, m);
    std::array<double, 7> g;
    for (int j = 0; j < 7; ++j) g[j] = s.v[j];
    return g;
  };
  // gradient against finite differences of the double version
  const auto g = grad(p);
  for (int j = 0; j < 7; ++j) {
    const double h = 1e-5 * std::max(1.0, std::abs(p[j]));
    auto pp = p, pm = p;
    pp[j] += h;
    pm[j] -= h;
    const double fd = (composite(pp.data(), m) - composite(pm.data(), m)) / (2 * h);
    EXPECT_NEAR(g[j], fd, 1e-6 * std::abs(fd) + 1e-11) << j;
  }
  J2 in[7];
  for (int j = 0; j < 7; ++j) {
    in[j].a = J1(p[j], j);
    in[j].v[j] = J1(1.0);
  }
  const J2 s = composite(in, m);
  EXPECT_NEAR(s.a.a, composite(p.data(), m), 1e-15);
  for (int i = 0; i < 7; ++i) {
    const double h = 1e-5 * std::max(1.0, std::abs(p[i]));
    auto pp = p, pm = p;
    pp[i] += h;
    pm[i] -= h;
    const auto gp = grad(pp), gm = grad(pm);
    for (int j = 0; j < 7; ++j) {
      const double fd = (gp[j] - gm[j]) / (2 * h);
      EXPECT_NEAR(s.v[j].v[i], fd, 1e-6 * std::abs(fd) + 1e-11) << i << "," << j;
      EXPECT_NEAR(s.v[j].v[i], s.v[i].v[j], 1e-12 * (1 + std::abs(fd)));
    }
  }
}

}  // namespace
