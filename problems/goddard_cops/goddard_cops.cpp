// The Goddard rocket in the COPS form (Dolan, More & Munson, COPS 3.0, problem "rocket";
// COPSBenchmark.jl ext/COPSBenchmarkJuMP/rocket.jl): a vertical ascent with drag that decays
// with altitude and gravity that falls off with it; maximise the final altitude h(tf), all
// propellant spent (m(tf) = m_c m0), final time free.
//   h' = v,  v' = (T - D - m g) / m,  m' = -T / c,
//   D = D_c v^2 exp(-h_c (h - h0) / h0),  g = g0 (h0 / h)^2,
//   h >= h0, v >= 0, m_f <= m <= m0, 0 <= T <= T_max;  h(0) = h0, v(0) = v0, m(0) = m0, m(tf) = m_f.
// Not the PSOPT / PROPT variant, whose drag exp(-h_c h) drops the (h - h0) / h0: with h >= 1 that
// is a factor e^500 less drag, and h(tf) = 1.025336 instead.
#include "framework/errors.h"
#include "framework/problem_registry.h"
#include "framework/propagate.h"

namespace lobatto {
namespace {

struct GoddardCops {
  // Scaled units: h0 = m0 = g0 = 1.
  double h0 = 1.0, v0 = 0.0, m0 = 1.0, g0 = 1.0, T_c = 3.5, h_c = 500.0, v_c = 620.0, m_c = 0.6;
  double c = 0.5 * std::sqrt(g0 * h0), D_c = 0.5 * v_c * m0 / g0, T_max = T_c * m0 * g0, m_f = m_c * m0;
  template <class T>
  void operator()(const T* x, const T* u, const T&, T* dx) const {
    const T &h = x[0], &v = x[1], &m = x[2];
    const T D = D_c * v * v * exp(-h_c * (h - h0) / h0);
    const T g = g0 * (h0 / h) * (h0 / h);
    dx[0] = v;
    dx[1] = (u[0] - D - m * g) / m;
    dx[2] = -u[0] / c;
  }
};

Problem make_goddard_cops(const Settings&) {
  const GoddardCops r;
  Phase phase("ascent", r);
  // Upper bounds well above the optimum's (h ~ 1.013, v ~ 0.13): only there to keep the solve sane.
  phase.states({{"h", r.h0, 2.0}, {"v", 0.0, 1.0}, {"m", r.m_f, r.m0}})
      .controls({{"T", 0.0, r.T_max}})
      .initial_time(0, 0)
      // Full thrust spends the propellant in (m0 - m_f) c / T_max = 0.057; the optimum is ~0.2.
      .final_time(0.05, 1.0, 0.2)
      .initial({r.h0, r.v0, r.m0})
      .final({kFree, kFree, r.m_f})
      .segments(400);
  // Default guess, propagated: full thrust, then a rising reduced thrust (roughly the singular
  // arc's) until the propellant is spent, then a coast to t = 0.2.
  Problem model;
  model.add(Phase("ascent", r).states({{"h"}, {"v"}, {"m"}}).controls({{"T"}}));
  const PhaseTrajectory guess =
      propagate(model, 0, {}, {r.h0, r.v0, r.m0}, 0.0, 0.2, [r](double t, const std::vector<double>& x) {
        const double thrust = t < 0.023 ? r.T_max : 2.1 + 16.0 * (t - 0.023);
        return std::vector<double>{x[2] > r.m_f ? thrust : 0.0};
      });
  phase.guess(guess);
  Problem p;
  p.add(std::move(phase)).maximize(final_value("ascent", "h"));
  p.published_optimum(1.01283, "COPS 3.0 rocket, h(tf) = 1.01283 (trapezoid, nh = 400)");
  return p;
}

ProblemInfo info() {
  ProblemInfo i;
  i.description =
      "Goddard rocket, COPS form: maximise h(tf), free tf (published 1.01283, trapezoid nh = 400)";
  i.make = make_goddard_cops;
  // The trapezoid on COPS' nh = 400. The thrust has a singular arc, on which the higher-order
  // schemes chatter and overshoot the converged h(tf) = 1.0128369 on coarse meshes (radau 50:
  // +5e-6), and Ipopt's tol 1e-8 stops ~1e-6 short on this flat optimum: the bound is 3x the
  // largest error, against the published value's 6 digits (its own error is ~7e-6).
  i.default_segments = {
      {"trapezoid", {400}}, {"hermite-simpson", {400}}, {"gauss-lobatto-7", {200}}, {"radau", {100}}};
  // radau's 100 segments still chatter (error 8.3e-6); finer meshes pass 0.5 s.
  i.library = LibraryEntry{.relative = 1.5e-5, .relative_for = {{"radau", 2.5e-5}}};
  return i;
}

}  // namespace

LOBATTO_REGISTER_PROBLEM("goddard-cops", "Goddard rocket (COPS), max final altitude, free final time", info);

}  // namespace lobatto
