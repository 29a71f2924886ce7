// Schwartz's two-phase problem (PSOPT examples document, Table 2, after Rutquist & Edvall's
// PROPT): the same dynamics in both phases,
//   x1' = x2,  x2' = u - 0.1 (1 + 2 x1^2) x2,  x(0) = (1, 1),
// phase 1 on t in [0, 1] outside the ellipse 1 - 9 (x1 - 1)^2 - ((x2 - 0.4) / 0.3)^2 <= 0, with
// x2 >= -0.8 and |u| <= 1; phase 2 on t in [1, 2.9] with x2 >= -10 and |u| <= 50; in both
// -20 <= x1 <= 10, x2 <= 10. The phases meet with x1, x2 and time continuous. Minimise
// 5 x1(tf)^2 + x2(tf)^2 at the end of phase 2: J* = 0 (the origin is reachable).
#include "framework/errors.h"
#include "framework/problem_registry.h"

namespace lobatto {
namespace {

struct Schwartz {
  template <class T>
  void operator()(const T* x, const T* u, const T&, T* dx) const {
    dx[0] = x[1];
    dx[1] = u[0] - 0.1 * (1.0 + 2.0 * x[0] * x[0]) * x[1];
  }
};

Problem make_schwartz(const Settings&) {
  Phase one("phase1", Schwartz{});
  one.states({{"x1", -20, 10}, {"x2", -0.8, 10}})
      .controls({{"u", -1, 1}})
      .time(0.0, 1.0)
      .initial({1, 1})
      .path(
          "outside the ellipse",
          [](auto x, auto, auto) {
            const auto d = (x[1] - 0.4) / 0.3;
            return 1.0 - 9.0 * (x[0] - 1.0) * (x[0] - 1.0) - d * d;
          },
          -kInf, 0)
      .segments(20);
  Phase two("phase2", Schwartz{});
  two.states({{"x1", -20, 10}, {"x2", -10, 10}}).controls({{"u", -50, 50}}).time(1.0, 2.9).segments(20);
  PhaseTrajectory g1;  // over the top of the ellipse, then back towards the origin
  g1.name = "phase1";
  g1.time = {0.0, 1.0};
  g1.states = {{1.0, 1.0}, {1.5, -0.5}};
  g1.controls = {{-1.0}, {-1.0}};
  one.guess(g1);
  PhaseTrajectory g2;
  g2.name = "phase2";
  g2.time = {1.0, 2.9};
  g2.states = {{1.5, -0.5}, {0.0, 0.0}};
  g2.controls = {{0.0}, {0.0}};
  two.guess(g2);
  Problem p;
  p.add(std::move(one)).add(std::move(two));
  p.link_continuity("phase1", "phase2");
  p.minimize(endpoint_objective("5 x1(tf)^2 + x2(tf)^2", [](const auto& e) {
    const auto* x = e.final_state(1);
    return 5.0 * x[0] * x[0] + x[1] * x[1];
  }));
  p.published_optimum(0.0, "PSOPT examples, Table 2 (Rutquist & Edvall): J* = 0 (PSOPT 3.1e-16)");
  return p;
}

ProblemInfo info() {
  ProblemInfo i;
  i.description = "Schwartz two-phase problem: drive x to the origin around an ellipse (J* = 0)";
  i.make = make_schwartz;
  // MUMPS without its own scaling factorises this problem's KKT matrices faster, on every
  // transcription, in as many iterations (docs/solvers.md, Ipopt's options).
  i.solver_options = {{"ipopt", {{"mumps_scaling", "0"}}}};
  i.default_segments = {{"trapezoid", {20, 20}},
                        {"hermite-simpson", {20, 20}},
                        {"gauss-lobatto-7", {20, 20}},
                        {"radau", {20, 20}}};
  // Every scheme ends within 1e-9 of the origin (J ~ 1e-19): J < 1e-14 is |x(tf)| < 1e-7.
  i.library = LibraryEntry{.absolute = 1e-14};
  return i;
}

}  // namespace

LOBATTO_REGISTER_PROBLEM("schwartz-two-phase", "Schwartz two-phase problem, min 5 x1(tf)^2 + x2(tf)^2", info);

}  // namespace lobatto
