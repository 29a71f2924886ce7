// The brachistochrone in the Bryson & Ho / Dymos form: a bead slides from (0, 10) to x = 10,
// y = 5 under gravity in least time; theta is the wire's angle from the downward vertical.
#include "framework/errors.h"
#include "framework/problem_registry.h"

namespace lobatto {
namespace {

struct Brachistochrone {
  double g = 9.80665;
  template <class T>
  void operator()(const T* x, const T* u, const T&, T* dx) const {
    const T& v = x[2];
    dx[0] = v * sin(u[0]);
    dx[1] = -v * cos(u[0]);
    dx[2] = g * cos(u[0]);
  }
};

Problem make_brachistochrone(const Settings& s) {
  Brachistochrone dyn;
  dyn.g = s.number("g");
  Phase phase("descent", dyn);
  phase.states({{"x", 0, 10}, {"y", 0, 10}, {"v", 0, 100}})
      .controls({{"theta", 0, M_PI}})
      .initial_time(0, 0)
      .final_time(0.5, 10, 2.0)
      .initial({0, 10, 0})
      .final({10, 5, kFree})
      .segments(20);
  PhaseTrajectory guess;
  guess.name = "descent";
  guess.time = {0.0, 2.0};
  guess.states = {{0, 10, 0}, {10, 5, 9.9}};
  guess.controls = {{0.05}, {1.7}};
  phase.guess(guess);
  Problem p;
  p.add(std::move(phase)).minimize(final_time("descent"));
  if (dyn.g == 9.80665) p.published_optimum(1.80160, "Dymos brachistochrone, tf = 1.8016 s");
  return p;
}

ProblemInfo info() {
  ProblemInfo i;
  i.description = "brachistochrone, minimum time from (0,10) to x=10, y=5 (published tf = 1.80160 s)";
  i.settings = {{"g", "9.80665", "gravitational acceleration, m/s^2", SettingDomain::positive()}};
  i.make = make_brachistochrone;
  // The trapezoid's second order needs three times the segments for t_f's published 6 digits.
  i.default_segments = {
      {"trapezoid", {60}}, {"hermite-simpson", {20}}, {"gauss-lobatto-7", {20}}, {"radau", {20}}};
  i.library = LibraryEntry{.relative = 1e-5, .relative_for = {{"trapezoid", 1e-4}}};
  return i;
}

}  // namespace

LOBATTO_REGISTER_PROBLEM("brachistochrone", "minimum-time bead on a wire, free final time", info);

}  // namespace lobatto
