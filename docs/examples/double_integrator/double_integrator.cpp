// A cart on a rail (x'' = u) moves a distance L from rest to rest. Time costs as much as
// control effort: minimise J = T + (1/2) integral of u^2 dt, with T free and the speed limited,
// |v| <= vmax. When the limit is reached (L >= (4 sqrt 2 / 3) vmax^2) the optimum accelerates
// for tau = sqrt 2 vmax with u falling linearly to 0, cruises at vmax, and brakes symmetrically:
//   J* = L / vmax + (4 sqrt 2 / 3) vmax,   T* = L / vmax + (2 sqrt 2 / 3) vmax.
// (docs/tutorial.md derives it.)
#include <cmath>
#include <string>

#include "framework/errors.h"
#include "framework/problem_registry.h"

namespace {

using namespace lobatto;

// The dynamics: x' = v, v' = u. Templated on the scalar type T (double, or a dual number
// when lobatto differentiates it).
struct Cart {
  template <class T>
  void operator()(const T* x, const T* u, const T& /*t*/, T* dx) const {
    dx[0] = x[1];
    dx[1] = u[0];
  }
};

double optimum(double L, double vmax) { return L / vmax + 4.0 * std::sqrt(2.0) / 3.0 * vmax; }

Problem make_double_integrator(const Settings& s) {
  const double L = s.number("distance"), vmax = s.number("vmax");

  Phase phase("move", Cart{});
  phase.states({{"x", -L, 2 * L}, {"v", -2 * vmax, 2 * vmax}})
      .controls({{"u", -10, 10}})
      .initial_time(0, 0)
      .final_time(0.1, 100, L / vmax)  // free final time: bounds, then a guess
      .initial({0, 0})
      .final({L, 0})
      .path(
          "speed limit", [](auto x, auto, auto) { return x[1]; }, -vmax, vmax)
      .integral_cost([](auto, auto u, auto) { return 0.5 * u[0] * u[0]; })
      .segments(40);

  Problem p;
  p.add(std::move(phase)).minimize(final_time("move"));  // J = T + the integral cost
  p.published_optimum(optimum(L, vmax), "closed form, J* = L/vmax + (4 sqrt 2/3) vmax");
  return p;
}

ProblemInfo info() {
  ProblemInfo i;
  i.description = "double integrator, min T + (1/2) int u^2, |v| <= vmax (J* = 4 + 4 sqrt2/3 = 5.885618)";
  i.settings = {{"distance", "4", "distance L to travel, rest to rest", SettingDomain::positive()},
                {"vmax", "1", "speed limit", SettingDomain::positive()}};
  // Checked with the settings' own domains before make() is called.
  i.relations = {{"distance must be at least (4 sqrt 2 / 3) vmax^2 (so that the speed limit is reached)",
                  {"distance", "vmax"},
                  [](const Settings& s) {
                    return s.number("distance") >=
                           4.0 * std::sqrt(2.0) / 3.0 * s.number("vmax") * s.number("vmax");
                  }}};
  i.make = make_double_integrator;
  return i;
}

}  // namespace

LOBATTO_REGISTER_PROBLEM("double-integrator", "rest-to-rest cart, free final time, speed limit", info);
