// Sakawa's free-flying robot (Sakawa 1999; Betts 2010, "Practical Methods for Optimal Control",
// example 8.45 of the third edition; the statement of smdogroup/amigo's free_flying_robot): a
// planar robot with two thrusters steers from rest at (-10, -10), heading pi/2, to rest at the
// origin in tf = 12, minimising the fuel spent. Each thrust is split into non-negative parts,
// T1 = u1 - u2 and T2 = u3 - u4:
//   y1' = y4,  y2' = y5,  y3' = y6,
//   y4' = (T1 + T2) cos y3,  y5' = (T1 + T2) sin y3,  y6' = alpha T1 - beta T2,  alpha = beta = 0.2,
//   u_k >= 0,  u1 + u2 <= 1,  u3 + u4 <= 1,
//   y(0) = (-10, -10, pi/2, 0, 0, 0),  y(12) = 0;   minimise integral_0^12 (u1 + u2 + u3 + u4) dt.
// The optimal thrusts are bang-bang.
#include <numbers>

#include "framework/errors.h"
#include "framework/problem_registry.h"

namespace lobatto {
namespace {

constexpr double alpha = 0.2, beta = 0.2, tf = 12.0;

Problem make_free_flying_robot(const Settings&) {
  Phase phase("flight", [](const auto* y, const auto* u, const auto&, auto* dy) {
    const auto T1 = u[0] - u[1], T2 = u[2] - u[3];
    dy[0] = y[3];
    dy[1] = y[4];
    dy[2] = y[5];
    dy[3] = (T1 + T2) * cos(y[2]);
    dy[4] = (T1 + T2) * sin(y[2]);
    dy[5] = alpha * T1 - beta * T2;
  });
  // The state bounds only keep the variables finite; none is active.
  phase
      .states(
          {{"y1", -20, 20}, {"y2", -20, 20}, {"y3", -10, 10}, {"y4", -5, 5}, {"y5", -5, 5}, {"y6", -5, 5}})
      .controls({{"u1", 0, 1}, {"u2", 0, 1}, {"u3", 0, 1}, {"u4", 0, 1}})
      .time(0.0, tf)
      .initial({-10, -10, std::numbers::pi / 2, 0, 0, 0})
      .final({0, 0, 0, 0, 0, 0})
      .path(
          "u1 + u2", [](auto, auto u, auto) { return u[0] + u[1]; }, -kInf, 1)
      .path(
          "u3 + u4", [](auto, auto u, auto) { return u[2] + u[3]; }, -kInf, 1)
      .integral_cost([](auto, auto u, auto) { return u[0] + u[1] + u[2] + u[3]; })
      .segments(60);
  Problem p;
  p.add(std::move(phase)).minimize(integral_costs_only());
  p.published_optimum(
      7.91014,
      "converged here (docs/library/free-flying-robot.md): 7.91014 +- 1e-5, hermite-simpson "
      "3200 segments 7.9101443 (extrapolated 7.910141), gauss-lobatto-7 400 7.9101435, "
      "trapezoid 3200 Richardson 7.910146; the literature value (Betts; unverified) is 7.910");
  return p;
}

ProblemInfo info() {
  ProblemInfo i;
  i.description = "Sakawa's free-flying robot, minimum fuel in tf = 12 (Betts 8.45; literature 7.910)";
  i.make = make_free_flying_robot;
  // MUMPS without its own scaling factorises this problem's KKT matrices faster, on every
  // transcription, in as many iterations (docs/solvers.md, Ipopt's options).
  i.solver_options = {{"ipopt", {{"mumps_scaling", "0"}}}};
  // Bang-bang thrusts: the switches, not the arcs, limit the accuracy (about 3e-5 on these meshes).
  i.default_segments = {
      {"trapezoid", {400}}, {"hermite-simpson", {200}}, {"gauss-lobatto-7", {60}}, {"radau", {60}}};
  // The trapezoid smears each switch over a segment of 0.03: 9e-5 on 400 segments.
  i.library = LibraryEntry{.relative = 1e-4, .relative_for = {{"trapezoid", 3e-4}}};
  return i;
}

}  // namespace

LOBATTO_REGISTER_PROBLEM("free-flying-robot", "Sakawa's free-flying robot, min fuel, tf = 12", info);

}  // namespace lobatto
