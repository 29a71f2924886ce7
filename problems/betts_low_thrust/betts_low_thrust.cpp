// Betts' low-thrust orbit transfer (Betts 2010, "Practical Methods for Optimal Control", example
// 6.3; the data of PSOPT's examples/low_thrust): from a circular low orbit inclined 28.5 deg to a
// Molniya-like orbit (e = 0.7355, i = 63.4 deg) with J2-J4 gravity, maximise the final weight.
//
//   states  p (ft), f, g, h, k, L (rad), w (weight, normalised): modified equinoctial elements
//   controls u = (u_r, u_t, u_n), the thrust direction in the radial/transverse/normal frame
//   parameter tau in [-50, 0], the throttle: thrust T (1 + 0.01 tau)
//   Gauss equations with Delta = Delta_g (zonal J2-J4) + Delta_T, Delta_T = g0 T (1 + 0.01 tau) u / w,
//   w' = -T (1 + 0.01 tau) / Isp,   ||u||^2 = 1 at every point,
//   x(0) = (21 837 080.052835 ft, 0, 0, -0.25396764647494, 0, pi, 1),
//   p(tf) = 40 007 346.015232 ft, sqrt(f^2 + g^2) = 0.73550320568829,
//   sqrt(h^2 + k^2) = 0.61761258786099, f h + g k = 0, -10 <= g h - k f <= 0 at tf,
//   tf in [50 000, 100 000] s;   maximise w(tf).
#include <cmath>
#include <numbers>

#include "framework/errors.h"
#include "framework/problem_registry.h"
#include "framework/propagate.h"

namespace lobatto {
namespace {

using std::numbers::pi;

// Betts' constants (feet, seconds, pounds).
constexpr double Isp = 450.0;          // s
constexpr double mu = 1.407645794e16;  // ft^3/s^2
constexpr double g0 = 32.174;          // ft/s^2
constexpr double T = 4.446618e-3;      // lb
constexpr double Re = 20925662.73;     // ft
constexpr double J2 = 1082.639e-6, J3 = -2.565e-6, J4 = -1.608e-6;

struct LowThrust {
  template <class S>  // S is double, or a dual number for derivatives
  void operator()(const S* x, const S* u, const S* par, const S&, S* dx) const {
    const S &p = x[0], &f = x[1], &g = x[2], &h = x[3], &k = x[4], &L = x[5], &w = x[6];
    const S& tau = par[0];
    const S cL = cos(L), sL = sin(L);
    const S q = 1.0 + f * cL + g * sL, r = p / q;
    const S alpha2 = h * h - k * k, s2 = 1.0 + h * h + k * k;
    const S sqrt_p_mu = sqrt(p / mu), sqrt_mu_p = sqrt(mu / p);
    // Position and velocity, inertial.
    const S rv[3] = {r / s2 * (cL + alpha2 * cL + 2.0 * h * k * sL),
                     r / s2 * (sL - alpha2 * sL + 2.0 * h * k * cL), 2.0 * r / s2 * (h * sL - k * cL)};
    const S vv[3] = {
        -sqrt_mu_p / s2 * (sL + alpha2 * sL - 2.0 * h * k * cL + g - 2.0 * f * h * k + alpha2 * g),
        -sqrt_mu_p / s2 * (-cL + alpha2 * cL + 2.0 * h * k * sL - f + 2.0 * g * h * k + alpha2 * f),
        2.0 * sqrt_mu_p / s2 * (h * cL + k * sL + f * h + g * k)};
    // The local frame: i_r along r, i_n along r x v, i_t = i_n x i_r.
    const S hv[3] = {rv[1] * vv[2] - rv[2] * vv[1], rv[2] * vv[0] - rv[0] * vv[2],
                     rv[0] * vv[1] - rv[1] * vv[0]};
    const S rn = sqrt(rv[0] * rv[0] + rv[1] * rv[1] + rv[2] * rv[2]);
    const S hn = sqrt(hv[0] * hv[0] + hv[1] * hv[1] + hv[2] * hv[2]);
    S ir[3], in[3], it[3];
    for (int i = 0; i < 3; ++i) ir[i] = rv[i] / rn, in[i] = hv[i] / hn;
    it[0] = in[1] * ir[2] - in[2] * ir[1];
    it[1] = in[2] * ir[0] - in[0] * ir[2];
    it[2] = in[0] * ir[1] - in[1] * ir[0];
    // Zonal gravity J2-J4: north (i_north, local horizontal towards the pole) and radial parts.
    const S sphi = ir[2], cphi = sqrt(1.0 - sphi * sphi);
    const S P2 = 0.5 * (3.0 * sphi * sphi - 1.0), P3 = 0.5 * (5.0 * sphi * sphi * sphi - 3.0 * sphi);
    const S P4 = (35.0 * sphi * sphi * sphi * sphi - 30.0 * sphi * sphi + 3.0) / 8.0;
    const S dP2 = 3.0 * sphi, dP3 = 0.5 * (15.0 * sphi * sphi - 3.0);
    const S dP4 = (140.0 * sphi * sphi * sphi - 60.0 * sphi) / 8.0;
    const S rho = Re / r, gm = mu / (r * r);
    const S rho2 = rho * rho, rho3 = rho2 * rho, rho4 = rho3 * rho;
    const S dgn = -gm * cphi * (rho2 * dP2 * J2 + rho3 * dP3 * J3 + rho4 * dP4 * J4);
    const S dgr = -gm * (3.0 * rho2 * P2 * J2 + 4.0 * rho3 * P3 * J3 + 5.0 * rho4 * P4 * J4);
    S north[3] = {-sphi * ir[0], -sphi * ir[1], 1.0 - sphi * ir[2]};
    const S nn = sqrt(north[0] * north[0] + north[1] * north[1] + north[2] * north[2]);
    S dg[3];
    for (int i = 0; i < 3; ++i) dg[i] = dgn * north[i] / nn - dgr * ir[i];
    // Perturbing accelerations in the local frame: gravity and thrust.
    const S thrust = g0 * T * (1.0 + 0.01 * tau) / w;
    const S dr = ir[0] * dg[0] + ir[1] * dg[1] + ir[2] * dg[2] + thrust * u[0];
    const S dt = it[0] * dg[0] + it[1] * dg[1] + it[2] * dg[2] + thrust * u[1];
    const S dn = in[0] * dg[0] + in[1] * dg[1] + in[2] * dg[2] + thrust * u[2];
    const S hk = h * sL - k * cL;
    dx[0] = 2.0 * p / q * sqrt_p_mu * dt;
    dx[1] = sqrt_p_mu * (sL * dr + ((q + 1.0) * cL + f) / q * dt - g * hk / q * dn);
    dx[2] = sqrt_p_mu * (-cL * dr + ((q + 1.0) * sL + g) / q * dt + f * hk / q * dn);
    dx[3] = sqrt_p_mu * s2 * cL / (2.0 * q) * dn;
    dx[4] = sqrt_p_mu * s2 * sL / (2.0 * q) * dn;
    dx[5] = sqrt(mu * p) * (q / p) * (q / p) + sqrt_p_mu * hk / q * dn;
    dx[6] = -T * (1.0 + 0.01 * tau) / Isp;
  }
};

constexpr double p0 = 21837080.052835, h0 = -0.25396764647494;
constexpr double pf = 40007346.015232, ef = 0.73550320568829, tanif = 0.61761258786099;

Phase transfer_phase() {
  Phase phase("transfer", LowThrust{});
  phase
      .states({{"p", 10e6, 60e6, 0, 0, "ft"},
               {"f", -0.2, 0.2},
               {"g", -0.1, 1.0},
               {"h", -1.0, 1.0},
               {"k", -0.2, 0.2},
               {"L", pi, 20 * pi, 0, 0, "rad"},
               {"w", 0.0, 2.0}})
      .controls({{"ur", -1.1, 1.1}, {"ut", -1.1, 1.1}, {"un", -1.1, 1.1}})
      .time_unit("s");
  return phase;
}

Problem make_betts_low_thrust(const Settings& s) {
  const double tau_guess = s.number("tau_guess"), tf_guess = s.number("tf_guess");
  Phase phase = transfer_phase();
  phase.initial({p0, 0.0, 0.0, h0, 0.0, pi, 1.0})
      .initial_time(0.0, 0.0)
      .final_time(50000.0, 100000.0, tf_guess)
      .path(
          "unit thrust", [](auto, auto u, auto) { return u[0] * u[0] + u[1] * u[1] + u[2] * u[2]; }, 1, 1)
      .final_state("p", pf)
      .final(
          "eccentricity", [](auto x, auto) { return sqrt(x[1] * x[1] + x[2] * x[2]); }, ef, ef)
      .final(
          "tan(i/2)", [](auto x, auto) { return sqrt(x[3] * x[3] + x[4] * x[4]); }, tanif, tanif)
      .final(
          "f h + g k", [](auto x, auto) { return x[1] * x[3] + x[2] * x[4]; }, 0, 0)
      .final(
          "g h - k f", [](auto x, auto) { return x[2] * x[3] - x[4] * x[1]; }, -10, 0)
      .segments(40)
      .dense_output(40);  // a segment spans about a fifth of a revolution
  // The guess: propagated under a feedback law that steers down the steepest descent of a
  // weighted distance to the target orbit, V = sum_i w_i ((x_i - x_i*) / s_i)^2 over (p, f, g, h,
  // k) with x* = (p(tf), 0, e(tf), -tan(i(tf)/2), 0): u along -dV/du = sum_i w_i (x_i* - x_i) /
  // s_i^2 B_i, B_i the row of the Gauss equations of x_i. It ends within 0.5% of p(tf), 0.05 of
  // the eccentricity and 0.17 of tan(i/2) after 8.2 revolutions; tangential thrust alone, or a
  // throttle guess of -25, converge to worse local optima with more revolutions (0.2190).
  {
    Problem g;
    g.add(transfer_phase()).parameter("tau", -50, 0, tau_guess);
    PropagateOptions po;
    po.samples = 400;
    po.relative_tolerance = 1e-9;
    po.absolute_tolerance = 1e-9;
    auto law = [](double, const std::vector<double>& x) {
      const double p = x[0], f = x[1], g = x[2], h = x[3], k = x[4], L = x[5];
      const double cL = std::cos(L), sL = std::sin(L), q = 1 + f * cL + g * sL, s2 = 1 + h * h + k * k;
      const double a = std::sqrt(p / mu), hk = h * sL - k * cL;
      const double B[5][3] = {{0, 2 * p / q * a, 0},
                              {a * sL, a * ((q + 1) * cL + f) / q, -a * g * hk / q},
                              {-a * cL, a * ((q + 1) * sL + g) / q, a * f * hk / q},
                              {0, 0, a * s2 * cL / (2 * q)},
                              {0, 0, a * s2 * sL / (2 * q)}};
      const double target[5] = {pf, 0, ef, -tanif, 0}, scale[5] = {pf, 1, 1, 1, 1},
                   weight[5] = {4, 1, 1, 1, 1};
      std::vector<double> u(3, 0.0);
      for (int i = 0; i < 5; ++i)
        for (int j = 0; j < 3; ++j) u[j] += weight[i] * (target[i] - x[i]) / (scale[i] * scale[i]) * B[i][j];
      const double n = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
      for (double& c : u) c /= n;
      return u;
    };
    phase.guess(
        propagate(g, 0, {tau_guess}, {p0, 0.0, 0.0, h0, 0.0, pi, 1.0}, 0.0, tf_guess, law, nullptr, po));
  }
  Problem p;
  p.add(std::move(phase)).parameter("tau", -50, 0, tau_guess);
  p.maximize(final_value("transfer", "w"));
  p.published_optimum(
      0.2201791,
      "converged here (docs/library/betts-low-thrust.md): w(tf) = 0.22017913, tf = 86809 s, tau = -9.09, "
      "gauss-lobatto-7 200 segments, hermite-simpson 800 and radau 160 agreeing to 3e-9; PSOPT reports "
      "0.220338 with ||u||^2 = 1 +- 1e-3, the literature (Betts, GPOPS-II; unverified) w(tf) = 0.2201, "
      "tf = 86810 s");
  p.summary([](const Trajectory& t) {
    const auto& ph = t.phases[0];
    return nlohmann::json{{"final_time_s", ph.final_time()},
                          {"tau", t.parameters.at(0)},
                          {"revolutions", (ph.states.back()[5] - ph.states.front()[5]) / (2 * pi)}};
  });
  return p;
}

ProblemInfo info() {
  ProblemInfo i;
  i.description = "Betts low-thrust transfer in modified equinoctial elements with J2-J4, max w(tf)";
  i.settings = {{"tau_guess", "-10", "throttle guess", SettingDomain::interval(-50, 0)},
                {"tf_guess", "90000", "final time guess, s", SettingDomain::interval(50000, 100000)}};
  i.make = make_betts_low_thrust;
  i.default_transcription = "gauss-lobatto-7";
  // About 8 revolutions: the meshes that resolve w(tf) to 3e-6 (the trapezoid 5e-5).
  i.default_segments = {
      {"trapezoid", {400}}, {"hermite-simpson", {200}}, {"gauss-lobatto-7", {40}}, {"radau", {60}}};
  // The trapezoid's second order: 400 segments leave 5e-5 (1600 segments for 3e-6 take 13 s).
  i.library = LibraryEntry{.relative = 1e-5, .relative_for = {{"trapezoid", 1.5e-4}}};
  return i;
}

}  // namespace

LOBATTO_REGISTER_PROBLEM("betts-low-thrust", "Betts low-thrust orbit transfer (MEE, J2-J4), max w(tf)", info);

}  // namespace lobatto
