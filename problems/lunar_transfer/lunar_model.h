// Physics of the Herman & Conway (1998) Earth-moon low-thrust transfer ("Optimal, Low-Thrust,
// Earth-Moon Orbit Transfer", JGCD 21(1)): equinoctial elements, the augmented Kepler equation,
// the Gauss variational equations, the frames, the moon ephemeris and the third-body terms.
//
// Everything that enters the dynamics is templated on the scalar T = double, ceres::Jet<double,N>
// or the nested ceres::Jet<ceres::Jet<double,N>,N> (see framework/autodiff.h).
//
// State order everywhere: x = (a, l, P1, P2, Q1, Q2) with l the MEAN longitude,
//   P1 = e sin(varpi), P2 = e cos(varpi), varpi = Omega + omega,
//   Q1 = tan(i/2) sin(Omega), Q2 = tan(i/2) cos(Omega)
// (the "direct" equinoctial set of Broucke & Cefola / Battin, retrograde factor +1).
//
// Corrections of the OCR'd paper (checked against Battin, "An Introduction to the Mathematics and
// Methods of Astrodynamics", sec. 10.x, and from first principles; each is also exercised by the
// unit tests):
//   * Eq. (25): the (3,3) entry of R is 1 - Q1^2 - Q2^2 (OCR: 1 - Q2^2 - Q2^2).
//   * Eq. (27): the (1,1) entry of S is cO cw - sO sw ci (OCR: ... si).
//   * Eq. (30): the (3,3) entry of T is 1 (OCR: 0).
// Eqs. (5)-(7), (12)-(17), (22)-(24), (26), (28), (29), (33), (34) are used as printed.
#pragma once

#include <array>
#include <cmath>
#include <limits>
#include <numbers>

#include "framework/autodiff.h"

namespace lobatto::lunar {

// ---------------------------------------------------------------------------------------------
// Augmented Kepler equation, Eq. (5):  l = K + P1 cos K - P2 sin K.
// ---------------------------------------------------------------------------------------------

// Solves Eq. (5) for the eccentric longitude K in double. l may have any magnitude: it is reduced
// to lr in [-pi, pi] (l = lr + 2 pi k), the equation is solved for lr, and K = Kr + 2 pi k is
// returned, so that K is on the same branch as l: |K - l| <= e. F(K) = K + P1 cos K - P2 sin K - l
// has F' = 1 - P1 sin K - P2 cos K >= 1 - e > 0 (monotone), and |F(K) - (K - l)| <= e, so the root
// lies in [lr - e, lr + e]. Safeguarded Halley iteration inside that bracket, from K = lr
// (bisection whenever a step leaves it). Requires e = sqrt(P1^2 + P2^2) < 1; for e >= 1 the
// result is still finite but may not be the (then non-unique) root. NaN in, NaN out.
// The root K with sin K and cos K. Halley's step (F'' = P2 sin K - P1 cos K), since each iteration's
// sine and cosine are most of the cost and it needs fewer iterations than Newton's.
// The root's sine and cosine are formed from the last ones over the final step d (below 1e-4: the
// angle-sum formula with sin d, cos d to O(d^5), exact in double) instead of being taken anew.
struct KeplerRoot {
  double K, s, c;
};
inline KeplerRoot solve_eccentric_longitude_sc(double l, double P1, double P2) {
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  if (!std::isfinite(l) || !std::isfinite(P1) || !std::isfinite(P2)) return {nan, nan, nan};
  constexpr double two_pi = 2.0 * std::numbers::pi;
  const double lr = std::remainder(l, two_pi);  // exact, in [-pi, pi]
  const double offset = l - lr;
  const double e = std::hypot(P1, P2);
  double lo = lr - e - 1e-12;
  double hi = lr + e + 1e-12;
  // A Halley step d leaves an error of about |2 F' F''' - 3 F''^2| / (12 F'^2) |d|^3, at most
  // (e / (6 (1 - e)) + e^2 / (4 (1 - e)^2)) |d|^3 (|F''|, |F'''| <= e, F' >= 1 - e): once twice
  // that is below 1e-17 the step is the last.
  const double halley_error_factor =
      e < 1.0 ? 2.0 * (e / (6.0 * (1.0 - e)) + e * e / (4.0 * (1.0 - e) * (1.0 - e))) : HUGE_VAL;
  double K = lr;
  double s = nan, c = nan, step = nan;  // s, c: of K - step
  for (int it = 0; it < 200; ++it) {
    s = std::sin(K);
    c = std::cos(K);
    step = 0.0;
    const double f = K + P1 * c - P2 * s - lr;
    if (f == 0.0) break;
    if (f < 0.0)
      lo = K;
    else
      hi = K;
    const double fp = 1.0 - P1 * s - P2 * c;
    const double fpp = P2 * s - P1 * c;
    const double den = 2.0 * fp * fp - f * fpp;
    double Kn = (fp > 0.0 && den > 0.0) ? K - 2.0 * f * fp / den : lo;
    const bool halley = Kn > lo && Kn < hi;
    if (!halley) Kn = 0.5 * (lo + hi);  // the step left the bracket: bisect
    step = Kn - K;
    K = Kn;
    const double size = std::abs(step);
    if (size <= 1e-15 || (halley && halley_error_factor * size * size * size <= 1e-17) ||
        hi - lo <= 4.0 * std::numeric_limits<double>::epsilon())
      break;
  }
  if (step != 0.0) {
    if (std::abs(step) < 1e-4) {
      const double d2 = step * step;
      const double sd = step * (1.0 - d2 / 6.0), cd = 1.0 - 0.5 * d2 * (1.0 - d2 / 12.0);
      const double s1 = s * cd + c * sd, c1 = c * cd - s * sd;
      s = s1;
      c = c1;
    } else {
      s = std::sin(K);
      c = std::cos(K);
    }
  }
  return {offset + K, s, c};
}
inline double solve_eccentric_longitude(double l, double P1, double P2) {
  return solve_eccentric_longitude_sc(l, P1, P2).K;
}

// sin x and cos x of a derivative type whose value lies within a few rounding errors of x0, from
// s0 = sin x0 and c0 = cos x0: the value by sin(x0 + d) = s0 + c0 d (d^2 below rounding; beyond
// 1e-6 they are taken anew), the derivatives by the chain rule through e = x - value(x), a number
// of value 0 whose square carries only the second-order term: (sin x)'' = cos x x'' - sin x x'x'^T.
template <class T>
void sin_cos_near(const T& x, double x0, double s0, double c0, T& sx, T& cx) {
  const double xv = lobatto::value_of(x), d = xv - x0;
  double s = s0 + c0 * d, c = c0 - s0 * d;
  if (!(std::abs(d) <= 1e-6)) s = std::sin(xv), c = std::cos(xv);
  if constexpr (requires { chain(x, s, c, -s); }) {  // SecondOrderJet: its one-pass chain rule
    sx = chain(x, s, c, -s);
    cx = chain(x, c, -s, -c);
  } else {
    const T e = x - xv;
    const T e2 = e * e;
    sx = s + c * e - (0.5 * s) * e2;
    cx = c - s * e - (0.5 * c) * e2;
  }
}

// Eccentric longitude with exact derivatives (any T), by the implicit-function theorem, not by
// differentiating the solver's iterations. The root K0 is found in double; with F(K, p) =
// K + P1 cos K - P2 sin K - l and its K-derivatives F', F'' taken at the constant K0 (each a
// function of p = (l, P1, P2) alone, F vanishing at the solved p), F(K0 + d, p) = 0 to second
// order is  d = -q - F'' q^2 / (2 F'),  q = F / F':  one Halley step from the root. Its error is
// O(|dp|^3), so values, first and second derivatives are exact (what Jets and SecondOrderJet
// carry), and sin, cos are taken of the number K0 only: no sine of a derivative type.
template <class T>
T eccentric_longitude(const T& l, const T& P1, const T& P2, KeplerRoot& root) {
  root = solve_eccentric_longitude_sc(lobatto::value_of(l), lobatto::value_of(P1), lobatto::value_of(P2));
  const double K0 = root.K, s = root.s, c = root.c;
  const T F = (K0 - l) + P1 * c - P2 * s;
  const T F1 = 1.0 - P1 * s - P2 * c;
  const T F2 = P2 * s - P1 * c;
  const T q = F / F1;
  return K0 - q - 0.5 * F2 * q * q / F1;
}
template <class T>
T eccentric_longitude(const T& l, const T& P1, const T& P2) {
  KeplerRoot root;
  return eccentric_longitude(l, P1, P2, root);
}

// Kepler's equation (28), M = E - e sin E, robust for any M and 0 <= e < 1. It is Eq. (5) with
// P1 = 0, P2 = e; E is on the same branch as M (|E - M| <= e).
inline double solve_kepler(double M, double e) { return solve_eccentric_longitude(M, 0.0, e); }

// Eccentric anomaly with exact derivatives wrt M (the same Halley step from the root; F' and F''
// are numbers here, so this costs a few operations of T).
template <class T>
T eccentric_anomaly(const T& M, double e, KeplerRoot& root) {
  root = solve_eccentric_longitude_sc(lobatto::value_of(M), 0.0, e);
  const double E0 = root.K, s = root.s, c = root.c;
  const double F1 = 1.0 - e * c, F2 = e * s;
  const T q = ((E0 - e * s) - M) / F1;
  return E0 - q - (0.5 * F2 / F1) * q * q;
}
template <class T>
T eccentric_anomaly(const T& M, double e) {
  KeplerRoot root;
  return eccentric_anomaly(M, e, root);
}
// E(M) with sin E and cos E (the root's, carried over: sin_cos_near).
template <class T>
void eccentric_anomaly_sin_cos(const T& M, double e, T& sE, T& cE) {
  KeplerRoot root;
  const T E = eccentric_anomaly(M, e, root);
  sin_cos_near(E, root.K, root.s, root.c, sE, cE);
}

// ---------------------------------------------------------------------------------------------
// Orbit geometry from equinoctial elements.
// ---------------------------------------------------------------------------------------------
template <class T>
struct Geometry {
  T K;         // eccentric longitude, Eq. (5)
  T sinL;      // true longitude L = varpi + f, Eq. (6)
  T cosL;      //                                Eq. (7)
  T r;         // a (1 - P1 sin K - P2 cos K)
  T a_over_r;  // 1 / (1 - P1 sin K - P2 cos K)
  T p_over_r;  // 1 + P1 sin L + P2 cos L
  T r_over_h;  // h / (mu p/r)
  T h;         // n a b, specific angular momentum
  T n;         // sqrt(mu / a^3)
  T b;         // a sqrt(1 - P1^2 - P2^2), semiminor axis
  T a_ab;      // a / (a + b) = 1 / (1 + sqrt(1 - P1^2 - P2^2))
};

template <class T>
Geometry<T> geometry(const T* x, double mu) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const T& a = x[0];
  const T& l = x[1];
  const T& P1 = x[2];
  const T& P2 = x[3];
  Geometry<T> g;
  KeplerRoot root;
  g.K = eccentric_longitude(l, P1, P2, root);
  T sK, cK;
  sin_cos_near(g.K, root.K, root.s, root.c, sK, cK);  // the root's sine and cosine carried over
  const T one_minus = 1.0 - P1 * sK - P2 * cK;
  g.r = a * one_minus;
  g.a_over_r = 1.0 / one_minus;
  // (Common factors formed once: in a derivative type each product is a pass over its numbers.)
  const T p11 = P1 * P1, p22 = P2 * P2, p12 = P1 * P2;
  const T s = sqrt(1.0 - p11 - p22);
  g.b = a * s;
  g.a_ab = 1.0 / (1.0 + s);
  const T c12 = g.a_ab * p12;
  g.sinL = g.a_over_r * ((1.0 - g.a_ab * p22) * sK + c12 * cK - P1);
  g.cosL = g.a_over_r * ((1.0 - g.a_ab * p11) * cK + c12 * sK - P2);
  const T na = sqrt(mu / a);  // n a
  g.n = na / a;
  g.h = na * g.b;
  g.p_over_r = 1.0 + P1 * g.sinL + P2 * g.cosL;
  g.r_over_h = g.h / (mu * g.p_over_r);
  return g;
}

// Eq. (25), row-major, (3,3) entry corrected to 1 - Q1^2 - Q2^2. Its columns are the equinoctial
// frame (f, g, w): f, g span the orbit plane (L measured from f), w is along the angular momentum.
template <class T>
void rotation_R(const T& Q1, const T& Q2, T R[9]) {
  const T q11 = Q1 * Q1, q22 = Q2 * Q2, q12 = Q1 * Q2;
  const T s = 1.0 / (1.0 + q11 + q22);
  const T s2 = 2.0 * s;
  R[0] = (1.0 - q11 + q22) * s;
  R[1] = q12 * s2;
  R[2] = Q1 * s2;
  R[3] = R[1];
  R[4] = (1.0 + q11 - q22) * s;
  R[5] = -(Q2 * s2);
  R[6] = -R[2];
  R[7] = -R[5];
  R[8] = (1.0 - q11 - q22) * s;
}

// Eq. (24) alone, with the Geometry and R (Eq. 25) already computed for x (the dynamics resolve the
// third body on the local frame instead: third_body_local_*; tests check the two agree).
template <class T>
void position(const Geometry<T>& g, const T R[9], T r[3]) {
  const T X = g.r * g.cosL, Y = g.r * g.sinL;
  for (int i = 0; i < 3; ++i) r[i] = R[3 * i] * X + R[3 * i + 1] * Y;
}

// Eqs. (24) and (33), with the Geometry already computed for x.
template <class T>
void position_velocity(const Geometry<T>& g, const T* x, double mu, T r[3], T v[3]) {
  T R[9];
  rotation_R(x[4], x[5], R);
  position(g, R, r);
  const T muh = mu / g.h;
  const T VX = -muh * (x[2] + g.sinL), VY = muh * (x[3] + g.cosL);
  for (int i = 0; i < 3; ++i) v[i] = R[3 * i] * VX + R[3 * i + 1] * VY;
}

template <class T>
void position_velocity(const T* x, double mu, T r[3], T v[3]) {
  position_velocity(geometry(x, mu), x, mu, r, v);
}

// Gauss variational equations (12)-(17) for the direct equinoctial set, as dx/dt = n e_l + B A
// with A = (AR, AT, AN) the perturbing accelerations along the radial, transverse (in-plane,
// direction of motion side) and orbit-normal (angular momentum) directions. As printed in the
// paper, which agrees with Battin. B's 13 non-zero entries, row by row (a, l, P1, P2, Q1, Q2):
// a: R T; l: R T N; P1: R T N; P2: R T N; Q1: N; Q2: N.
constexpr int kGaussEntries = 13;

// The entries of B that depend on the orbit's shape and the position in it alone, (a, l, P1, P2):
// the R and T columns of the rows a, l, P1, P2 (indices 0, 1, 2, 3, 5, 6, 8, 9).
template <class T>
void gauss_matrix_in_plane(const Geometry<T>& g, const T* x, T B[kGaussEntries]) {
  const T& a = x[0];
  const T& P1 = x[2];
  const T& P2 = x[3];
  const T& sL = g.sinL;
  const T& cL = g.cosL;
  const T& pr = g.p_over_r;
  const T& rh = g.r_over_h;
  const T one_pr = 1.0 + pr;
  const T aa_h = 2.0 * a * a / g.h;
  const T w = P2 * sL - P1 * cL;  // and P1 sin L + P2 cos L = p/r - 1
  // (12)
  B[0] = aa_h * w;
  B[1] = aa_h * pr;
  // (13), without the mean motion
  B[2] = -rh * (g.a_ab * pr * (pr - 1.0) + 2.0 * g.b / a);
  B[3] = rh * (g.a_ab * one_pr * w);
  // (14)
  B[5] = -rh * (pr * cL);
  B[6] = rh * (P1 + one_pr * sL);
  // (15)
  B[8] = rh * (pr * sL);
  B[9] = rh * (P2 + one_pr * cL);
}

// The N column (indices 4, 7, 10, 11, 12), from (r/h) cos L and (r/h) sin L and the elements:
// with qn = Q1 cos L - Q2 sin L, (13)-(15) have -r/h qn times 1, P2 and -P1, and (16), (17)
// (1 + Q1^2 + Q2^2) r/(2h) times sin L and cos L. Written as products of a function of
// (a, l, P1, P2) and one of (P1, P2, Q1, Q2), so that each factor can be differentiated apart.
template <class T>
void gauss_matrix_normal(const T& rh_cosL, const T& rh_sinL, const T* x, T B[kGaussEntries]) {
  const T& P1 = x[2];
  const T& P2 = x[3];
  const T& Q1 = x[4];
  const T& Q2 = x[5];
  B[4] = Q2 * rh_sinL - Q1 * rh_cosL;  // -r/h qn
  B[7] = P2 * B[4];
  B[10] = -(P1 * B[4]);
  const T q = 0.5 * (1.0 + Q1 * Q1 + Q2 * Q2);
  B[11] = q * rh_sinL;
  B[12] = q * rh_cosL;
}

template <class T>
void gauss_matrix(const Geometry<T>& g, const T* x, T B[kGaussEntries]) {
  gauss_matrix_in_plane(g, x, B);
  gauss_matrix_normal(g.r_over_h * g.cosL, g.r_over_h * g.sinL, x, B);
}

// dx[0..5] += B (AR, AT, AN)
template <class T>
void add_gauss_matrix_times(const T B[kGaussEntries], const T& AR, const T& AT, const T& AN, T dx[6]) {
  dx[0] += B[0] * AR + B[1] * AT;
  dx[1] += B[2] * AR + B[3] * AT + B[4] * AN;
  dx[2] += B[5] * AR + B[6] * AT + B[7] * AN;
  dx[3] += B[8] * AR + B[9] * AT + B[10] * AN;
  dx[4] += B[11] * AN;
  dx[5] += B[12] * AN;
}

template <class T>
void gauss_rates(const Geometry<T>& g, const T* x, double /*mu*/, const T& AR, const T& AT, const T& AN,
                 T dx[6]) {
  T B[kGaussEntries];
  gauss_matrix(g, x, B);
  const T zero = g.n * 0.0;  // T(0.0) does not compile for a nested Jet
  for (int i = 0; i < 6; ++i) dx[i] = zero;
  dx[1] = g.n;
  add_gauss_matrix_times(B, AR, AT, AN, dx);
}

template <class T>
void gauss_rates(const T* x, double mu, const T& AR, const T& AT, const T& AN, T dx[6]) {
  gauss_rates(geometry(x, mu), x, mu, AR, AT, AN, dx);
}

// Eqs. (29), (30): f_local = T^T R^T f, (3,3) entry of T corrected to 1. Result is
// (radial, transverse, normal). f is on the basis of the elements x (ECI for geocentric elements,
// MCNR for selenocentric ones); R is Eq. (25) for x.
template <class T>
void to_local_with_R(const Geometry<T>& g, const T R[9], const T f_inertial[3], T f_local[3]) {
  T e[3];  // R^T f: components along the equinoctial frame (f, g, w)
  for (int j = 0; j < 3; ++j)
    e[j] = R[j] * f_inertial[0] + R[3 + j] * f_inertial[1] + R[6 + j] * f_inertial[2];
  f_local[0] = g.cosL * e[0] + g.sinL * e[1];
  f_local[1] = -g.sinL * e[0] + g.cosL * e[1];
  f_local[2] = e[2];
}

template <class T>
void to_local(const Geometry<T>& g, const T* x, const T f_inertial[3], T f_local[3]) {
  T R[9];
  rotation_R(x[4], x[5], R);
  to_local_with_R(g, R, f_inertial, f_local);
}

template <class T>
void to_local(const T* x, double mu, const T f_inertial[3], T f_local[3]) {
  to_local(geometry(x, mu), x, f_inertial, f_local);
}

// ---------------------------------------------------------------------------------------------
// Moon ephemeris, Eqs. (26)-(28), (34), in Earth canonical units (LU = 6378 km, TU = 806.8 s).
// ---------------------------------------------------------------------------------------------
enum class MoonMeanMotion {
  paper,       // n = sqrt(mu_E / a^3) as in the paper (below Eq. 28)
  consistent,  // n = sqrt((mu_E + mu_M) / a^3): the two-body relative motion of Earth and moon
};

struct MoonOrbit {
  double a = 60.27;  // Earth radii
  double e = 0.0549;
  double inclination = 25.0 * std::numbers::pi / 180.0;  // to the Earth equator, rad
  double raan = 0.0;
  double argp = 0.0;
  double mu_earth = 1.0;
  // mu_M / mu_E = 1 / 81.30056907 (DE430/DE440 Earth-moon mass ratio). The older, rounded
  // 0.01230002 (IAU 1976) differs by 1.4e-6 relative.
  double mu_moon = 0.0123000371;
  MoonMeanMotion mode = MoonMeanMotion::paper;
  double mu_orbit = 1.0;  // the mu used by n and h_M: mu_E (paper) or mu_E + mu_M (consistent)
  double n = 0.0;         // lunar mean motion, Earth TU^-1

  explicit MoonOrbit(MoonMeanMotion m = MoonMeanMotion::paper) { set_mean_motion(m); }
  // Recompute mu_orbit and n (call again after changing a, mu_earth or mu_moon).
  void set_mean_motion(MoonMeanMotion m) {
    mode = m;
    mu_orbit = (m == MoonMeanMotion::paper) ? mu_earth : mu_earth + mu_moon;
    n = std::sqrt(mu_orbit / (a * a * a));
  }
};

// S of Eq. (27), row-major, (1,1) entry corrected to cO cw - sO sw ci. It maps the moon's
// perifocal (= MCNR, Eq. 26a) basis to ECI: v_ECI = S v_MCNR, v_MCNR = S^T v_ECI.
inline void moon_plane_matrix(const MoonOrbit& m, double S[9]) {
  const double cO = std::cos(m.raan), sO = std::sin(m.raan);
  const double cw = std::cos(m.argp), sw = std::sin(m.argp);
  const double ci = std::cos(m.inclination), si = std::sin(m.inclination);
  S[0] = cO * cw - sO * sw * ci;
  S[1] = -cO * sw - sO * cw * ci;
  S[2] = sO * si;
  S[3] = sO * cw + cO * sw * ci;
  S[4] = -sO * sw + cO * cw * ci;
  S[5] = -cO * si;
  S[6] = sw * si;
  S[7] = cw * si;
  S[8] = ci;
}

// Moon position relative to Earth on the MCNR (perifocal) basis, Eq. (26a) without S, from its
// eccentric anomaly E; t in Earth TU since lunar perigee (M_M = n t).
template <class T>
void moon_position_mcnr(const MoonOrbit& m, const T& sE, const T& cE, T r[3]) {
  r[0] = m.a * (cE - m.e);
  r[1] = (m.a * std::sqrt(1.0 - m.e * m.e)) * sE;
  r[2] = lobatto::constant<T>(0.0);
}

template <class T>
void moon_position_mcnr(const MoonOrbit& m, const T& t, T r[3]) {
  using std::cos;
  using std::sin;
  T sE, cE;
  eccentric_anomaly_sin_cos(m.n * t, m.e, sE, cE);
  moon_position_mcnr(m, sE, cE, r);
}

// Moon position and velocity relative to Earth on the MCNR basis, Eqs. (26a), (34) without S.
template <class T>
void moon_state_mcnr(const MoonOrbit& m, const T& t, T r[3], T v[3]) {
  using std::cos;
  using std::sin;
  const double e = m.e;
  const double se = std::sqrt(1.0 - e * e);
  T sE, cE;
  eccentric_anomaly_sin_cos(m.n * t, e, sE, cE);
  moon_position_mcnr(m, sE, cE, r);
  const double hM = std::sqrt(m.mu_orbit * m.a * (1.0 - e * e));
  const double muh = m.mu_orbit / hM;
  const T den = 1.0 - e * cE;
  v[0] = (-muh * se) * sE / den;
  v[1] = (muh * (1.0 - e * e)) * cE / den;
  v[2] = lobatto::constant<T>(0.0);
}

// Moon position and velocity relative to Earth on the ECI basis, Eqs. (26), (27), (34). With
// h_M = sqrt(mu a (1 - e^2)) and the same mu as n, v is exactly dr/dt.
template <class T>
void moon_state(const MoonOrbit& m, const T& t, T r[3], T v[3]) {
  T rp[3], vp[3];
  moon_state_mcnr(m, t, rp, vp);
  double S[9];
  moon_plane_matrix(m, S);
  for (int i = 0; i < 3; ++i) {
    r[i] = S[3 * i] * rp[0] + S[3 * i + 1] * rp[1];
    v[i] = S[3 * i] * vp[0] + S[3 * i + 1] * vp[1];
  }
}

// The position alone, on the ECI basis (Eqs. 26, 27), with S from moon_plane_matrix.
template <class T>
void moon_position(const MoonOrbit& m, const double S[9], const T& t, T r[3]) {
  T rp[3];
  moon_position_mcnr(m, t, rp);
  for (int i = 0; i < 3; ++i) r[i] = S[3 * i] * rp[0] + S[3 * i + 1] * rp[1];
}

// ---------------------------------------------------------------------------------------------
// Third-body perturbations, Eqs. (22), (23).
// From first principles: with positions relative to the central body C, the perturbation is
//   (acceleration of S by the third body B) - (acceleration of C by B).
// Earth phase (C = Earth, B = moon): -mu_M r_MS/|r_MS|^3 - mu_M r_EM/|r_EM|^3 (Earth is pulled
// toward the moon, +mu_M r_EM/|r_EM|^3, which is subtracted).
// Moon phase (C = moon, B = Earth): -mu_E r_ES/|r_ES|^3 + mu_E r_EM/|r_EM|^3 (the moon is pulled
// toward Earth, -mu_E r_EM/|r_EM|^3, which is subtracted).
// Both agree with the signs printed in the paper's Eqs. (22) and (23).
// ---------------------------------------------------------------------------------------------
namespace detail {
template <class T>
T inv_norm3(const T d[3]) {
  using std::sqrt;
  const T d2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
  return 1.0 / (d2 * sqrt(d2));
}
}  // namespace detail

// Eq. (22). r_ES, r_EM on the same basis (ECI); acc on that basis.
template <class T>
void third_body_on_spacecraft_earth_phase(const T r_ES[3], const T r_EM[3], double mu_M, T acc[3]) {
  T r_MS[3];
  for (int i = 0; i < 3; ++i) r_MS[i] = r_ES[i] - r_EM[i];
  const T k_MS = mu_M * detail::inv_norm3(r_MS);
  const T k_EM = mu_M * detail::inv_norm3(r_EM);
  for (int i = 0; i < 3; ++i) acc[i] = -(k_MS * r_MS[i] + k_EM * r_EM[i]);
}

// Eq. (23). r_MS, r_EM on the same basis (MCNR, i.e. r_EM from Eq. 26a); acc on that basis.
template <class T>
void third_body_on_spacecraft_moon_phase(const T r_MS[3], const T r_EM[3], double mu_E, T acc[3]) {
  T r_ES[3];
  for (int i = 0; i < 3; ++i) r_ES[i] = r_EM[i] + r_MS[i];
  const T k_ES = mu_E * detail::inv_norm3(r_ES);
  const T k_EM = mu_E * detail::inv_norm3(r_EM);
  for (int i = 0; i < 3; ++i) acc[i] = -(k_ES * r_ES[i] - k_EM * r_EM[i]);
}

// The same accelerations resolved along (radial, transverse, normal) directly, from the moon's
// position on the spacecraft's equinoctial frame, e = R^T r_EM (Eq. 25; in MCNR for the moon
// phase), and k = mu / |r_EM|^3: on the local frame the spacecraft is at (r, 0, 0), so the
// third-body terms need e rotated by L and one distance, not the inertial position (Eq. 24) and
// the rotation back (Eqs. 29, 30). Equal to to_local(third_body_on_spacecraft_*_phase(...)).
// Earth phase, Eq. (22): r_MS = r_ES - r_EM.
template <class T>
void third_body_local_earth_phase(const T& r, const T& cosL, const T& sinL, const T e[3], const T& rm2,
                                  const T& k_EM, double mu_M, T acc[3]) {
  using std::sqrt;
  const T m0 = cosL * e[0] + sinL * e[1];  // r_EM on the local frame
  const T m1 = cosL * e[1] - sinL * e[0];
  const T d0 = r - m0;  // r_MS on the local frame: (d0, -m1, -e[2])
  const T d2 = r * (d0 - m0) + rm2;
  const T k_MS = mu_M / (d2 * sqrt(d2));
  const T k_diff = k_MS - k_EM;
  acc[0] = -(k_MS * d0 + k_EM * m0);
  acc[1] = k_diff * m1;
  acc[2] = k_diff * e[2];
}

// Moon phase, Eq. (23): r_ES = r_EM + r_MS; k = mu_E / |r_EM|^3.
template <class T>
void third_body_local_moon_phase(const T& r, const T& cosL, const T& sinL, const T e[3], const T& rm2,
                                 const T& k_EM, double mu_E, T acc[3]) {
  using std::sqrt;
  const T m0 = cosL * e[0] + sinL * e[1];
  const T m1 = cosL * e[1] - sinL * e[0];
  const T s0 = r + m0;  // r_ES on the local frame: (s0, m1, e[2])
  const T d2 = r * (s0 + m0) + rm2;
  const T k_ES = mu_E / (d2 * sqrt(d2));
  const T k_diff = k_EM - k_ES;
  acc[0] = k_EM * m0 - k_ES * s0;
  acc[1] = k_diff * m1;
  acc[2] = k_diff * e[2];
}

// ---------------------------------------------------------------------------------------------
// Classical <-> equinoctial <-> Cartesian (double; for tests and problem set-up).
// ---------------------------------------------------------------------------------------------
struct Classical {
  double a, e, i, raan, argp, M;  // angles in rad
};

namespace detail {
inline double wrap_2pi(double x) {
  constexpr double two_pi = 2.0 * std::numbers::pi;
  double y = std::fmod(x, two_pi);
  if (y < 0.0) y += two_pi;
  return y;
}
}  // namespace detail

// Eqs. (1)-(4), l = varpi + M. Not defined for i = 180 deg.
inline std::array<double, 6> equinoctial_from_classical(const Classical& c) {
  const double varpi = c.raan + c.argp;
  const double ti = std::tan(0.5 * c.i);
  return {c.a,
          varpi + c.M,
          c.e * std::sin(varpi),
          c.e * std::cos(varpi),
          ti * std::sin(c.raan),
          ti * std::cos(c.raan)};
}

// Eqs. (8)-(11), omega = varpi - Omega, M = l - varpi. Angles wrapped to [0, 2 pi); for e = 0 the
// argument of perigee (and for i = 0 the node) is undefined and set from atan2(0, 0) = 0.
inline Classical classical_from_equinoctial(const double* x) {
  Classical c;
  c.a = x[0];
  c.e = std::hypot(x[2], x[3]);
  c.i = 2.0 * std::atan(std::hypot(x[4], x[5]));
  const double varpi = std::atan2(x[2], x[3]);
  c.raan = detail::wrap_2pi(std::atan2(x[4], x[5]));
  c.argp = detail::wrap_2pi(varpi - c.raan);
  c.M = detail::wrap_2pi(x[1] - varpi);
  return c;
}

// Position/velocity -> direct equinoctial elements (retrograde factor +1). The unit angular
// momentum is w = (2 Q1, -2 Q2, 1 - Q1^2 - Q2^2)/(1 + Q1^2 + Q2^2), hence Q1 = w_x/(1 + w_z),
// Q2 = -w_y/(1 + w_z); (f, g) are the first two columns of R; P2 = e.f, P1 = e.g with e the
// eccentricity vector; K from the in-plane coordinates (Broucke & Cefola); l from Eq. (5).
// Returns l in [-pi - e, pi + e]. Requires an ellipse not at i = 180 deg.
inline std::array<double, 6> equinoctial_from_cartesian(const double r[3], const double v[3], double mu) {
  const double hv[3] = {r[1] * v[2] - r[2] * v[1], r[2] * v[0] - r[0] * v[2], r[0] * v[1] - r[1] * v[0]};
  const double hn = std::sqrt(hv[0] * hv[0] + hv[1] * hv[1] + hv[2] * hv[2]);
  const double w[3] = {hv[0] / hn, hv[1] / hn, hv[2] / hn};
  const double Q1 = w[0] / (1.0 + w[2]);
  const double Q2 = -w[1] / (1.0 + w[2]);
  double R[9];
  rotation_R(Q1, Q2, R);
  const double f[3] = {R[0], R[3], R[6]};
  const double g[3] = {R[1], R[4], R[7]};
  const double rn = std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
  const double v2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
  const double a = 1.0 / (2.0 / rn - v2 / mu);
  // eccentricity vector e = v x h / mu - r / |r|
  const double ev[3] = {(v[1] * hv[2] - v[2] * hv[1]) / mu - r[0] / rn,
                        (v[2] * hv[0] - v[0] * hv[2]) / mu - r[1] / rn,
                        (v[0] * hv[1] - v[1] * hv[0]) / mu - r[2] / rn};
  const double P2 = ev[0] * f[0] + ev[1] * f[1] + ev[2] * f[2];
  const double P1 = ev[0] * g[0] + ev[1] * g[1] + ev[2] * g[2];
  const double X = r[0] * f[0] + r[1] * f[1] + r[2] * f[2];
  const double Y = r[0] * g[0] + r[1] * g[1] + r[2] * g[2];
  const double s = std::sqrt(1.0 - P1 * P1 - P2 * P2);
  const double beta = 1.0 / (1.0 + s);
  const double cK = P2 + ((1.0 - P2 * P2 * beta) * X - P1 * P2 * beta * Y) / (a * s);
  const double sK = P1 + ((1.0 - P1 * P1 * beta) * Y - P1 * P2 * beta * X) / (a * s);
  const double K = std::atan2(sK, cK);
  const double l = K + P1 * std::cos(K) - P2 * std::sin(K);
  return {a, l, P1, P2, Q1, Q2};
}

}  // namespace lobatto::lunar
