// SecondOrderJet against the nested ceres::Jet<Jet<double, N>, N> it replaced for Hessians: the
// same value, gradient and Hessian for every elementary function and operator, for the lunar
// dynamics through SmoothFunction::hessians, and against finite differences of the gradient.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <functional>
#include <vector>

#include "framework/autodiff.h"
#include "framework/smooth_function.h"
#include "framework/solve.h"
#include "problems/lunar_transfer/lunar_model.h"

namespace lobatto {
namespace {

constexpr int N = 3;
using S = SecondOrderJet<N>;
using J1 = Jet1<N>;
using J2 = Jet2<N>;

S s_input(double x, int k) { return S::variable(x, k); }
J2 j2_input(double x, int k) {
  J2 r;
  r.a = J1(x, k);
  r.v.setConstant(J1(0.0));
  r.v[k] = J1(1.0);
  return r;
}

// f written once for both types.
struct Case {
  const char* name;
  std::array<double, N> at;
  std::function<S(const S*)> s;
  std::function<J2(const J2*)> j2;
};

#define LOBATTO_CASE(name, a, b, c, expr) \
  Case {                                  \
    name, {a, b, c},                      \
        [](const S* z) {                  \
          using namespace std;            \
          return expr;                    \
        },                                \
        [](const J2* z) {                 \
          using namespace std;            \
          return expr;                    \
        }                                 \
  }

std::vector<Case> cases() {
  // Each expression uses all three inputs so that every mixed second derivative is exercised.
  return {
      LOBATTO_CASE("sum", 0.3, -1.2, 2.0, z[0] + z[1] - z[2] + 2.0 - (1.5 - z[0])),
      LOBATTO_CASE("product", 0.3, -1.2, 2.0, z[0] * z[1] * z[2] * 3.0),
      LOBATTO_CASE("quotient", 0.3, -1.2, 2.0, z[0] / (z[1] * z[2]) + 2.0 / z[2] - z[1] / 4.0),
      LOBATTO_CASE("sqrt", 0.3, 1.2, 2.0, sqrt(z[0] * z[1] + z[2])),
      LOBATTO_CASE("sin cos", 0.3, -1.2, 2.0, sin(z[0] * z[1]) * cos(z[2] - z[0])),
      LOBATTO_CASE("tan", 0.3, -0.2, 0.5, tan(z[0] + z[1] * z[2])),
      LOBATTO_CASE("asin acos", 0.3, -0.2, 0.5, asin(z[0] * z[2]) + acos(z[1] * z[2])),
      LOBATTO_CASE("atan", 0.3, -1.2, 2.0, atan(z[0] * z[1] + z[2])),
      LOBATTO_CASE("atan2", 0.3, -1.2, 2.0, atan2(z[0] + z[2], z[1] * z[2])),
      LOBATTO_CASE("exp log", 0.3, 1.2, 2.0, exp(z[0] * z[1]) * log(z[2] + z[0])),
      LOBATTO_CASE("log10", 0.3, 1.2, 2.0, log10(z[0] * z[1] + z[2])),
      LOBATTO_CASE("fmax fmin", 0.3, 1.2, 2.0, fmax(z[0] * z[2], z[1]) * fmin(z[1] * z[2], z[0])),
      LOBATTO_CASE("pow", 0.3, 1.2, 2.0, pow(z[1] * z[2], 2.5) + pow(z[2], z[0] * z[1])),
      LOBATTO_CASE("hyperbolic", 0.3, -1.2, 0.7, sinh(z[0] * z[1]) + cosh(z[2]) * tanh(z[1])),
      LOBATTO_CASE("compound", 0.3, -1.2, 2.0,
                   [&] {
                     auto r = z[0];
                     r *= z[1];
                     r += z[2];
                     r /= z[0];
                     r -= 2.0;
                     r *= 3.0;
                     return -r;
                   }()),
  };
}
#undef LOBATTO_CASE

TEST(SecondOrderJet, EveryOperationMatchesTheNestedJet) {
  for (const Case& c : cases()) {
    S zs[N];
    J2 zj[N];
    for (int k = 0; k < N; ++k) {
      zs[k] = s_input(c.at[k], k);
      zj[k] = j2_input(c.at[k], k);
    }
    const S r = c.s(zs);
    const J2 q = c.j2(zj);
    const double tol = 1e-13 * std::max(1.0, std::abs(q.a.a));
    EXPECT_NEAR(r.a, q.a.a, tol) << c.name;
    for (int i = 0; i < N; ++i) {
      EXPECT_NEAR(r.v[i], q.v[i].a, 1e-12 * std::max(1.0, std::abs(q.v[i].a))) << c.name << " d" << i;
      for (int j = 0; j <= i; ++j)
        EXPECT_NEAR(r.h[S::packed(i, j)], q.v[i].v[j], 1e-11 * std::max(1.0, std::abs(q.v[i].v[j])))
            << c.name << " d2/d" << i << "d" << j;
    }
  }
}

TEST(SecondOrderJet, AbsAndComparisonsFollowTheValue) {
  const S x = s_input(-2.0, 0) * s_input(1.5, 1);
  const S y = abs(x);
  EXPECT_DOUBLE_EQ(y.a, 3.0);
  EXPECT_DOUBLE_EQ(y.v[0], -1.5);
  EXPECT_DOUBLE_EQ(y.v[1], 2.0);
  EXPECT_DOUBLE_EQ(y.h[S::packed(1, 0)], -1.0);
  EXPECT_TRUE(x < 0.0);
  EXPECT_TRUE(x < y);
  EXPECT_FALSE(x >= y);
  EXPECT_TRUE(isfinite(x));
  EXPECT_TRUE(isnan(sqrt(x)));
  EXPECT_DOUBLE_EQ(value_of(x), -3.0);
  EXPECT_DOUBLE_EQ(constant<S>(4.0).a, 4.0);
  EXPECT_DOUBLE_EQ(constant<S>(4.0).v[0], 0.0);
}

// The lunar arrival dynamics (Gauss equations, Kepler solve, moon ephemeris, third body): every
// output's Hessian from SmoothFunction::hessians against the nested Jet and against central
// differences of the exact Jacobian.
TEST(SecondOrderJet, LunarDynamicsHessiansMatchTheNestedJetAndFiniteDifferences) {
  const lunar::MoonOrbit moon;
  auto f = [moon](const auto* z, auto* out) {
    using T = std::remove_cv_t<std::remove_pointer_t<decltype(z)>>;
    using std::cos;
    using std::sin;
    lunar::Geometry<T> g = lunar::geometry(z, 1.0);
    T rs[3], vs[3], rm[3], vm[3], acc[3], local[3];
    lunar::position_velocity(g, z, 1.0, rs, vs);
    lunar::moon_state(moon, z[9], rm, vm);
    lunar::third_body_on_spacecraft_earth_phase(rs, rm, moon.mu_moon, acc);
    lunar::to_local(g, z, acc, local);
    const T thrust = z[6] / (1.0 - 0.01 * z[9]);
    T dx[6];
    lunar::gauss_rates(g, z, 1.0, local[0] + thrust * sin(z[7]), local[1] + thrust * cos(z[7]) * cos(z[8]),
                       local[2] + thrust * sin(z[8]), dx);
    for (int k = 0; k < 6; ++k) out[k] = dx[k];
    out[6] = z[6] * z[6] / 3.0;
  };
  const int n = 10, m = 7;
  const auto fn = make_autodiff(f, n, m);
  const std::vector<double> z = {8.0, 2.3, 0.05, -0.1, 0.02, 0.25, 1e-4, 0.4, -0.3, 12.0};
  std::vector<double> out(m), J(m * n), H(m * n * n);
  fn->hessians(z.data(), out.data(), J.data(), H.data());

  using NJ1 = Jet1<10>;
  using NJ2 = Jet2<10>;
  std::vector<NJ2> zj(n), oj(m);
  for (int a = 0; a < n; ++a) {
    zj[a].a = NJ1(z[a], a);
    zj[a].v.setConstant(NJ1(0.0));
    zj[a].v[a] = NJ1(1.0);
  }
  f(zj.data(), oj.data());
  for (int k = 0; k < m; ++k) {
    EXPECT_NEAR(out[k], oj[k].a.a, 1e-15 * std::max(1.0, std::abs(out[k])));
    for (int a = 0; a < n; ++a) {
      EXPECT_NEAR(J[k * n + a], oj[k].v[a].a, 1e-12 * std::max(1.0, std::abs(J[k * n + a])));
      for (int b = 0; b < n; ++b) {
        const double h = H[(k * n + a) * n + b], ref = oj[k].v[a].v[b];
        EXPECT_NEAR(h, ref, 1e-10 * std::max(1.0, std::abs(ref))) << k << " " << a << " " << b;
      }
    }
  }

  // d J / dz_b by central differences, relative step 1e-6
  for (int b = 0; b < n; ++b) {
    const double step = 1e-6 * std::max(1.0, std::abs(z[b]));
    auto zp = z, zm = z;
    zp[b] += step;
    zm[b] -= step;
    std::vector<double> op(m), Jp(m * n), om(m), Jm(m * n);
    fn->jacobian(zp.data(), op.data(), Jp.data());
    fn->jacobian(zm.data(), om.data(), Jm.data());
    for (int k = 0; k < m; ++k)
      for (int a = 0; a < n; ++a) {
        const double fd = (Jp[k * n + a] - Jm[k * n + a]) / (2.0 * step);
        const double h = H[(k * n + a) * n + b];
        EXPECT_NEAR(h, fd, 1e-5 * std::max(1.0, std::abs(fd))) << k << " " << a << " " << b;
      }
  }
}

// hessians_packed is hessians' lower triangle, for AutoDiffFunction's own packing (the registered
// lunar dynamics, whose narrowed parts write into the same triangle) and for the default one a
// SmoothFunction without it inherits.
TEST(SecondOrderJet, PackedHessiansAreTheLowerTriangles) {
  struct OnlyFull final : SmoothFunction {
    SmoothFunctionPtr inner;
    explicit OnlyFull(SmoothFunctionPtr f) : SmoothFunction(f->inputs(), f->outputs()), inner(std::move(f)) {}
    void value(const double* z, double* out) const override { inner->value(z, out); }
    void jacobian(const double* z, double* out, double* J) const override { inner->jacobian(z, out, J); }
    void hessians(const double* z, double* out, double* J, double* H) const override {
      inner->hessians(z, out, J, H);
    }
  };
  SolveRequest req;
  req.problem = "lunar-transfer";
  req.case_name = "A";
  const Problem pr = build_problem(req);
  const std::vector<double> z = {8.0, 2.3, 0.05, -0.1, 0.02, 0.25, 1e-4, 0.4, -0.3, 12.0};
  for (int ip = 0; ip < pr.num_phases(); ++ip) {
    const SmoothFunctionPtr fn = pr.phase(ip).dynamics(0);
    const OnlyFull by_default(fn);
    const int n = fn->inputs(), m = fn->outputs(), np = fn->packed_size();
    ASSERT_EQ(n, static_cast<int>(z.size()));
    std::vector<double> out(m), J(m * n), H(m * n * n), outp(m), Jp(m * n), Hp(m * np), Hd(m * np);
    fn->hessians(z.data(), out.data(), J.data(), H.data());
    fn->hessians_packed(z.data(), outp.data(), Jp.data(), Hp.data());
    by_default.hessians_packed(z.data(), outp.data(), Jp.data(), Hd.data());
    EXPECT_EQ(outp, out);
    EXPECT_EQ(Jp, J);
    int nonzero = 0;
    for (int k = 0; k < m; ++k)
      for (int a = 0; a < n; ++a)
        for (int b = 0; b <= a; ++b) {
          const double h = H[(k * n + a) * n + b];
          EXPECT_EQ(Hp[k * np + SmoothFunction::packed(a, b)], h) << k << " " << a << " " << b;
          EXPECT_EQ(Hd[k * np + SmoothFunction::packed(a, b)], h) << k << " " << a << " " << b;
          EXPECT_EQ(H[(k * n + b) * n + a], h);
          nonzero += h != 0.0;
        }
    EXPECT_GT(nonzero, m * n);
  }
}

}  // namespace
}  // namespace lobatto
