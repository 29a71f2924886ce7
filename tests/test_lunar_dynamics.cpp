// The lunar transfer's equations of motion in their two forms, point by point: the plain functors
// of problems/lunar_transfer/lunar_dynamics.h (the paper's equations, one step each) against the
// narrowed ones of lunar_dynamics_narrowed.h (the registered problem's, differentiated on input
// subsets), in values, first and second derivatives, through the framework's own automatic
// differentiation (make_autodiff, as Phase and Problem::link build their functions).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "framework/smooth_function.h"
#include "problems/lunar_transfer/lunar_dynamics.h"
#include "problems/lunar_transfer/lunar_dynamics_narrowed.h"
#include "problems/lunar_transfer/lunar_model.h"

using namespace lobatto;
using namespace lobatto::lunar;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr int kPoints = 50;

// The model as make_lunar_transfer sets it up (case A's settings).
std::shared_ptr<const Model> model(ControlKind control, bool third_body) {
  auto m = std::make_shared<Model>();
  m->moon.inclination = 25.0 * kPi / 180.0;
  m->moon.mu_moon = kMuMoonInEarthUnits;
  m->moon.set_mean_motion(MoonMeanMotion::paper);
  moon_plane_matrix(m->moon, m->S);
  m->third_body = third_body;
  m->exhaust_earth = kG0 * 5000 / kVelEarth;
  m->exhaust_moon = kG0 * 5000 / kVelMoon;
  m->control = control;
  return m;
}

int num_controls(ControlKind k) { return k == ControlKind::angles ? 2 : 3; }

// z = (x, u, t) -> dx, the way Phase wraps dynamics.
template <class Dynamics>
SmoothFunctionPtr dynamics_function(Dynamics d, int nu) {
  auto f = [d, nu](const auto* z, auto* out) { d(z, z + 7, z[7 + nu], out); };
  return make_autodiff(f, 7 + nu + 1, 7);
}

// z = (x_departure, t_departure, x_arrival, t_arrival) -> the 8 link residuals, as Problem::link.
template <class Link>
SmoothFunctionPtr link_function(Link l) {
  auto f = [l](const auto* z, auto* out) { l(z, z[7], z + 8, z[15], z + 16, out); };
  return make_autodiff(f, 16, 8);
}

// The worst disagreement of two functions at z, each as a fraction of its tolerance's scale:
// each value relative to the larger of itself and its sensitivity to its inputs' rounding,
// max_j |df/dz_j z_j| (a small rate formed from large terms, or a sine of a mean longitude of
// hundreds of radians, cannot agree more closely than that), each Jacobian row relative to its
// largest entry, each output's Hessian relative to its largest entry.
struct Disagreement {
  double value = 0, jacobian = 0, hessian = 0;
};
Disagreement compare(const SmoothFunction& plain, const SmoothFunction& narrowed,
                     const std::vector<double>& z) {
  const int n = plain.inputs(), m = plain.outputs();
  std::vector<double> vp(m), vn(m), jp(m * n), jn(m * n), jp2(m * n), jn2(m * n), hp(m * n * n),
      hn(m * n * n);
  plain.jacobian(z.data(), vp.data(), jp.data());
  narrowed.jacobian(z.data(), vn.data(), jn.data());
  plain.hessians(z.data(), vp.data(), jp2.data(), hp.data());
  narrowed.hessians(z.data(), vn.data(), jn2.data(), hn.data());
  plain.value(z.data(), vp.data());
  narrowed.value(z.data(), vn.data());
  Disagreement d;
  for (int k = 0; k < m; ++k) {
    double sensitivity = 0;
    for (int a = 0; a < n; ++a) sensitivity = std::max(sensitivity, std::abs(jp[k * n + a] * z[a]));
    d.value = std::max(d.value, std::abs(vp[k] - vn[k]) / std::max(std::abs(vp[k]), sensitivity));
    double jmax = 0, jdiff = 0;
    for (int a = 0; a < n; ++a) {
      const int i = k * n + a;
      jmax = std::max(jmax, std::abs(jp[i]));
      // Both derivative paths: first-order jets (jacobian) and second-order ones (hessians).
      jdiff = std::max({jdiff, std::abs(jp[i] - jn[i]), std::abs(jp2[i] - jn2[i]), std::abs(jp[i] - jp2[i])});
    }
    if (jmax > 0) d.jacobian = std::max(d.jacobian, jdiff / jmax);
    double hmax = 0, hdiff = 0;
    for (int i = k * n * n; i < (k + 1) * n * n; ++i) {
      hmax = std::max(hmax, std::abs(hp[i]));
      hdiff = std::max(hdiff, std::abs(hp[i] - hn[i]));
    }
    if (hmax > 0) d.hessian = std::max(d.hessian, hdiff / hmax);
  }
  return d;
}

// A physically sensible random point: a in [a_lo, a_hi] (the phase's units), |P| < 0.5,
// |Q| < 1, Gamma in 1e-4..1e-3 (log-uniform), angles in [-pi, pi] or a unit vector (scaled by
// 0.9..1.1: the dynamics are evaluated off the unit sphere too), t over a month.
std::vector<double> random_point(std::mt19937& rng, double a_lo, double a_hi, ControlKind k, double days) {
  std::uniform_real_distribution<double> u01(0.0, 1.0), angle(-kPi, kPi);
  std::normal_distribution<double> normal;
  const double e = 0.5 * u01(rng), w = angle(rng), q = u01(rng), node = angle(rng);
  std::vector<double> z = {a_lo + (a_hi - a_lo) * u01(rng),
                           100.0 * angle(rng),  // the mean longitude, many revolutions
                           e * std::sin(w),
                           e * std::cos(w),
                           q * std::sin(node),
                           q * std::cos(node),
                           1e-4 * std::pow(10.0, u01(rng))};
  if (k == ControlKind::angles) {
    z.push_back(angle(rng));
    z.push_back(angle(rng));
  } else {
    double v[3] = {normal(rng), normal(rng), normal(rng)};
    const double scale = (0.9 + 0.2 * u01(rng)) / std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    for (double c : v) z.push_back(c * scale);
  }
  z.push_back(days * u01(rng));
  return z;
}

// The spacecraft's distance from the third body at z (departure: from the moon, in R_E; arrival:
// from the Earth, in R_M), to keep random points off a collision.
double third_body_distance(const Model& m, const std::vector<double>& z, bool departure, int nu) {
  double r[3], v[3], rm[3];
  position_velocity(z.data(), 1.0, r, v);
  const double t = z[7 + nu];
  if (departure) {
    moon_position(m.moon, m.S, t, rm);
    return std::hypot(r[0] - rm[0], r[1] - rm[1], r[2] - rm[2]);
  }
  moon_position_mcnr(m.moon, t * (kTuMoon / kTuEarth), rm);
  for (double& c : rm) c *= kLuEarth / kLuMoon;
  return std::hypot(r[0] + rm[0], r[1] + rm[1], r[2] + rm[2]);
}

struct Case {
  bool departure;
  ControlKind control;
  bool third_body;
  std::string name() const {
    return std::string(departure ? "departure" : "arrival") +
           (control == ControlKind::angles ? ", angles" : ", unit vector") +
           (third_body ? ", third body" : ", two-body");
  }
};

// The plain and narrowed functions of one case.
std::pair<SmoothFunctionPtr, SmoothFunctionPtr> functions(const Case& c, std::shared_ptr<const Model> m) {
  const int nu = num_controls(c.control);
  if (c.departure)
    return {dynamics_function(EarthDepartureDynamics{m}, nu),
            dynamics_function(narrowed::EarthDepartureDynamics{m}, nu)};
  return {dynamics_function(LunarArrivalDynamics{m}, nu),
          dynamics_function(narrowed::LunarArrivalDynamics{m}, nu)};
}

// The random points of a case (the same for a given case and seed).
std::vector<std::vector<double>> points(const Case& c, const Model& m, unsigned seed) {
  std::mt19937 rng(seed);
  const int nu = num_controls(c.control);
  std::vector<std::vector<double>> out;
  while (static_cast<int>(out.size()) < kPoints) {
    auto z = c.departure ? random_point(rng, 1.1, 60.0, c.control, 30 * kDay / kTuEarth)
                         : random_point(rng, 1.5, 25.0, c.control, 30 * kDay / kTuMoon);
    // Keep 1 R_E from the moon, 10 R_M (4.5 R_E) from the Earth.
    if (third_body_distance(m, z, c.departure, nu) < (c.departure ? 1.0 : 10.0)) continue;
    out.push_back(std::move(z));
  }
  return out;
}

void expect_agreement(const Case& c) {
  const auto m = model(c.control, c.third_body);
  const auto [plain, fast] = functions(c, m);
  int checked = 0;
  for (const auto& z :
       points(c, *m, 20261220u + 4 * c.departure + 2 * c.third_body + (c.control == ControlKind::angles))) {
    const Disagreement d = compare(*plain, *fast, z);
    EXPECT_LE(d.value, 1e-12) << c.name() << ", a = " << z[0];
    EXPECT_LE(d.jacobian, 1e-10) << c.name() << ", a = " << z[0];
    EXPECT_LE(d.hessian, 1e-8) << c.name() << ", a = " << z[0];
    ++checked;
  }
  EXPECT_EQ(checked, kPoints);
}

const Case kCases[] = {{true, ControlKind::angles, true},       {true, ControlKind::angles, false},
                       {true, ControlKind::unit_vector, true},  {true, ControlKind::unit_vector, false},
                       {false, ControlKind::angles, true},      {false, ControlKind::angles, false},
                       {false, ControlKind::unit_vector, true}, {false, ControlKind::unit_vector, false}};

TEST(LunarDynamics, EarthDeparturePlainMatchesNarrowed) {
  for (const Case& c : kCases)
    if (c.departure) expect_agreement(c);
}

TEST(LunarDynamics, LunarArrivalPlainMatchesNarrowed) {
  for (const Case& c : kCases)
    if (!c.departure) expect_agreement(c);
}

// The phase link: plain against narrowed at random pairs of states and times.
TEST(LunarDynamics, PhaseContinuityPlainMatchesNarrowed) {
  const auto m = model(ControlKind::angles, true);
  const auto plain = link_function(PhaseContinuity{m});
  const auto fast = link_function(narrowed::PhaseContinuity{m});
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  for (int i = 0; i < kPoints; ++i) {
    auto xe = random_point(rng, 1.1, 60.0, ControlKind::angles, 30 * kDay / kTuEarth);
    auto xm = random_point(rng, 1.5, 25.0, ControlKind::angles, 30 * kDay / kTuMoon);
    std::vector<double> z(xe.begin(), xe.begin() + 7);
    z.push_back(xe.back());
    z.insert(z.end(), xm.begin(), xm.begin() + 7);
    z.push_back(xm.back());
    const Disagreement d = compare(*plain, *fast, z);
    EXPECT_LE(d.value, 1e-12) << i;
    EXPECT_LE(d.jacobian, 1e-10) << i;
    EXPECT_LE(d.hessian, 1e-8) << i;
  }
}

// The comparison can fail: the plain dynamics with the third body's sign flipped (the rates are
// affine in the perturbing acceleration, so 2 f(two-body) - f(three-body) is exactly that) differ
// from the narrowed ones at every point, in values and first derivatives.
TEST(LunarDynamics, ComparisonCatchesAThirdBodySignFlip) {
  for (const Case& c : kCases) {
    if (!c.third_body) continue;
    const auto m = model(c.control, true);
    auto two_body = std::make_shared<Model>(*m);
    two_body->third_body = false;
    const int nu = num_controls(c.control);
    const auto flipped = [&]() -> SmoothFunctionPtr {
      auto f = [c, m, two_body, nu](const auto* z, auto* out) {
        using T = std::remove_cv_t<std::remove_pointer_t<decltype(z)>>;
        T with[7], without[7];
        if (c.departure) {
          EarthDepartureDynamics{m}(z, z + 7, z[7 + nu], with);
          EarthDepartureDynamics{two_body}(z, z + 7, z[7 + nu], without);
        } else {
          LunarArrivalDynamics{m}(z, z + 7, z[7 + nu], with);
          LunarArrivalDynamics{two_body}(z, z + 7, z[7 + nu], without);
        }
        for (int i = 0; i < 7; ++i) out[i] = 2.0 * without[i] - with[i];
      };
      return make_autodiff(f, 7 + nu + 1, 7);
    }();
    const auto fast = functions(c, m).second;
    for (const auto& z : points(c, *m, 7u)) {
      const Disagreement d = compare(*flipped, *fast, z);
      EXPECT_GT(d.value, 1e-9) << c.name() << ", a = " << z[0];
      EXPECT_GT(d.jacobian, 1e-9) << c.name() << ", a = " << z[0];
    }
  }
}

}  // namespace
