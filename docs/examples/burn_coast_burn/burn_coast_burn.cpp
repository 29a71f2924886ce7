// A planar transfer between circular orbits (mu = 1, canonical units) in three phases: a burn at
// constant thrust, a coast, and a second burn. The coast has no mass state, so the mass is
// linked from the first burn's end straight to the second burn's start. Maximise the final mass.
// With thrust high enough the optimum approaches the Hohmann transfer, whose total
// delta-v = c ln(m0 / mf) is a lower bound for every finite burn (docs/multi-phase.md).
#include <cmath>
#include <numbers>
#include <string>

#include "framework/errors.h"
#include "framework/problem_registry.h"

namespace {

using namespace lobatto;

// Polar coordinates: x = (r, theta, vr, vt[, m]); beta is the thrust's angle from the local horizontal.
struct Burn {
  double thrust = 0.1, exhaust_speed = 1.0;
  template <class T>
  void operator()(const T* x, const T* u, const T& /*t*/, T* dx) const {
    const T &r = x[0], &vr = x[2], &vt = x[3], &m = x[4];
    dx[0] = vr;
    dx[1] = vt / r;
    dx[2] = vt * vt / r - 1.0 / (r * r) + thrust / m * sin(u[0]);
    dx[3] = -vr * vt / r + thrust / m * cos(u[0]);
    dx[4] = T(-thrust / exhaust_speed);
  }
};

struct Coast {
  template <class T>
  void operator()(const T* x, const T* /*u*/, const T& /*t*/, T* dx) const {
    const T &r = x[0], &vr = x[2], &vt = x[3];
    dx[0] = vr;
    dx[1] = vt / r;
    dx[2] = vt * vt / r - 1.0 / (r * r);
    dx[3] = -vr * vt / r;
  }
};

std::vector<VariableSpec> orbit_states(double rf) {
  return {{"r", 0.5, 2 * rf}, {"theta", 0, 4 * std::numbers::pi}, {"vr", -1, 1}, {"vt", 0, 2}};
}

PhaseTrajectory straight_guess(std::string phase, double t0, double tf, std::vector<double> x0,
                               std::vector<double> xf, std::vector<double> u) {
  PhaseTrajectory g;
  g.name = std::move(phase);
  g.time = {t0, tf};
  g.states = {std::move(x0), std::move(xf)};
  g.controls = {u, u};
  return g;
}

Problem make_burn_coast_burn(const Settings& s) {
  const double rf = s.number("final_radius");
  Burn engine{s.number("thrust"), s.number("exhaust_speed")};
  // The guess: Hohmann's impulses spread over burns of their duration, half an ellipse between.
  const double a = (1 + rf) / 2, coast_time = std::numbers::pi * std::pow(a, 1.5);
  const double vp = std::sqrt(2 - 1 / a), va = std::sqrt(2 / rf - 1 / a), vc = std::sqrt(1 / rf);
  const double burn1 = (vp - 1) / engine.thrust, burn2 = (vc - va) / engine.thrust;
  const double m1 = 1 - engine.thrust / engine.exhaust_speed * burn1;
  const double m2 = m1 - engine.thrust / engine.exhaust_speed * burn2;
  const double th1 = burn1, th2 = th1 + std::numbers::pi, th3 = th2 + burn2 * vc / rf;

  auto with_mass = orbit_states(rf);
  with_mass.push_back({"m", 0.1, 1});
  Phase first("burn1", engine);
  first.states(with_mass)
      .controls({{"beta", -std::numbers::pi, std::numbers::pi}})
      .initial_time(0, 0)
      .final_time(0.01, 5, burn1)
      .initial({1, 0, 0, 1, 1})
      .guess(straight_guess("burn1", 0, burn1, {1, 0, 0, 1, 1}, {1, th1, 0, vp, m1}, {0}))
      .segments(10);
  Phase coast("coast", Coast{});
  coast.states(orbit_states(rf))
      .initial_time(0.01, 5, burn1)
      .final_time(1, 20, burn1 + coast_time)
      .guess(straight_guess("coast", burn1, burn1 + coast_time, {1, th1, 0, vp}, {rf, th2, 0, va}, {}))
      .segments(10);
  Phase second("burn2", engine);
  second.states(with_mass)
      .controls({{"beta", -std::numbers::pi, std::numbers::pi}})
      .initial_time(1, 20, burn1 + coast_time)
      .final_time(1, 25, burn1 + coast_time + burn2)
      .final_state("r", rf)
      .final_state("vr", 0)
      .final_state("vt", std::sqrt(1 / rf))
      .guess(straight_guess("burn2", burn1 + coast_time, burn1 + coast_time + burn2, {rf, th2, 0, va, m1},
                            {rf, th3, 0, vc, m2}, {0}))
      .segments(10);

  Problem p;
  p.add(std::move(first)).add(std::move(coast)).add(std::move(second));
  // Position, velocity and time are continuous at each junction; naming the states says that
  // the mass, which the coast lacks, is meant to be left out there.
  p.link_continuity("burn1", "coast", {"r", "theta", "vr", "vt"});
  p.link_continuity("coast", "burn2", {"r", "theta", "vr", "vt"});
  // The mass carries across the coast: burn1's final mass is burn2's initial mass.
  p.link("burn1", "burn2", "mass across the coast", 1,
         [](const auto* xa, const auto& /*ta*/, const auto* xb, const auto& /*tb*/, const auto* /*p*/,
            auto* out) { out[0] = xb[4] - xa[4]; },
         {0}, {0});
  p.maximize(final_value("burn2", "m"));
  return p;
}

ProblemInfo info() {
  ProblemInfo i;
  i.description = "burn, coast, burn: planar transfer from r = 1 to r = rf, maximise the final mass";
  i.settings = {
      {"final_radius", "1.5", "radius of the final circular orbit (initial: 1)",
       SettingDomain::interval(1.05, 3)},
      {"thrust", "0.1", "thrust (initial acceleration, canonical units)", SettingDomain::positive()},
      {"exhaust_speed", "1", "exhaust speed c (canonical units)", SettingDomain::positive()}};
  i.default_transcription = "gauss-lobatto-7";
  // Segments per phase: a coarse trapezoid mesh lands below Hohmann's bound (docs/multi-phase.md).
  i.default_segments = {{"trapezoid", {40, 40, 40}},
                        {"hermite-simpson", {20, 20, 20}},
                        {"gauss-lobatto-7", {10, 10, 10}},
                        {"radau", {10, 10, 10}}};
  i.make = make_burn_coast_burn;
  return i;
}

}  // namespace

LOBATTO_REGISTER_PROBLEM("burn-coast-burn", "three phases: burn, coast, burn between circular orbits", info);
