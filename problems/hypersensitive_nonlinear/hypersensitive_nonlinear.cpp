// Rao & Mease's hyper-sensitive problem, nonlinear form, in PSOPT's statement
// (examples/hypersensitive):
//   minimise (1/2) integral_0^tf (x^2 + u^2) dt,  x' = -x^3 + u,  x(0) = 1.5,  x(tf) = 1,  tf = 50.
// The optimum leaves x(0) within about a unit of time, rests near x = u = 0 for most of the
// horizon and climbs to x(tf) in the last unit: two boundary layers, which the mesh grading
// below resolves. PSOPT reports J = 1.330826 from 50 Legendre nodes; the converged optimum is
// J = 1.330806905 (docs/library/hypersensitive-nonlinear.md), which the library compares with.
#include <cmath>

#include "framework/errors.h"
#include "framework/problem_registry.h"

namespace lobatto {
namespace {

Problem make_hypersensitive(const Settings& s) {
  const double tf = 50.0, a = s.number("grading");
  Phase phase(
      "arc", [](const auto* x, const auto* u, const auto&, auto* dx) { dx[0] = -x[0] * x[0] * x[0] + u[0]; });
  phase.states({{"x", -50, 50}})
      .controls({{"u", -50, 50}})
      .time(0.0, tf)
      .initial({1.5})
      .final({1.0})
      .integral_cost([](auto x, auto u, auto) { return 0.5 * (x[0] * x[0] + u[0] * u[0]); });
  // Segments crowd towards both ends: s -> (1 + tanh(a (2s - 1)) / tanh(a)) / 2. The grading stays
  // in force when the solve sets the default segments of each transcription.
  if (a > 0)
    phase.mesh_grading([a](double f) { return 0.5 * (1.0 + std::tanh(a * (2.0 * f - 1.0)) / std::tanh(a)); });
  phase.segments(40);
  PhaseTrajectory guess;  // down to rest within a unit of time, back up in the last unit
  guess.name = "arc";
  guess.time = {0.0, 1.0, tf - 1.0, tf};
  guess.states = {{1.5}, {0.0}, {0.0}, {1.0}};
  guess.controls = {{0.0}, {0.0}, {0.0}, {1.0}};
  phase.guess(guess);
  Problem p;
  p.add(std::move(phase)).minimize(integral_costs_only());
  p.published_optimum(1.330806904943,
                      "converged J (gauss-lobatto-7 and radau on 40-160 graded segments agree to 1e-12); "
                      "PSOPT's 1.330826 is its 50-node pseudospectral value, 1.4e-5 above");
  return p;
}

ProblemInfo info() {
  ProblemInfo i;
  i.description = "Rao & Mease hyper-sensitive problem, x' = -x^3 + u, tf = 50 (PSOPT J = 1.330826)";
  i.settings = {{"grading", "3", "strength a of the tanh mesh grading towards both ends (0: uniform)",
                 SettingDomain::interval(0, 20)}};
  i.make = make_hypersensitive;
  // On the tanh-graded mesh (a = 3) gauss-lobatto-7 is converged to 2e-11 on 20 segments and radau
  // to 5e-11 on 40; Hermite-Simpson needs 80 for 1e-6 and the second-order trapezoid 400 for 1.3e-4.
  i.default_segments = {
      {"trapezoid", {400}}, {"hermite-simpson", {80}}, {"gauss-lobatto-7", {20}}, {"radau", {40}}};
  i.library = LibraryEntry{
      .relative = 1e-10, .relative_for = {{"radau", 2e-10}, {"hermite-simpson", 3e-6}, {"trapezoid", 4e-4}}};
  return i;
}

}  // namespace

LOBATTO_REGISTER_PROBLEM("hypersensitive-nonlinear", "Rao & Mease hyper-sensitive problem, boundary layers",
                         info);

}  // namespace lobatto
