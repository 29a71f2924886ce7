// Bryson & Ho's orbit raising: maximise the final radius reached in a fixed time tf = 3.32
// with constant thrust of free direction, from the circular orbit r = 1 to a circular orbit.
#include "framework/errors.h"
#include "framework/problem_registry.h"

namespace lobatto {
namespace {

struct OrbitRaising {
  double thrust = 0.1405, mass_rate = 0.0749;
  template <class T>  // T is double, or a dual number for derivatives
  void operator()(const T* x, const T* u, const T& t, T* dx) const {
    const T &r = x[0], &vr = x[2], &vt = x[3];
    const T a = thrust / (1.0 - mass_rate * t);
    dx[0] = vr;
    dx[1] = vt / r;
    dx[2] = vt * vt / r - 1.0 / (r * r) + a * u[0];
    dx[3] = -vr * vt / r + a * u[1];
  }
};

Problem make_orbit_raising(const Settings& s) {
  Phase phase("transfer", OrbitRaising{});
  phase.states({{"r", 0.5, 5}, {"theta", -1, 20}, {"vr", -5, 5}, {"vt", -5, 5}})
      .controls({{"u1", -1.1, 1.1}, {"u2", -1.1, 1.1}})
      .time(0.0, s.number("tf"))
      .initial({1, 0, 0, 1})
      .path(
          "unit thrust", [](auto, auto u, auto) { return u[0] * u[0] + u[1] * u[1]; }, 1, 1)
      .final(
          "circular", [](auto x, auto) { return x[3] - 1.0 / sqrt(x[0]); }, 0, 0)
      .final_state("vr", 0)
      .segments(40);
  PhaseTrajectory guess;  // r grows, thrust along the velocity
  guess.name = "transfer";
  for (int k = 0; k <= 10; ++k) {
    const double t = s.number("tf") * k / 10.0, r = 1.0 + 0.5 * k / 10.0;
    guess.time.push_back(t);
    guess.states.push_back({r, t, 0.0, 1.0 / std::sqrt(r)});
    guess.controls.push_back({0.0, 1.0});
  }
  phase.guess(guess);
  Problem p;
  p.add(std::move(phase)).maximize(final_value("transfer", "r"));
  if (s.number("tf") == 3.32) p.published_optimum(1.52528, "Bryson & Ho (1975), r(tf) = 1.525");
  return p;
}

ProblemInfo info() {
  ProblemInfo i;
  i.description = "Bryson & Ho orbit raising: maximise r(tf), tf = 3.32 (published r_f = 1.52528)";
  i.settings = {{"tf", "3.32", "final time (canonical units)",
                 SettingDomain::interval(0, 1.0 / OrbitRaising{}.mass_rate, SettingDomain::Ends::open)
                     .because("the mass is spent at t = 1 / mass rate")}};
  i.make = make_orbit_raising;
  // MUMPS without its own scaling factorises this problem's KKT matrices faster, on every
  // transcription, in as many iterations (docs/solvers.md, Ipopt's options).
  i.solver_options = {{"ipopt", {{"mumps_scaling", "0"}}}};
  // r_f's published 6 digits: the trapezoid needs 100 segments for 2e-4.
  i.default_segments = {
      {"trapezoid", {100}}, {"hermite-simpson", {40}}, {"gauss-lobatto-7", {40}}, {"radau", {40}}};
  i.library = LibraryEntry{.relative = 1e-5, .relative_for = {{"trapezoid", 2e-4}}};
  return i;
}

}  // namespace

LOBATTO_REGISTER_PROBLEM("orbit-raising", "Bryson & Ho orbit raising, max final radius", info);

}  // namespace lobatto
