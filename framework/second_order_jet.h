// Forward-mode second derivatives: a number carrying its value, its gradient and its Hessian with
// respect to N inputs, the Hessian stored once (packed lower triangle), not twice.
//
// It computes what the nested ceres::Jet<ceres::Jet<double, N>, N> computes, which it replaced in
// SmoothFunction::hessians: the nested Jet carries (N + 1)^2 numbers (121 for the lunar problem's
// ten inputs) and forms every second derivative twice through nested temporaries, this one carries
// 1 + N + N (N + 1) / 2 (66) and each operation is one pass of plain loops the compiler vectorises.
// bench/ reports the Hessian cost per segment; tests/test_second_order_jet.cpp checks every
// operation against the nested Jet.
//
// The operations are forced inline: at -O3 GCC calls them out of line (they are loops over 36 to
// 66 numbers), and every call then returns its result through memory; inlined, a chain of them
// keeps its temporaries in registers (the lunar dynamics' second derivatives 7% faster).
#pragma once

#include <array>
#include <cmath>
#include <numbers>
#include <type_traits>

namespace lobatto {

template <int N>
struct SecondOrderJet {
  static constexpr int kPacked = N * (N + 1) / 2;
  // d2/dz_i dz_j (j <= i) is h[packed(i, j)].
  static constexpr int packed(int i, int j) { return i * (i + 1) / 2 + j; }

  double a;
  double v[N];
  double h[kPacked];

  SecondOrderJet() : a(0.0), v{}, h{} {}
  explicit SecondOrderJet(double value) : a(value), v{}, h{} {}
  // The input number k: value x, gradient e_k, Hessian zero.
  static SecondOrderJet variable(double x, int k) {
    SecondOrderJet r(x);
    r.v[k] = 1.0;
    return r;
  }

  SecondOrderJet& operator+=(const SecondOrderJet& y) { return *this = *this + y; }
  SecondOrderJet& operator-=(const SecondOrderJet& y) { return *this = *this - y; }
  SecondOrderJet& operator*=(const SecondOrderJet& y) { return *this = *this * y; }
  SecondOrderJet& operator/=(const SecondOrderJet& y) { return *this = *this / y; }
  SecondOrderJet& operator+=(double c) {
    a += c;
    return *this;
  }
  SecondOrderJet& operator-=(double c) {
    a -= c;
    return *this;
  }
  SecondOrderJet& operator*=(double c) { return *this = *this * c; }
  SecondOrderJet& operator/=(double c) { return *this = *this / c; }

  [[gnu::always_inline]] friend SecondOrderJet operator+(const SecondOrderJet& x) { return x; }
  [[gnu::always_inline]] friend SecondOrderJet operator-(const SecondOrderJet& x) { return x * -1.0; }

  [[gnu::always_inline]] friend SecondOrderJet operator+(const SecondOrderJet& x, const SecondOrderJet& y) {
    SecondOrderJet r(x.a + y.a, kNoInit);
    for (int i = 0; i < N; ++i) r.v[i] = x.v[i] + y.v[i];
    for (int k = 0; k < kPacked; ++k) r.h[k] = x.h[k] + y.h[k];
    return r;
  }
  [[gnu::always_inline]] friend SecondOrderJet operator-(const SecondOrderJet& x, const SecondOrderJet& y) {
    SecondOrderJet r(x.a - y.a, kNoInit);
    for (int i = 0; i < N; ++i) r.v[i] = x.v[i] - y.v[i];
    for (int k = 0; k < kPacked; ++k) r.h[k] = x.h[k] - y.h[k];
    return r;
  }
  // (x y)'' = x y'' + y x'' + x' y'^T + y' x'^T
  [[gnu::always_inline]] friend SecondOrderJet operator*(const SecondOrderJet& x, const SecondOrderJet& y) {
    SecondOrderJet r(x.a * y.a, kNoInit);
    for (int i = 0; i < N; ++i) r.v[i] = x.a * y.v[i] + y.a * x.v[i];
    for (int k = 0; k < kPacked; ++k) r.h[k] = x.a * y.h[k] + y.a * x.h[k];
    r.add_symmetric_outer(x.v, y.v, 1.0);
    return r;
  }
  // q = x / y from x = q y: q' = (x' - q y') / y, q'' = (x'' - q y'' - q' y'^T - y' q'^T) / y
  [[gnu::always_inline]] friend SecondOrderJet operator/(const SecondOrderJet& x, const SecondOrderJet& y) {
    const double inv = 1.0 / y.a;
    SecondOrderJet r(x.a * inv, kNoInit);
    for (int i = 0; i < N; ++i) r.v[i] = (x.v[i] - r.a * y.v[i]) * inv;
    for (int k = 0; k < kPacked; ++k) r.h[k] = (x.h[k] - r.a * y.h[k]) * inv;
    r.add_symmetric_outer(r.v, y.v, -inv);
    return r;
  }

  [[gnu::always_inline]] friend SecondOrderJet operator+(const SecondOrderJet& x, double c) {
    SecondOrderJet r = x;
    r.a += c;
    return r;
  }
  [[gnu::always_inline]] friend SecondOrderJet operator+(double c, const SecondOrderJet& x) { return x + c; }
  [[gnu::always_inline]] friend SecondOrderJet operator-(const SecondOrderJet& x, double c) {
    return x + (-c);
  }
  [[gnu::always_inline]] friend SecondOrderJet operator-(double c, const SecondOrderJet& x) {
    return (x * -1.0) + c;
  }
  [[gnu::always_inline]] friend SecondOrderJet operator*(const SecondOrderJet& x, double c) {
    SecondOrderJet r(x.a * c, kNoInit);
    for (int i = 0; i < N; ++i) r.v[i] = x.v[i] * c;
    for (int k = 0; k < kPacked; ++k) r.h[k] = x.h[k] * c;
    return r;
  }
  [[gnu::always_inline]] friend SecondOrderJet operator*(double c, const SecondOrderJet& x) { return x * c; }
  [[gnu::always_inline]] friend SecondOrderJet operator/(const SecondOrderJet& x, double c) {
    SecondOrderJet r = x * (1.0 / c);
    r.a = x.a / c;  // the value exactly as in double arithmetic
    return r;
  }
  [[gnu::always_inline]] friend SecondOrderJet operator/(double c, const SecondOrderJet& x) {
    const double inv = 1.0 / x.a;
    return chain(x, c * inv, -c * inv * inv, 2.0 * c * inv * inv * inv);
  }

  // f(x) with f(x.a) = f0, f'(x.a) = f1, f''(x.a) = f2: (f o x)'' = f1 x'' + f2 x' x'^T
  [[gnu::always_inline]] friend SecondOrderJet chain(const SecondOrderJet& x, double f0, double f1,
                                                     double f2) {
    SecondOrderJet r(f0, kNoInit);
    for (int i = 0; i < N; ++i) r.v[i] = f1 * x.v[i];
    for (int k = 0; k < kPacked; ++k) r.h[k] = f1 * x.h[k];
    r.add_outer(x.v, f2);
    return r;
  }
  // f(x, y) with its partial derivatives at (x.a, y.a).
  [[gnu::always_inline]] friend SecondOrderJet chain(const SecondOrderJet& x, const SecondOrderJet& y,
                                                     double f0, double fx, double fy, double fxx, double fxy,
                                                     double fyy) {
    SecondOrderJet r(f0, kNoInit);
    for (int i = 0; i < N; ++i) r.v[i] = fx * x.v[i] + fy * y.v[i];
    for (int k = 0; k < kPacked; ++k) r.h[k] = fx * x.h[k] + fy * y.h[k];
    r.add_outer(x.v, fxx);
    r.add_symmetric_outer(x.v, y.v, fxy);
    r.add_outer(y.v, fyy);
    return r;
  }

  friend bool operator<(const SecondOrderJet& x, const SecondOrderJet& y) { return x.a < y.a; }
  friend bool operator>(const SecondOrderJet& x, const SecondOrderJet& y) { return x.a > y.a; }
  friend bool operator<=(const SecondOrderJet& x, const SecondOrderJet& y) { return x.a <= y.a; }
  friend bool operator>=(const SecondOrderJet& x, const SecondOrderJet& y) { return x.a >= y.a; }
  friend bool operator==(const SecondOrderJet& x, const SecondOrderJet& y) { return x.a == y.a; }
  friend bool operator!=(const SecondOrderJet& x, const SecondOrderJet& y) { return x.a != y.a; }
  friend bool operator<(const SecondOrderJet& x, double c) { return x.a < c; }
  friend bool operator>(const SecondOrderJet& x, double c) { return x.a > c; }
  friend bool operator<=(const SecondOrderJet& x, double c) { return x.a <= c; }
  friend bool operator>=(const SecondOrderJet& x, double c) { return x.a >= c; }
  friend bool operator==(const SecondOrderJet& x, double c) { return x.a == c; }
  friend bool operator!=(const SecondOrderJet& x, double c) { return x.a != c; }
  friend bool operator==(double c, const SecondOrderJet& x) { return c == x.a; }
  friend bool operator!=(double c, const SecondOrderJet& x) { return c != x.a; }
  friend bool operator<(double c, const SecondOrderJet& x) { return c < x.a; }
  friend bool operator>(double c, const SecondOrderJet& x) { return c > x.a; }
  friend bool operator<=(double c, const SecondOrderJet& x) { return c <= x.a; }
  friend bool operator>=(double c, const SecondOrderJet& x) { return c >= x.a; }

  // The elementary functions, found by argument-dependent lookup after `using std::sin;` etc.
  [[gnu::always_inline]] friend SecondOrderJet sqrt(const SecondOrderJet& x) {
    const double s = std::sqrt(x.a), d = 0.5 / s;
    return chain(x, s, d, -0.5 * d / x.a);
  }
  [[gnu::always_inline]] friend SecondOrderJet cbrt(const SecondOrderJet& x) {
    const double c = std::cbrt(x.a), d = c / (3.0 * x.a);
    return chain(x, c, d, -2.0 * d / (3.0 * x.a));
  }
  [[gnu::always_inline]] friend SecondOrderJet sin(const SecondOrderJet& x) {
    const double s = std::sin(x.a), c = std::cos(x.a);
    return chain(x, s, c, -s);
  }
  [[gnu::always_inline]] friend SecondOrderJet cos(const SecondOrderJet& x) {
    const double s = std::sin(x.a), c = std::cos(x.a);
    return chain(x, c, -s, -c);
  }
  [[gnu::always_inline]] friend SecondOrderJet tan(const SecondOrderJet& x) {
    const double t = std::tan(x.a), d = 1.0 + t * t;
    return chain(x, t, d, 2.0 * t * d);
  }
  [[gnu::always_inline]] friend SecondOrderJet asin(const SecondOrderJet& x) {
    const double w = 1.0 / (1.0 - x.a * x.a), d = std::sqrt(w);
    return chain(x, std::asin(x.a), d, x.a * d * w);
  }
  [[gnu::always_inline]] friend SecondOrderJet acos(const SecondOrderJet& x) {
    const double w = 1.0 / (1.0 - x.a * x.a), d = std::sqrt(w);
    return chain(x, std::acos(x.a), -d, -x.a * d * w);
  }
  [[gnu::always_inline]] friend SecondOrderJet atan(const SecondOrderJet& x) {
    const double d = 1.0 / (1.0 + x.a * x.a);
    return chain(x, std::atan(x.a), d, -2.0 * x.a * d * d);
  }
  [[gnu::always_inline]] friend SecondOrderJet sinh(const SecondOrderJet& x) {
    const double s = std::sinh(x.a), c = std::cosh(x.a);
    return chain(x, s, c, s);
  }
  [[gnu::always_inline]] friend SecondOrderJet cosh(const SecondOrderJet& x) {
    const double s = std::sinh(x.a), c = std::cosh(x.a);
    return chain(x, c, s, c);
  }
  [[gnu::always_inline]] friend SecondOrderJet tanh(const SecondOrderJet& x) {
    const double t = std::tanh(x.a), d = 1.0 - t * t;
    return chain(x, t, d, -2.0 * t * d);
  }
  [[gnu::always_inline]] friend SecondOrderJet exp(const SecondOrderJet& x) {
    const double e = std::exp(x.a);
    return chain(x, e, e, e);
  }
  [[gnu::always_inline]] friend SecondOrderJet log(const SecondOrderJet& x) {
    const double inv = 1.0 / x.a;
    return chain(x, std::log(x.a), inv, -inv * inv);
  }
  [[gnu::always_inline]] friend SecondOrderJet log10(const SecondOrderJet& x) {
    const double inv = 1.0 / (x.a * std::numbers::ln10);
    return chain(x, std::log10(x.a), inv, -inv / x.a);
  }
  [[gnu::always_inline]] friend SecondOrderJet fmax(const SecondOrderJet& x, const SecondOrderJet& y) {
    return x.a < y.a ? y : x;
  }
  [[gnu::always_inline]] friend SecondOrderJet fmin(const SecondOrderJet& x, const SecondOrderJet& y) {
    return y.a < x.a ? y : x;
  }
  [[gnu::always_inline]] friend SecondOrderJet abs(const SecondOrderJet& x) { return x.a < 0.0 ? -x : x; }
  [[gnu::always_inline]] friend SecondOrderJet fabs(const SecondOrderJet& x) { return abs(x); }
  [[gnu::always_inline]] friend SecondOrderJet pow(const SecondOrderJet& x, double p) {
    if (p == 0.0) return SecondOrderJet(1.0);
    const double f = std::pow(x.a, p), f1 = p * std::pow(x.a, p - 1.0);
    return chain(x, f, f1, (p - 1.0) * p * std::pow(x.a, p - 2.0));
  }
  [[gnu::always_inline]] friend SecondOrderJet pow(double c, const SecondOrderJet& y) {
    const double f = std::pow(c, y.a), lc = std::log(c);
    return chain(y, f, f * lc, f * lc * lc);
  }
  [[gnu::always_inline]] friend SecondOrderJet pow(const SecondOrderJet& x, const SecondOrderJet& y) {
    return exp(y * log(x));
  }
  [[gnu::always_inline]] friend SecondOrderJet atan2(const SecondOrderJet& y, const SecondOrderJet& x) {
    // d atan2 = (x dy - y dx) / r2
    const double r2 = x.a * x.a + y.a * y.a, inv = 1.0 / r2, inv2 = inv * inv;
    return chain(y, x, std::atan2(y.a, x.a), x.a * inv, -y.a * inv, -2.0 * x.a * y.a * inv2,
                 (y.a * y.a - x.a * x.a) * inv2, 2.0 * x.a * y.a * inv2);
  }
  [[gnu::always_inline]] friend SecondOrderJet hypot(const SecondOrderJet& x, const SecondOrderJet& y) {
    const double r = std::hypot(x.a, y.a), inv = 1.0 / r, inv3 = inv * inv * inv;
    return chain(x, y, r, x.a * inv, y.a * inv, y.a * y.a * inv3, -x.a * y.a * inv3, x.a * x.a * inv3);
  }
  friend bool isfinite(const SecondOrderJet& x) { return std::isfinite(x.a); }
  friend bool isnan(const SecondOrderJet& x) { return std::isnan(x.a); }

 private:
  // Results of the operations above write every entry, so they skip the zero-fill.
  struct NoInit {};
  static constexpr NoInit kNoInit{};
  SecondOrderJet(double value, NoInit) : a(value) {}

  // h += c (u w^T + w u^T), one row of the triangle at a time.
  void add_symmetric_outer(const double* u, const double* w, double c) {
    double ui[kPacked], wj[kPacked], wi[kPacked], uj[kPacked];
#pragma GCC unroll 64
    for (int k = 0; k < kPacked; ++k)
      ui[k] = u[kRow[k]], wj[k] = w[kCol[k]], wi[k] = w[kRow[k]], uj[k] = u[kCol[k]];
    for (int k = 0; k < kPacked; ++k) h[k] += c * (ui[k] * wj[k] + wi[k] * uj[k]);
  }
  // h += c u u^T
  void add_outer(const double* u, double c) {
    double ui[kPacked], uj[kPacked];
#pragma GCC unroll 64
    for (int k = 0; k < kPacked; ++k) ui[k] = u[kRow[k]], uj[k] = u[kCol[k]];
    for (int k = 0; k < kPacked; ++k) h[k] += c * ui[k] * uj[k];
  }
  static constexpr std::array<int, kPacked> packed_rows(bool row) {
    std::array<int, kPacked> r{};
    for (int i = 0, k = 0; i < N; ++i)
      for (int j = 0; j <= i; ++j, ++k) r[k] = row ? i : j;
    return r;
  }
  static constexpr std::array<int, kPacked> kRow = packed_rows(true), kCol = packed_rows(false);
};

template <int N>
double value_of(const SecondOrderJet<N>& x) {
  return x.a;
}

}  // namespace lobatto
