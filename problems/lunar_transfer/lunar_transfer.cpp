// The optimal low-thrust Earth-moon transfer of Herman & Conway (1998): two phases in
// equinoctial elements, the moon on its eccentric inclined Keplerian orbit, third-body gravity
// in both phases, minimum total time.
//
// The physics is in lunar_model.h; the equations of motion in lunar_dynamics.h (plain, one step
// per equation of the paper). The phases here use the same equations in their narrowed form
// (lunar_dynamics_narrowed.h), which is only faster: a problem never needs that narrowing.
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "framework/errors.h"
#include "framework/problem_registry.h"
#include "framework/propagate.h"
#include "problems/lunar_transfer/lunar_dynamics.h"
#include "problems/lunar_transfer/lunar_dynamics_narrowed.h"
#include "problems/lunar_transfer/lunar_model.h"

namespace lobatto {
namespace {

using std::numbers::pi;

using lunar::ControlKind;
using lunar::Model;
// Units: each phase in its own canonical units, mu = 1 (lunar_dynamics.h).
using lunar::kAccEarth, lunar::kAccMoon, lunar::kDay, lunar::kG0, lunar::kLuEarth, lunar::kLuMoon,
    lunar::kTuEarth, lunar::kTuMoon, lunar::kVelEarth, lunar::kVelMoon, lunar::kMuMoonInEarthUnits;
// The dynamics of the two phases and their link, in the narrowed (fast) form.
using EarthDeparture = lunar::narrowed::EarthDepartureDynamics;
using LunarArrival = lunar::narrowed::LunarArrivalDynamics;
using PhaseLink = lunar::narrowed::PhaseContinuity;

// In the phase's canonical units: lengths in its body's radius (R_E or R_M, "LU"), time in its
// TU (806.8 s about the Earth, 1035 s about the moon).
std::vector<VariableSpec> states(double a_lo, double a_hi, double gamma_hi, const std::string& lu,
                                 const std::string& tu) {
  const std::string acc = lu + "/" + tu + "^2";
  return {{"a", a_lo, a_hi, 0, 0, lu},
          {"l", -2000, 2000, 0, 0, "rad"},
          {"P1", -0.7, 0.7},
          {"P2", -0.7, 0.7},
          {"Q1", -3, 3},
          {"Q2", -3, 3},
          {"Gamma", 1e-6, gamma_hi, 0, 0, acc}};
}

// beta's range is centred on the expected direction (prograde, beta ~ 0, on departure; braking,
// beta ~ pi, on arrival) and spans `turns` full turns; beta is periodic, so where the optimal
// steering sweeps through a bound (the arrival at some Isp / final radius / inclination
// settings), solve() widens the range and re-solves (framework/solve.h). One turn is what the
// paper's cases need; a wider start slows them and can end in a worse local optimum.
std::vector<VariableSpec> controls(ControlKind k, double beta_centre, double turns) {
  if (k == ControlKind::angles)
    return {{"alpha", -pi / 2, pi / 2, 0, 0, "rad"},
            {"beta", beta_centre - turns * pi, beta_centre + turns * pi, 0.0, 2 * pi, "rad"}};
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

  // The model: the moon's orbit, third body on or off, c = g0 Isp in each phase's units.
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

  const double q2_0 = std::tan(inc0 * pi / 360.0), q2_f = std::tan(incf * pi / 360.0);  // Eq. (4)
  const double days_e = kDay / kTuEarth, days_m = kDay / kTuMoon;

  // Each phase runs forward in time: collocation is satisfied by a phase run backwards as well,
  // and a minimum-time solve from a poor start can end there, with a negative time of flight.
  const auto forward_in_time = [](const auto*, const auto& t0, const auto*, const auto& tf, const auto*) {
    return tf - t0;
  };
  // Departure: from the initial circular orbit (l free), within 40 days of lunar perigee.
  Phase earth("earth-departure", EarthDeparture{model});
  earth.states(states(1.0, 120.0, 1e-2, "R_E", "TU_E"))
      .time_unit("TU_E")
      .common_time(kTuEarth / kDay)
      .controls(controls(ck, 0.0, 1))
      .initial({r0, kFree, 0.0, 0.0, 0.0, q2_0, gamma0})
      .initial_time(0.0, 40.0 * days_e)
      .final_time(0.0, 120.0 * days_e)
      .boundary("forward in time", forward_in_time, 0.0, kInf)
      .segments(40)
      .mesh_grading(spiral_grading(r0, 40.0, s.number("mesh_grading")))
      .dense_output(250);  // a segment spans a revolution or more (docs/solution-format.md)
  // Arrival: from the switch radius about the moon to the final circular orbit (l free).
  Phase moon("lunar-arrival", LunarArrival{model});
  moon.states(states(1.0, 200.0, 1.0, "R_M", "TU_M"))
      .time_unit("TU_M")
      .common_time(kTuMoon / kDay)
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
      .boundary("forward in time", forward_in_time, 0.0, kInf)
      .segments(30)
      .mesh_grading([g = spiral_grading(rf, switch_radius, s.number("mesh_grading"))](double t) {
        return 1.0 - g(1.0 - t);  // the arrival spirals inwards: fine segments at the end
      });
  // Cartesian position and velocity in km and km/s: both phases in the Earth-centred inertial frame
  // (the ECI basis of the paper), the arrival also moon-centred on its moon-plane basis.
  const std::vector<std::string> eci = {"x_eci", "y_eci", "z_eci", "vx_eci", "vy_eci", "vz_eci"};
  const std::vector<std::string> km = {"km", "km", "km", "km/s", "km/s", "km/s"};
  earth.outputs(eci, km, [](const double* x, const double*, const double*, double, double* out) {
    lunar::position_velocity(x, 1.0, out, out + 3);
    for (int i = 0; i < 3; ++i) out[i] *= kLuEarth, out[3 + i] *= kVelEarth;
  });
  moon.outputs({"x_moon", "y_moon", "z_moon", "vx_moon", "vy_moon", "vz_moon"}, km,
               [](const double* x, const double*, const double*, double, double* out) {
                 lunar::position_velocity(x, 1.0, out, out + 3);
                 for (int i = 0; i < 3; ++i) out[i] *= kLuMoon, out[3 + i] *= kVelMoon;
               });
  moon.outputs(eci, km, [model](const double* x, const double*, const double*, double t, double* out) {
    double rv[6], rm[3], vm[3];
    lunar::position_velocity(x, 1.0, rv, rv + 3);
    lunar::moon_state(model->moon, t * (kTuMoon / kTuEarth), rm, vm);  // the moon, ECI, Earth units
    const double* S = model->S;
    for (int i = 0; i < 3; ++i) {
      out[i] = rm[i] * kLuEarth + (S[3 * i] * rv[0] + S[3 * i + 1] * rv[1] + S[3 * i + 2] * rv[2]) * kLuMoon;
      out[3 + i] =
          vm[i] * kVelEarth + (S[3 * i] * rv[3] + S[3 * i + 1] * rv[4] + S[3 * i + 2] * rv[5]) * kVelMoon;
    }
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
              .states(states(1, 120, 1e-2, "R_E", "TU_E"))
              .controls(controls(ck, 0.0, 1)));
    g.add(Phase("lunar-arrival", LunarArrival{guess_model})
              .states(states(1, 200, 1, "R_M", "TU_M"))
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
    // The default meshes are for cases A-D (their guesses' revolutions: docs/lunar-transfer.md,
    // "Mesh"); settings that lengthen the spirals well beyond (lower thrust, a lower final orbit)
    // get proportionally more segments, so that the resolution per revolution stays. The
    // reference counts carry a margin so that A-D keep their meshes (tests/test_lunar_transfer.cpp,
    // DefaultMeshScalesWithTheRevolutions).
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
  // The phases meet: position, velocity, thrust acceleration and time continuous (Eqs. 31-35).
  p.link("earth-departure", "lunar-arrival", "position, velocity, thrust, time", 8, PhaseLink{model},
         std::vector<double>(8, 0.0), std::vector<double>(8, 0.0));
  p.time_axis("days since lunar perigee", "day");
  // Minimum total time, departure to arrival.
  p.minimize(endpoint_objective("time of flight, days", [](const auto& e) {
    return (e.final_time(1) * kTuMoon - e.initial_time(0) * kTuEarth) * (1.0 / kDay);
  }));
  // Table 1's columns.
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
  // moon's position during the departure (its orbit). `frame` names each phase's basis and
  // `body_radius` / `moon_radius` give the bodies' true radii in the phase's length unit, for the
  // trajectory figures (apps/plot_figures.h).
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
      const std::string frame = ip == 0 ? " (ECI)" : " (moon-centred)";
      const std::string plane = ip == 0 ? "the Earth's equator" : "the moon's orbital plane";
      std::vector<Problem::Series> s = {
          series("x", "X" + frame + ", " + unit), series("y", "Y" + frame + ", " + unit),
          series("z", "Z" + frame + ", " + unit), series("radius", "radius, " + unit),
          series("semimajor_axis", "semimajor axis, " + unit), series("eccentricity", "eccentricity"),
          series("inclination", "inclination to " + plane + ", deg"),
          // Eqs. (18)-(20): the thrust direction on the local radial, transverse, normal frame.
          series("alpha", "α (out of the orbit plane, positive towards the angular momentum), deg"),
          series("beta",
                 "β (in the orbit plane from the transverse direction, positive radially outward), deg")};
      if (ip == 0)
        for (const char* n : {"moon_x", "moon_y", "moon_z"}) s.push_back(series(n, std::string(n) + ", R_E"));
      for (auto& x : s) x.time_label = "days since lunar perigee";
      // The radii in km (the Earth equatorial, the moon mean) over the phases' length units.
      const double earth_radius = 6378.14 / kLuEarth, moon_radius = 1737.4 / kLuMoon;
      out.push_back(series("frame", ip == 0 ? "ECI (Earth-centred inertial): X-Y the Earth's equator, "
                                              "X towards the moon's perigee and node"
                                            : "moon-centred non-rotating: X-Y the moon's orbital plane, "
                                              "X towards the moon's perigee"));
      out.push_back(series("body_radius", ip == 0 ? "Earth (radius 6378.14 km, to scale)"
                                                  : "moon (radius 1737.4 km, to scale)"));
      out.back().values = {ip == 0 ? earth_radius : moon_radius};
      if (ip == 0) {
        out.push_back(series("moon_radius", "moon (radius 1737.4 km, to scale)"));
        out.back().values = {1737.4 / kLuEarth};
      }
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
  i.default_segments = {{"gauss-lobatto-7", {40, 30}},
                        {"hermite-simpson", {160, 120}},
                        {"trapezoid", {600, 400}},
                        {"radau", {30, 20}}};
  // With radau's 30 + 20 segments: TOF to 1e-5 d and the final a to 1e-6 (docs/compare-transcriptions.md).
  i.default_degrees = {{"radau", {9}}};
  i.make = make_lunar_transfer;
  return i;
}

}  // namespace

LOBATTO_REGISTER_PROBLEM("lunar-transfer", "Herman & Conway low-thrust Earth-moon transfer", info);

}  // namespace lobatto
