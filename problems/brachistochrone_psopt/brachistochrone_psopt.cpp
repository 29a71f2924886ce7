// The brachistochrone in PSOPT's form (examples/brachistochrone, "brac1"): y points down, g = 9.8,
// the bead starts at rest at the origin and must reach x = y = 2 in least time; theta is the
// wire's angle from the downward vertical.
//   x' = v sin(theta),  y' = v cos(theta),  v' = g cos(theta)
//   x(0) = y(0) = v(0) = 0,  x(tf) = y(tf) = 2,  minimise tf.
// The optimum is a cycloid through (2, 2): tf = 0.824759143157 s (analytic).
#include "framework/errors.h"
#include "framework/problem_registry.h"

namespace lobatto {
namespace {

struct Brac1 {
  double g = 9.8;
  template <class T>
  void operator()(const T* x, const T* u, const T&, T* dx) const {
    const T& v = x[2];
    dx[0] = v * sin(u[0]);
    dx[1] = v * cos(u[0]);
    dx[2] = g * cos(u[0]);
  }
};

Problem make_brachistochrone_psopt(const Settings&) {
  Phase phase("descent", Brac1{});
  phase.states({{"x", 0, 10}, {"y", 0, 10}, {"v", 0, 20}})
      .controls({{"theta", 0, M_PI}})
      .initial_time(0, 0)
      .final_time(0.1, 10, 1.0)
      .initial({0, 0, 0})
      .final({2, 2, kFree})
      .segments(20);
  PhaseTrajectory guess;  // a straight slide, the wire turning from vertical to horizontal
  guess.name = "descent";
  guess.time = {0.0, 1.0};
  guess.states = {{0, 0, 0}, {2, 2, 6}};
  guess.controls = {{0.1}, {1.6}};
  phase.guess(guess);
  Problem p;
  p.add(std::move(phase)).minimize(final_time("descent"));
  p.published_optimum(0.824759143157, "PSOPT brac1, analytic cycloid time tf = 0.824759143157 s");
  return p;
}

ProblemInfo info() {
  ProblemInfo i;
  i.description = "PSOPT brac1 brachistochrone, y down, g = 9.8, to (2, 2) (analytic tf = 0.824759143157 s)";
  i.make = make_brachistochrone_psopt;
  // The seventh- and fifth-order schemes meet tf to Ipopt's tolerance (~1e-9) on 10 segments;
  // Hermite-Simpson's fourth order needs 20 for 1e-8, the trapezoid's second order 60 for 2e-5.
  i.default_segments = {
      {"trapezoid", {60}}, {"hermite-simpson", {20}}, {"gauss-lobatto-7", {10}}, {"radau", {10}}};
  i.library =
      LibraryEntry{.relative = 5e-9, .relative_for = {{"hermite-simpson", 3e-8}, {"trapezoid", 5e-5}}};
  return i;
}

}  // namespace

LOBATTO_REGISTER_PROBLEM("brachistochrone-psopt", "PSOPT brac1 brachistochrone, min time to (2, 2)", info);

}  // namespace lobatto
