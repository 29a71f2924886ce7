// Cart-pole swing-up, as Dymos codes it (dymos/examples/cart_pole, after Kelly 2017): a cart of
// mass m1 on a rail carries a pole of mass m2 and length l, hanging down at theta = 0. Push the
// cart with a force F, |F| <= 20 N, |x| <= 2 m, from rest to x = 1 m with the pole upright
// (theta = pi) and at rest at t = 2 s, the force ending at zero; minimise the integral of F^2.
// (The equations are the code's, with the pole's mass m2 in theta''; benchmark-problems.md 14.)
#include <cmath>
#include <numbers>

#include "framework/errors.h"
#include "framework/problem_registry.h"

namespace lobatto {
namespace {

struct CartPole {
  double m1 = 1.0, m2 = 0.3, l = 0.5, g = 9.81;
  template <class T>
  void operator()(const T* x, const T* u, const T&, T* dx) const {
    const T &theta = x[1], &theta_dot = x[3], &F = u[0];
    const T s = sin(theta), c = cos(theta);
    const T det = m2 * l * c * c - l * (m1 + m2);
    const T push = F + m2 * l * theta_dot * theta_dot * s;
    dx[0] = x[2];
    dx[1] = theta_dot;
    dx[2] = (-m2 * l * g * s * c - l * push) / det;
    dx[3] = ((m1 + m2) * g * s + c * push) / det;
  }
};

Problem make_cart_pole(const Settings&) {
  Phase phase("swing-up", CartPole{});
  phase
      .states({{"x", -2, 2, 0, 0, "m"},
               {"theta", -10, 10, 0, 0, "rad"},
               {"x_dot", -20, 20, 0, 0, "m/s"},
               {"theta_dot", -50, 50, 0, 0, "rad/s"}})
      .controls({{"F", -20, 20, 0, 0, "N"}})
      .time(0, 2)
      .time_unit("s")
      .initial({0, 0, 0, 0})
      .final({1, std::numbers::pi, 0, 0})
      .final_control("F", 0)
      .integral_cost([](auto, auto u, auto) { return u[0] * u[0]; });
  Problem p;
  p.add(std::move(phase)).minimize(integral_costs_only());
  p.published_optimum(
      58.8839489745,
      "Dymos cart_pole test: 58.8839489745 with GaussLobatto order 3 on 40 segments (discrete, "
      "Dymos' scheme); not converged here (docs/library/cart-pole.md)");
  return p;
}

ProblemInfo info() {
  ProblemInfo i;
  i.description = "cart-pole swing-up (Dymos), min integral F^2, F(tf) = 0 (published 58.8839489745, HS 40)";
  i.make = make_cart_pole;
  // Not in the library: its converged optimum is not established (docs/library/cart-pole.md).
  i.default_segments = {
      {"trapezoid", {40}}, {"hermite-simpson", {40}}, {"gauss-lobatto-7", {40}}, {"radau", {40}}};
  return i;
}

}  // namespace

LOBATTO_REGISTER_PROBLEM("cart-pole", "cart-pole swing-up, min integral of F^2, force ending at zero", info);

}  // namespace lobatto
