// Bryson-Denham: a double integrator that must turn around within x <= l; minimise
// (1/2) integral of u^2. For l <= 1/6 the optimum is J* = 4 / (9 l).
#include "framework/errors.h"
#include "framework/problem_registry.h"

namespace lobatto {
namespace {

Problem make_bryson_denham(const Settings& s) {
  const double l = s.number("limit");
  Phase phase("arc", [](const auto* x, const auto* u, const auto&, auto* dx) {
    dx[0] = x[1];
    dx[1] = u[0];
  });
  phase.states({{"x", -10, l}, {"v", -10, 10}})
      .controls({{"u", -100, 100}})
      .time(0.0, 1.0)
      .initial({0, 1})
      .final({0, -1})
      .path(
          "x limit", [](auto x, auto, auto) { return x[0]; }, -kInf, l)
      .integral_cost([](auto, auto u, auto) { return 0.5 * u[0] * u[0]; })
      .segments(30);
  Problem p;
  p.add(std::move(phase)).minimize(integral_costs_only());
  p.published_optimum(4.0 / (9.0 * l), "Bryson & Ho (1975), J* = 4/(9 l)");
  return p;
}

ProblemInfo info() {
  ProblemInfo i;
  i.description = "Bryson-Denham state-constrained double integrator (J* = 4/(9 l) = 4 for l = 1/9)";
  i.settings = {{"limit", "0.111111111111111111", "the bound l on x",
                 SettingDomain::interval(0, 1.0 / 6.0, SettingDomain::Ends::open_lower)
                     .shown_as("(0, 1/6]")
                     .because("the constrained-arc regime")}};
  i.make = make_bryson_denham;
  // MUMPS without its own scaling factorises this problem's KKT matrices faster, on every
  // transcription, in as many iterations (docs/solvers.md, Ipopt's options).
  i.solver_options = {{"ipopt", {{"mumps_scaling", "0"}}}};
  // The constrained arc's corners cost the trapezoid most: 200 segments for 1e-3.
  i.default_segments = {
      {"trapezoid", {200}}, {"hermite-simpson", {30}}, {"gauss-lobatto-7", {30}}, {"radau", {30}}};
  i.library = LibraryEntry{.relative = 1e-5, .relative_for = {{"trapezoid", 1e-3}}};
  return i;
}

}  // namespace

LOBATTO_REGISTER_PROBLEM("bryson-denham", "state-constrained double integrator, min integral u^2", info);

}  // namespace lobatto
