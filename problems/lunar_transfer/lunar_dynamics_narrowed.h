// The equations of lunar_dynamics.h, narrowed for speed: each part is differentiated on its own
// inputs (framework/input_subset.h), so second derivatives take fewer AD operations. A problem never
// needs this narrowing (any plain templated functor is correct; this is only speed). Checked against
// the plain form point by point: tests/test_lunar_dynamics.cpp.
#pragma once

#include <array>
#include <memory>
#include <type_traits>

#include "framework/input_subset.h"
#include "problems/lunar_transfer/lunar_dynamics.h"
#include "problems/lunar_transfer/lunar_model.h"

namespace lobatto::lunar::narrowed {
// Internal linkage, as when this code was part of lunar_transfer.cpp: the compiler's inlining
// decisions, and so the registered problem's rounding (FMA contraction), stay as they were.
namespace {

// Thrust acceleration Gamma u in (radial, transverse, normal), from w = (Gamma, alpha, beta) or
// w = (Gamma, u_R, u_T, u_N): the thrust terms of Eqs. (18)-(20), on the inputs' subset.
template <class S>
std::array<S, 3> thrust_of_angles(const std::array<S, 3>& w) {
  const S ca = cos(w[1]);
  return {w[0] * (ca * sin(w[2])), w[0] * (ca * cos(w[2])), w[0] * sin(w[1])};
}
template <class S>
std::array<S, 3> thrust_of_unit_vector(const std::array<S, 4>& w) {
  return {w[0] * w[1], w[0] * w[2], w[0] * w[3]};
}

// dx/dt = n e_l + B (a_third + a_thrust) (Eqs. 12-17) and dGamma/dt = Gamma^2 / c: affine in the
// thrust acceleration, which depends on Gamma and the controls alone, while everything else (the
// orbit geometry with its Kepler solve, B, the third body) depends on the orbit and the time
// alone. Each part is differentiated on its own inputs, 7 and 3 (or 4) of the 10.
// `orbit_part` returns the drift n e_l + B a_third, then B (6 x 3, row-major).
template <class T, class OrbitPart>
void equations_of_motion(const Model& m, const T* x, const T* u, const T& t, double exhaust,
                         const OrbitPart& orbit_part, T* dx) {
  // By address, the rates written in place: no copies of the (for second derivatives 66-number) jets.
  const auto orbit_and_time = input_refs(x[0], x[1], x[2], x[3], x[4], x[5], t);
  if (m.control == ControlKind::unit_vector)
    affine_on_input_subsets(
        orbit_and_time, orbit_part, input_refs(x[6], u[0], u[1], u[2]),
        [](const auto& w) { return thrust_of_unit_vector(w); }, dx);
  else
    affine_on_input_subsets(
        orbit_and_time, orbit_part, input_refs(x[6], u[0], u[1]),
        [](const auto& w) { return thrust_of_angles(w); }, dx);
  dx[6] = x[6] * x[6] / exhaust;
}

// The orbit part of the dynamics for either phase: moon(t) is the moon's position at time t (on
// the phase's basis and in its units) and third_body(r, cosL, sinL, e, |r_EM|^2, k_EM, acc) the
// third-body acceleration on the local frame (lunar_model.h, third_body_local_*).
template <class S, class Moon, class ThirdBody>
std::array<S, 6 + 18> orbit_part(const std::array<S, 7>& w, bool with_third_body, const Moon& moon,
                                 const ThirdBody& third_body) {
  // Within it, narrower again: the geometry (with the Kepler solve) and B's in-plane entries
  // depend on (a, l, P1, P2) alone; B's normal column is their product with functions of the
  // other elements; the moon seen from the spacecraft's equinoctial frame depends on (Q1, Q2, t).
  const auto gv = on_input_subset(input_refs(w[0], w[1], w[2], w[3]), [](const auto& v) {
    const auto g = lunar::geometry(v.data(), 1.0);  // one Kepler solve per evaluation
    std::decay_t<decltype(v[0])> B[lunar::kGaussEntries];
    lunar::gauss_matrix_in_plane(g, v.data(), B);
    return std::array{
        g.r,  g.cosL, g.sinL, g.n, g.r_over_h * g.cosL, g.r_over_h * g.sinL, B[0], B[1], B[2], B[3],
        B[5], B[6],   B[8],   B[9]};
  });
  const S &r = gv[0], &cosL = gv[1], &sinL = gv[2];
  S B[lunar::kGaussEntries];
  constexpr int kInPlane[8] = {0, 1, 2, 3, 5, 6, 8, 9};
  for (int e = 0; e < 8; ++e) B[kInPlane[e]] = gv[6 + e];
  lunar::gauss_matrix_normal(gv[4], gv[5], w.data(), B);
  std::array<S, 6 + 18> o;
  const S zero = gv[3] * 0.0;
  for (auto& e : o) e = zero;
  o[1] = gv[3];  // the mean motion
  if (with_third_body) {
    // e = R^T r_EM (Eq. 25), |r_EM|^2 and |r_EM|^-3
    const auto mv = on_input_subset(input_refs(w[4], w[5], w[6]), [&](const auto& v) {
      using V = std::decay_t<decltype(v[0])>;
      V R[9];
      lunar::rotation_R(v[0], v[1], R);
      const auto rm = on_input_subset(input_refs(v[2]), [&](const auto& t) {
        using std::sqrt;
        const auto p = moon(t[0]);
        const auto p2 = p[0] * p[0] + p[1] * p[1] + p[2] * p[2];
        return std::array{p[0], p[1], p[2], p2, 1.0 / (p2 * sqrt(p2))};
      });
      std::array<V, 5> out;
      for (int j = 0; j < 3; ++j) out[j] = R[j] * rm[0] + R[3 + j] * rm[1] + R[6 + j] * rm[2];
      out[3] = rm[3];
      out[4] = rm[4];
      return out;
    });
    S acc[3];
    third_body(r, cosL, sinL, mv.data(), mv[3], mv[4], acc);
    lunar::add_gauss_matrix_times(B, acc[0], acc[1], acc[2], o.data());
  }
  // B's non-zero entries (lunar_model.h) in the dense 6 x 3 matrix.
  constexpr int kAt[lunar::kGaussEntries] = {0, 1, 3, 4, 5, 6, 7, 8, 9, 10, 11, 14, 17};
  for (int e = 0; e < lunar::kGaussEntries; ++e) o[6 + kAt[e]] = B[e];
  return o;
}

// Earth-centred inertial, Earth canonical units, t in Earth TU since lunar perigee.
struct EarthDepartureDynamics {
  std::shared_ptr<const Model> m;
  template <class T>
  void operator()(const T* x, const T* u, const T& t, T* dx) const {
    equations_of_motion(
        *m, x, u, t, m->exhaust_earth,
        [this](const auto& w) {
          return orbit_part(
              w, m->third_body,
              [this](const auto& t) {
                std::array<std::decay_t<decltype(t)>, 3> rm;
                lunar::moon_position(m->moon, m->S, t, rm.data());
                return rm;
              },
              [this](const auto& r, const auto& cL, const auto& sL, const auto* e, const auto& rm2,
                     const auto& inv_rm3, auto* acc) {
                const double mu = m->moon.mu_moon;
                lunar::third_body_local_earth_phase(r, cL, sL, e, rm2, mu * inv_rm3, mu, acc);
              });
        },
        dx);
  }
};

// Moon-centred, non-rotating, on the moon's orbital-plane basis; moon units, t in moon TU.
struct LunarArrivalDynamics {
  std::shared_ptr<const Model> m;
  template <class T>
  void operator()(const T* x, const T* u, const T& t, T* dx) const {
    equations_of_motion(
        *m, x, u, t, m->exhaust_moon,
        [this](const auto& w) {
          return orbit_part(
              w, m->third_body,
              [this](const auto& t) {
                std::array<std::decay_t<decltype(t)>, 3> rm;
                lunar::moon_position_mcnr(m->moon, t * (kTuMoon / kTuEarth), rm.data());  // Eq. (26a)
                for (auto& c : rm) c = c * (kLuEarth / kLuMoon);
                return rm;
              },
              [this](const auto& r, const auto& cL, const auto& sL, const auto* e, const auto& rm2,
                     const auto& inv_rm3, auto* acc) {
                const double mu = 1.0 / m->moon.mu_moon;
                lunar::third_body_local_moon_phase(r, cL, sL, e, rm2, mu * inv_rm3, mu, acc);
              });
        },
        dx);
  }
};

// Continuity of absolute position, velocity, thrust acceleration and time (Eqs. 31-35), in
// Earth units on the ECI basis. Each term depends on one phase's orbit or on the time alone:
// differentiated on those 6, 6 and 1 inputs instead of all 16.
struct PhaseContinuity {
  std::shared_ptr<const Model> m;
  template <class T>
  void operator()(const T* xe, const T& te, const T* xm, const T& tm, const T*, T* out) const {
    const auto state = [](const auto& w) {  // position and velocity from (a, l, P1, P2, Q1, Q2)
      using S = std::decay_t<decltype(w[0])>;
      std::array<S, 6> rv;
      lunar::position_velocity(w.data(), 1.0, rv.data(), rv.data() + 3);
      return rv;
    };
    const auto earth = on_input_subset(input_refs(xe[0], xe[1], xe[2], xe[3], xe[4], xe[5]), state);
    // The moon-centred state on the ECI basis, in Earth units.
    const auto moon_centred =
        on_input_subset(input_refs(xm[0], xm[1], xm[2], xm[3], xm[4], xm[5]), [this, &state](const auto& w) {
          const auto rv = state(w);
          auto eci = rv;
          const double* S = m->S;
          for (int i = 0; i < 3; ++i) {
            eci[i] = (S[3 * i] * rv[0] + S[3 * i + 1] * rv[1] + S[3 * i + 2] * rv[2]) * (kLuMoon / kLuEarth);
            eci[3 + i] =
                (S[3 * i] * rv[3] + S[3 * i + 1] * rv[4] + S[3 * i + 2] * rv[5]) * (kVelMoon / kVelEarth);
          }
          return eci;
        });
    const auto moon = on_input_subset(input_refs(te), [this](const auto& w) {
      using S = std::decay_t<decltype(w[0])>;
      std::array<S, 6> rv;
      lunar::moon_state(m->moon, w[0], rv.data(), rv.data() + 3);
      return rv;
    });
    for (int i = 0; i < 6; ++i) out[i] = earth[i] - moon[i] - moon_centred[i];
    out[6] = xe[6] - xm[6] * (kAccMoon / kAccEarth);
    out[7] = te - tm * (kTuMoon / kTuEarth);
  }
};

}  // namespace
}  // namespace lobatto::lunar::narrowed
