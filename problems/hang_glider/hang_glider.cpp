// The hang glider of COPS 3.0 (Bulirsch et al. 1993; COPSBenchmark.jl
// ext/COPSBenchmarkJuMP/glider.jl): fly as far as possible through a thermal updraft from
// y = 1000 m to y = 900 m, the velocity the same at both ends; final time free.
//   x' = vx,  y' = vy,  vx' = (-L w/v - D vx/v) / m,  vy' = (L vx/v - D w/v) / m - g,
//   u_a = u_c (1 - r) exp(-r), r = (x/r0 - 2.5)^2, w = vy - u_a, v = sqrt(vx^2 + w^2),
//   D = (c0 + c1 cL^2) rho S v^2 / 2, L = cL rho S v^2 / 2, 0 <= cL <= 1.4.
// COPS' constants (PSOPT's glider is PROPT's variant: g = 9.80665, other end velocities).
#include "framework/errors.h"
#include "framework/problem_registry.h"

namespace lobatto {
namespace {

struct HangGlider {
  double u_c = 2.5, r0 = 100.0, m = 100.0, g = 9.81, c0 = 0.034, c1 = 0.069662, S = 14.0, rho = 1.13;
  template <class T>
  void operator()(const T* x, const T* u, const T&, T* dx) const {
    const T &vx = x[2], &vy = x[3], &cL = u[0];
    const T r = (x[0] / r0 - 2.5) * (x[0] / r0 - 2.5);
    const T u_a = u_c * (1.0 - r) * exp(-r);
    const T w = vy - u_a;
    const T v = sqrt(vx * vx + w * w);
    const T D = 0.5 * (c0 + c1 * cL * cL) * rho * S * v * v;
    const T L = 0.5 * cL * rho * S * v * v;
    dx[0] = vx;
    dx[1] = vy;
    dx[2] = (-L * w / v - D * vx / v) / m;
    dx[3] = (L * vx / v - D * w / v) / m - g;
  }
};

Problem make_hang_glider(const Settings&) {
  const double x_0 = 0.0, y_0 = 1000.0, y_f = 900.0, vx_0 = 13.23, vx_f = 13.23, vy_0 = -1.288, vy_f = -1.288;
  Phase phase("glide", HangGlider{});
  phase
      .states({{"x", 0.0, 2000.0, 0, 0, "m"},
               {"y", 0.0, 2000.0, 0, 0, "m"},
               {"vx", 0.0, 50.0, 0, 0, "m/s"},
               {"vy", -50.0, 50.0, 0, 0, "m/s"}})
      .controls({{"cL", 0.0, 1.4}})
      .time_unit("s")
      .initial_time(0, 0)
      // At about vx_0, 1250 m take ~100 s; the sink rate limits the flight to a few minutes.
      .final_time(10.0, 200.0, 100.0)
      .initial({x_0, y_0, vx_0, vy_0})
      .final({kFree, y_f, vx_f, vy_f})
      .segments(100);
  // Default guess: steady flight at vx_0, vy from the mean descent, cL mid-range.
  PhaseTrajectory guess;
  guess.name = "glide";
  guess.time = {0.0, 100.0};
  guess.states = {{x_0, y_0, vx_0, vy_0}, {vx_0 * 100.0, y_f, vx_f, vy_f}};
  guess.controls = {{0.7}, {0.7}};
  phase.guess(guess);
  Problem p;
  p.add(std::move(phase)).maximize(final_value("glide", "x"));
  p.published_optimum(1255.05, "COPS 3.0 glider, x(tf) = 1.25505e3 m (trapezoid, nh = 100)");
  return p;
}

ProblemInfo info() {
  ProblemInfo i;
  i.description =
      "COPS hang glider through a thermal: maximise x(tf), free tf (published 1255.05 m, nh = 100)";
  i.make = make_hang_glider;
  // The trapezoid on COPS' nh = 100, against COPS' discrete 1255.05: lobatto's auto-scaled solve
  // ends on a neighbouring discrete optimum, 1254.61 (--scaling none: 1255.0586). The others
  // are held to the converged 1247.9876 (docs/library/hang-glider.md), about 3x their errors.
  // Coarser meshes find spurious optima (hermite-simpson 50: 1491.6, gauss-lobatto-7 30: 1313.2,
  // 15: x on its bound 2000).
  i.default_segments = {
      {"trapezoid", {100}}, {"hermite-simpson", {100}}, {"gauss-lobatto-7", {60}}, {"radau", {30}}};
  i.library = LibraryEntry{
      .relative = 6e-6,
      .relative_for = {{"trapezoid", 1e-3}, {"hermite-simpson", 2e-3}, {"gauss-lobatto-7", 1e-6}},
      .reference_for = {
          {"hermite-simpson", 1247.9876}, {"gauss-lobatto-7", 1247.9876}, {"radau", 1247.9876}}};
  return i;
}

}  // namespace

LOBATTO_REGISTER_PROBLEM("hang-glider", "COPS hang glider in a thermal, max range, free final time", info);

}  // namespace lobatto
