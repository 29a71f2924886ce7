// The equations of motion of Herman & Conway (1998), in the plain form: each functor reads like
// the paper, one step per equation, for any scalar type T (double or the framework's derivative
// types). The registered problem evaluates the same equations in a faster, narrowed form
// (lunar_dynamics_narrowed.h), which tests/test_lunar_dynamics.cpp checks against these point by
// point. A problem never needs that narrowing: a plain templated functor like these is correct.
//
// State x = (a, l, P1, P2, Q1, Q2, Gamma), l the mean longitude; controls u = (alpha, beta) or the
// unit vector (uR, uT, uN) of the thrust on the (radial, transverse, normal) frame; t the time
// since lunar perigee. Each phase in its own canonical units (mu = 1).
#pragma once

#include <array>
#include <cmath>
#include <memory>

#include "problems/lunar_transfer/lunar_model.h"

namespace lobatto::lunar {

// Canonical units of the paper: mu = 1 in each phase.
constexpr double kLuEarth = 6378.0, kTuEarth = 806.8;  // km, s
constexpr double kLuMoon = 1738.0, kTuMoon = 1035.0;
constexpr double kG0 = 9.81e-3;  // km/s^2
constexpr double kDay = 86400.0;
constexpr double kAccEarth = kLuEarth / (kTuEarth * kTuEarth);  // km/s^2 per Earth unit
constexpr double kAccMoon = kLuMoon / (kTuMoon * kTuMoon);
constexpr double kVelEarth = kLuEarth / kTuEarth, kVelMoon = kLuMoon / kTuMoon;
// mu_M / mu_E implied by the two unit systems (each has mu = 1).
constexpr double kMuMoonInEarthUnits = (kLuMoon * kLuMoon * kLuMoon / (kTuMoon * kTuMoon)) /
                                       (kLuEarth * kLuEarth * kLuEarth / (kTuEarth * kTuEarth));

enum class ControlKind { angles, unit_vector };

struct Model {
  MoonOrbit moon;
  double S[9];  // moon-plane (MCNR) basis -> ECI, Eq. (27)
  bool third_body = true;
  double exhaust_earth = 0, exhaust_moon = 0;  // c = g0 Isp in each phase's units
  ControlKind control = ControlKind::angles;
};

// The thrust terms of Eqs. (18)-(20) on (radial, transverse, normal): Gamma (cos alpha sin beta,
// cos alpha cos beta, sin alpha), or Gamma (u_R, u_T, u_N) for unit-vector controls.
template <class T>
std::array<T, 3> thrust_acceleration(const Model& m, const T* x, const T* u) {
  using std::cos;
  using std::sin;
  const T& Gamma = x[6];
  if (m.control == ControlKind::unit_vector) return {Gamma * u[0], Gamma * u[1], Gamma * u[2]};
  const T &alpha = u[0], &beta = u[1];
  return {Gamma * (cos(alpha) * sin(beta)), Gamma * (cos(alpha) * cos(beta)), Gamma * sin(alpha)};
}

// dx/dt = n e_l + B(x) A for the six elements (Eqs. 12-17) and dGamma/dt = Gamma^2 / c (Eq. 21),
// A = (A_R, A_T, A_N) the perturbing acceleration on the local frame (Eqs. 18-20).
template <class T>
void equinoctial_rates(const Geometry<T>& g, const T* x, const T A[3], double exhaust, T* dx) {
  gauss_rates(g, x, 1.0, A[0], A[1], A[2], dx);  // Eqs. (12)-(17), B of lunar_model.h
  dx[6] = x[6] * x[6] / exhaust;                 // Eq. (21)
}

// Earth-centred inertial, Earth canonical units, t in Earth TU since lunar perigee.
struct EarthDepartureDynamics {
  std::shared_ptr<const Model> m;
  template <class T>
  void operator()(const T* x, const T* u, const T& t, T* dx) const {
    const Geometry<T> g = geometry(x, 1.0);              // Eqs. (5)-(7): K, true longitude L, r
    std::array<T, 3> A = thrust_acceleration(*m, x, u);  // Eqs. (18)-(20), thrust terms
    if (m->third_body) {
      T R[9], r_ES[3], r_EM[3], acc[3], acc_local[3];
      rotation_R(x[4], x[5], R);                                               // Eq. (25)
      position(g, R, r_ES);                                                    // Eq. (24), ECI
      moon_position(m->moon, m->S, t, r_EM);                                   // Eqs. (26)-(28), ECI
      third_body_on_spacecraft_earth_phase(r_ES, r_EM, m->moon.mu_moon, acc);  // Eq. (22)
      to_local_with_R(g, R, acc, acc_local);                                   // Eqs. (29), (30)
      for (int i = 0; i < 3; ++i) A[i] = A[i] + acc_local[i];                  // Eqs. (18)-(20)
    }
    equinoctial_rates(g, x, A.data(), m->exhaust_earth, dx);  // Eqs. (12)-(17), (21)
  }
};

// Moon-centred, non-rotating, on the moon's orbital-plane basis (MCNR); moon units, t in moon TU.
struct LunarArrivalDynamics {
  std::shared_ptr<const Model> m;
  template <class T>
  void operator()(const T* x, const T* u, const T& t, T* dx) const {
    const Geometry<T> g = geometry(x, 1.0);              // Eqs. (5)-(7): K, true longitude L, r
    std::array<T, 3> A = thrust_acceleration(*m, x, u);  // Eqs. (18)-(20), thrust terms
    if (m->third_body) {
      T R[9], r_MS[3], r_EM[3], acc[3], acc_local[3];
      rotation_R(x[4], x[5], R);  // Eq. (25)
      position(g, R, r_MS);       // Eq. (24), MCNR
      // Eqs. (26a), (28): the moon relative to the Earth, whose ephemeris is in Earth units.
      moon_position_mcnr(m->moon, t * (kTuMoon / kTuEarth), r_EM);
      for (T& c : r_EM) c = c * (kLuEarth / kLuMoon);
      third_body_on_spacecraft_moon_phase(r_MS, r_EM, 1.0 / m->moon.mu_moon, acc);  // Eq. (23)
      to_local_with_R(g, R, acc, acc_local);                                        // Eqs. (29), (30)
      for (int i = 0; i < 3; ++i) A[i] = A[i] + acc_local[i];                       // Eqs. (18)-(20)
    }
    equinoctial_rates(g, x, A.data(), m->exhaust_moon, dx);  // Eqs. (12)-(17), (21)
  }
};

// Continuity of absolute position, velocity, thrust acceleration and time at the phase switch
// (Eqs. 31, 32, 35), in Earth units on the ECI basis: out = 0 when the two phases' states agree.
// xe, te: the departure's final state and time; xm, tm: the arrival's initial ones.
struct PhaseContinuity {
  std::shared_ptr<const Model> m;
  template <class T>
  void operator()(const T* xe, const T& te, const T* xm, const T& tm, const T*, T* out) const {
    T r_ES[3], v_ES[3], r_MS[3], v_MS[3], r_EM[3], v_EM[3];
    position_velocity(xe, 1.0, r_ES, v_ES);  // Eqs. (24), (25), (33), ECI, Earth units
    position_velocity(xm, 1.0, r_MS, v_MS);  // the same, MCNR, moon units
    moon_state(m->moon, te, r_EM, v_EM);     // Eqs. (26)-(28), (34), ECI, Earth units
    const double* S = m->S;                  // Eq. (27): MCNR -> ECI
    for (int i = 0; i < 3; ++i) {
      const T r_MS_eci =
          (S[3 * i] * r_MS[0] + S[3 * i + 1] * r_MS[1] + S[3 * i + 2] * r_MS[2]) * (kLuMoon / kLuEarth);
      const T v_MS_eci =
          (S[3 * i] * v_MS[0] + S[3 * i + 1] * v_MS[1] + S[3 * i + 2] * v_MS[2]) * (kVelMoon / kVelEarth);
      out[i] = r_ES[i] - r_EM[i] - r_MS_eci;      // Eq. (31)
      out[3 + i] = v_ES[i] - v_EM[i] - v_MS_eci;  // Eq. (32)
    }
    out[6] = xe[6] - xm[6] * (kAccMoon / kAccEarth);  // Eq. (35)
    out[7] = te - tm * (kTuMoon / kTuEarth);          // one clock
  }
};

}  // namespace lobatto::lunar
