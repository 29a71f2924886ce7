// The optimal low-thrust Earth-moon transfer of Herman & Conway (1998): two phases in
// equinoctial elements, the moon on its eccentric inclined Keplerian orbit, third-body gravity
// in both phases, minimum total time.
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "framework/errors.h"
#include "framework/input_subset.h"
#include "framework/propagate.h"
#include "framework/problem_registry.h"
#include "problems/lunar_transfer/lunar_model.h"

namespace lobatto {
namespace {

using std::numbers::pi;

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
  lunar::MoonOrbit moon;
  double S[9];  // moon-plane (MCNR) basis -> ECI
  bool third_body = true;
  double exhaust_earth = 0, exhaust_moon = 0;  // c = g0 Isp in each phase's units
  ControlKind control = ControlKind::angles;
};

// Thrust acceleration Gamma u in (radial, transverse, normal), from w = (Gamma, alpha, beta) or
// w = (Gamma, u_R, u_T, u_N).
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
// alone. Each part is differentiated on its own inputs, 7 and 3 (or 4) of the 10
// (framework/input_subset.h): a third of the work of the second derivatives in 10-wide
// arithmetic. `orbit_part` returns the drift n e_l + B a_third, then B (6 x 3, row-major).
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
struct EarthDeparture {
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
struct LunarArrival {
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
// Earth units on the ECI basis.
struct PhaseLink {
  std::shared_ptr<const Model> m;
  // Each term depends on one phase's orbit or on the time alone: differentiated on those 6, 6
  // and 1 inputs instead of all 16 (framework/input_subset.h).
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

std::vector<VariableSpec> states(double a_lo, double a_hi, double gamma_hi) {
  return {{"a", a_lo, a_hi}, {"l", -2000, 2000}, {"P1", -0.7, 0.7},        {"P2", -0.7, 0.7},
          {"Q1", -3, 3},     {"Q2", -3, 3},      {"Gamma", 1e-6, gamma_hi}};
}

// beta's range is centred on the expected direction (prograde, beta ~ 0, on departure; braking,
// beta ~ pi, on arrival) and spans `turns` full turns; beta is periodic, so where the optimal
// steering sweeps through a bound (the arrival at some Isp / final radius / inclination
// settings), solve() widens the range and re-solves (framework/solve.h). One turn is what the
// paper's cases need; starting wider was measured to slow case A (20 -> 32-36 iterations) and to
// move case D to a worse local optimum.
std::vector<VariableSpec> controls(ControlKind k, double beta_centre, double turns) {
  if (k == ControlKind::angles)
    return {{"alpha", -pi / 2, pi / 2},
            {"beta", beta_centre - turns * pi, beta_centre + turns * pi, 0.0, 2 * pi}};
  return {{"uR", -1.1, 1.1}, {"uT", -1.1, 1.1}, {"uN", -1.1, 1.1}};
}

std::vector<double> angles_to_controls(ControlKind k, double alpha, double beta) {
  if (k == ControlKind::angles) return {alpha, beta};
  return {std::cos(alpha) * std::sin(beta), std::cos(alpha) * std::cos(beta), std::sin(alpha)};
}

// Segments of equal numbers of revolutions on a low-thrust spiral from radius a0 to a1 (with
// u = a^-1/2 the time is linear in u and the revolutions in u^4), blended with a uniform mesh:
// weight w on the spiral (0 uniform, 1 fully graded).
std::function<double(double)> spiral_grading(double a0, double a1, double w) {
  const double u0 = 1 / std::sqrt(a0), u1 = 1 / std::sqrt(a1);
  return [=](double t) {
    const double u = std::pow(std::pow(u0, 4) - t * (std::pow(u0, 4) - std::pow(u1, 4)), 0.25);
    return w * (u0 - u) / (u0 - u1) + (1 - w) * t;
  };
}

Problem make_lunar_transfer(const Settings& s) {
  const double isp = s.number("isp"), rf = s.number("final_radius"), incf = s.number("final_inclination");
  const double r0 = s.number("initial_radius"), inc0 = s.number("initial_inclination");
  const double gamma0 = s.number("gamma0"), inc_moon = s.number("moon_inclination");
  const double switch_radius = s.number("switch_radius"), departure_guess = s.number("departure_guess");
  const std::string eph = s.text("ephemeris"), ctl = s.text("control");

  auto model = std::make_shared<Model>();
  model->moon.inclination = inc_moon * pi / 180.0;
  // mu_M / mu_E as implied by the paper's two canonical unit systems (each with mu = 1).
  model->moon.mu_moon = kMuMoonInEarthUnits;
  model->moon.set_mean_motion(eph == "consistent" ? lunar::MoonMeanMotion::consistent
                                                  : lunar::MoonMeanMotion::paper);
  lunar::moon_plane_matrix(model->moon, model->S);
  model->third_body = s.flag("third_body");
  model->exhaust_earth = kG0 * isp / kVelEarth;
  model->exhaust_moon = kG0 * isp / kVelMoon;
  model->control = ctl == "angles" ? ControlKind::angles : ControlKind::unit_vector;
  const ControlKind ck = model->control;

  const double q2_0 = std::tan(inc0 * pi / 360.0), q2_f = std::tan(incf * pi / 360.0);
  const double days_e = kDay / kTuEarth, days_m = kDay / kTuMoon;

  Phase earth("earth-departure", EarthDeparture{model});
  earth.states(states(1.0, 120.0, 1e-2))
      .controls(controls(ck, 0.0, 1))
      .initial({r0, kFree, 0.0, 0.0, 0.0, q2_0, gamma0})
      .initial_time(0.0, 40.0 * days_e)
      .final_time(0.0, 120.0 * days_e)
      .segments(40)
      .mesh_grading(spiral_grading(r0, 40.0, s.number("mesh_grading")));
  Phase moon("lunar-arrival", LunarArrival{model});
  moon.states(states(1.0, 200.0, 1.0))
      .controls(controls(ck, pi, 1))
      .final({rf, kFree, 0.0, 0.0, 0.0, q2_f, kFree})
      .initial(
          "switch radius",
          [](const auto* x, const auto&) {
            const auto g = lunar::geometry(x, 1.0);
            return g.r;
          },
          switch_radius, switch_radius)
      .initial_time(0.0, 120.0 * days_m)
      .final_time(0.0, 150.0 * days_m)
      .segments(30)
      .mesh_grading([g = spiral_grading(rf, switch_radius, s.number("mesh_grading"))](double t) {
        return 1.0 - g(1.0 - t);  // the arrival spirals inwards: fine segments at the end
      });
  if (ck == ControlKind::unit_vector) {
    auto unit = [](auto, auto u, auto) { return u[0] * u[0] + u[1] * u[1] + u[2] * u[2]; };
    earth.path("unit thrust", unit, 1, 1);
    moon.path("unit thrust", unit, 1, 1);
  }

  // The paper's guess: tangential thrust, planar, no third body; departure forward from the
  // initial orbit to a = 60 R_E, arrival backward from the final orbit to a = 25 R_M.
  {
    auto guess_model = std::make_shared<Model>(*model);
    guess_model->third_body = false;
    Problem g;
    g.add(Phase("earth-departure", EarthDeparture{guess_model})
              .states(states(1, 120, 1e-2))
              .controls(controls(ck, 0.0, 1)));
    g.add(Phase("lunar-arrival", LunarArrival{guess_model})
              .states(states(1, 200, 1))
              .controls(controls(ck, pi, 1)));
    PropagateOptions po;
    po.samples = 400;
    po.relative_tolerance = 1e-9;
    const double t0 = departure_guess * days_e;
    auto ge = propagate(
        g, 0, {}, {r0, 0.0, 0.0, 0.0, 0.0, q2_0, gamma0}, t0, t0 + 120 * days_e,
        [ck](double, const std::vector<double>&) { return angles_to_controls(ck, 0.0, 0.0); },
        [](double, const std::vector<double>& x) { return x[0] - 60.0; }, po);
    const double gamma_f = ge.states.back()[6] * (kAccEarth / kAccMoon) * 1.03;
    auto gm = propagate(
        g, 1, {}, {rf, 0.0, 0.0, 0.0, 0.0, q2_f, gamma_f}, 0.0, -60 * days_m,
        [ck](double, const std::vector<double>&) { return angles_to_controls(ck, 0.0, pi); },
        [](double, const std::vector<double>& x) { return x[0] - 25.0; }, po);
    // Reverse into increasing time, starting where the departure guess ends.
    std::reverse(gm.time.begin(), gm.time.end());
    std::reverse(gm.states.begin(), gm.states.end());
    std::reverse(gm.controls.begin(), gm.controls.end());
    const double shift = ge.time.back() * (kTuEarth / kTuMoon) - gm.time.front();
    for (double& t : gm.time) t += shift;
    earth.guess(ge);
    moon.guess(gm);
    // The default meshes resolve cases A-D, whose guesses make up to 8.8 revolutions about the
    // Earth and 15.3 about the moon; settings that lengthen the spirals well beyond (lower
    // thrust, a lower final orbit) get proportionally more segments, so that the resolution per
    // revolution stays. The references carry a margin of ~8% so that A-D keep their meshes.
    const double revs_earth = (ge.states.back()[1] - ge.states.front()[1]) / (2 * pi);
    const double revs_moon = (gm.states.back()[1] - gm.states.front()[1]) / (2 * pi);
    earth.default_mesh_scale(std::max(1.0, revs_earth / 9.5));
    moon.default_mesh_scale(std::max(1.0, revs_moon / 16.5));
  }

  // Everything but the moon is time-invariant and the moon's orbit closes: a departure one lunar
  // period later is the same transfer, so a departure on a bound of its window is an artefact.
  const double lunar_period = 2 * pi / model->moon.n;  // Earth TU
  earth.time_period(lunar_period);
  moon.time_period(lunar_period * kTuEarth / kTuMoon);

  Problem p;
  p.add(std::move(earth)).add(std::move(moon));
  p.link("earth-departure", "lunar-arrival", "position, velocity, thrust, time", 8, PhaseLink{model},
         std::vector<double>(8, 0.0), std::vector<double>(8, 0.0));
  p.minimize(endpoint_objective("time of flight, days", [](const auto& e) {
    return (e.final_time(1) * kTuMoon - e.initial_time(0) * kTuEarth) * (1.0 / kDay);
  }));
  p.summary([gamma0](const Trajectory& t) {
    const auto& e = t.phases[0];
    const auto& m = t.phases[1];
    const auto& xf = m.states.back();
    const double gamma_f = xf[6] * (kAccMoon / kAccEarth);
    const double ecc = std::hypot(xf[2], xf[3]);
    const double inc = 2 * std::atan(std::hypot(xf[4], xf[5])) * 180 / pi;
    return nlohmann::json{
        {"tof_days", (m.final_time() * kTuMoon - e.initial_time() * kTuEarth) / kDay},
        {"mass_ratio", gamma0 / gamma_f},
        {"departure_days_after_perigee", e.initial_time() * kTuEarth / kDay},
        {"arrival_days_after_perigee", m.final_time() * kTuMoon / kDay},
        {"earth_revolutions", (e.states.back()[1] - e.states.front()[1]) / (2 * pi)},
        {"moon_revolutions", (m.states.back()[1] - m.states.front()[1]) / (2 * pi)},
        {"final_orbit", {{"radius_rm", xf[0]}, {"eccentricity", ecc}, {"inclination_deg", inc}}}};
  });
  // For plots: positions (departure on the ECI basis in R_E, arrival on the moon-plane basis in
  // R_M), radius, eccentricity and inclination, sampled densely from the interpolant; and the
  // moon's position during the departure (its orbit).
  p.series([model](const Trajectory& t) {
    std::vector<Problem::Series> out;
    for (int ip = 0; ip < 2; ++ip) {
      const auto& ph = t.phases[ip];
      const std::string unit = ip == 0 ? "R_E" : "R_M";
      const double day = ip == 0 ? kTuEarth / kDay : kTuMoon / kDay;
      auto series = [&](std::string name, std::string label) {
        Problem::Series r;
        r.phase = ph.name;
        r.name = std::move(name);
        r.label = std::move(label);
        return r;
      };
      std::vector<Problem::Series> s = {series("x", "x, " + unit),
                                        series("y", "y, " + unit),
                                        series("z", "z, " + unit),
                                        series("radius", "radius, " + unit),
                                        series("semimajor_axis", "semimajor axis, " + unit),
                                        series("eccentricity", "eccentricity"),
                                        series("inclination", "inclination, deg"),
                                        series("alpha", "alpha, deg"),
                                        series("beta", "beta, deg")};
      if (ip == 0)
        for (const char* n : {"moon_x", "moon_y", "moon_z"}) s.push_back(series(n, std::string(n) + ", R_E"));
      for (auto& x : s) x.time_label = "time since lunar perigee, days";
      const int samples = 4000;
      for (int k = 0; k < samples; ++k) {
        const double tt = ph.initial_time() + (ph.final_time() - ph.initial_time()) * k / (samples - 1.0);
        const auto x = ph.state_at(tt);
        const auto u = ph.control_at(tt);
        double r[3], v[3];
        lunar::position_velocity(x.data(), 1.0, r, v);
        const double e = std::hypot(x[2], x[3]), inc = 2 * std::atan(std::hypot(x[4], x[5])) * 180 / pi;
        const bool angles = model->control == ControlKind::angles;
        const double alpha = angles ? u[0] : std::asin(std::clamp(u[2], -1.0, 1.0));
        const double beta = angles ? u[1] : std::atan2(u[0], u[1]);
        double vals[] = {r[0],
                         r[1],
                         r[2],
                         std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]),
                         x[0],
                         e,
                         inc,
                         alpha * 180 / pi,
                         beta * 180 / pi,
                         0,
                         0,
                         0};
        if (ip == 0) {
          double rm[3], vm[3];
          lunar::moon_state(model->moon, tt, rm, vm);
          vals[9] = rm[0], vals[10] = rm[1], vals[11] = rm[2];
        }
        for (size_t i = 0; i < s.size(); ++i) {
          s[i].time.push_back(tt * day);
          s[i].values.push_back(vals[i]);
        }
      }
      out.insert(out.end(), s.begin(), s.end());
    }
    return out;
  });
  return p;
}

ProblemInfo info() {
  ProblemInfo i;
  i.description = "Herman & Conway (1998) low-thrust Earth-moon transfer, minimum time (Table 1)";
  using D = SettingDomain;
  // 180 degrees is the retrograde singularity of the equinoctial elements.
  const D inclination =
      D::interval(0, 180, D::Ends::open_upper).because("180 is singular in equinoctial elements");
  i.settings = {
      {"isp", "5000", "specific impulse, s", D::positive()},
      {"final_radius", "2", "final circular lunar orbit radius, R_M",
       D::above(1).because("the moon's surface")},
      {"final_inclination", "90", "final inclination to the moon's orbital plane, deg", inclination},
      {"initial_radius", "6.63", "initial circular orbit radius, R_E",
       D::above(1).because("the Earth's surface")},
      {"initial_inclination", "28.5", "initial inclination, deg", inclination},
      {"third_body", "true", "moon gravity in the departure, Earth gravity in the arrival", D::boolean()},
      {"gamma0", "1e-4", "initial thrust acceleration, Earth LU/TU^2 (= g)", D::positive()},
      {"moon_inclination", "25", "inclination of the moon's orbit, deg", D::interval(0, 180)},
      {"switch_radius", "25", "distance from the moon where the phases switch, R_M", D::number()},
      {"ephemeris", "paper", "paper: n_M = sqrt(mu_E/a^3); consistent: sqrt((mu_E+mu_M)/a^3)",
       D::one_of({"paper", "consistent"})},
      {"departure_guess", "5.3", "departure guess, days after lunar perigee", D::number()},
      {"control", "angles", "angles (alpha, beta) or unit-vector (uR, uT, uN)",
       D::one_of({"angles", "unit-vector"})},
      {"mesh_grading", "0.5", "0 uniform in time; 1 equal revolutions per segment on a spiral",
       D::interval(0, 1)}};
  i.relations = {{"switch_radius must exceed final_radius",
                  {"switch_radius", "final_radius"},
                  [](const Settings& s) { return s.number("switch_radius") > s.number("final_radius"); }}};
  const std::string table = "Herman & Conway (1998), Table 1";
  i.cases = {{"A",
              "three-body, Isp 5000 s, 2 R_M (Table 1: 94.2 %, 33.54 days)",
              {},
              {{"tof_days", 33.54},
               {"mass_ratio", 0.942},
               {"departure_days_after_perigee", 5.286},
               {"arrival_days_after_perigee", 38.83}},
              table},
             {"B",
              "no third body (Table 1: 94.3 %, 33.32 days)",
              {{"third_body", "false"}},
              {{"tof_days", 33.32},
               {"mass_ratio", 0.943},
               {"departure_days_after_perigee", 4.969},
               {"arrival_days_after_perigee", 38.29}},
              table},
             {"C",
              "Isp 2500 s (Table 1: 88.7 %, 32.67 days)",
              {{"isp", "2500"}},
              {{"tof_days", 32.67}, {"mass_ratio", 0.887}},
              table},
             {"D",
              "final radius 3 R_M (Table 1: 94.6 %, 31.15 days)",
              {{"final_radius", "3"}},
              {{"tof_days", 31.15}, {"mass_ratio", 0.946}},
              table}};
  i.default_transcription = "gauss-lobatto-7";
  // Meshes on which each transcription resolves case A's TOF to better than 0.03% (docs/lunar-transfer.md).
  i.default_segments = {
      {"gauss-lobatto-7", {40, 30}}, {"hermite-simpson", {160, 120}}, {"trapezoid", {600, 400}}};
  i.make = make_lunar_transfer;
  return i;
}

}  // namespace

LOBATTO_REGISTER_PROBLEM("lunar-transfer", "Herman & Conway low-thrust Earth-moon transfer", info);

}  // namespace lobatto
