// Van der Pol oscillator, Balsa-Canto, Banga, Alonso & Vassiliadis (2002), case 6.1, as in
// TOMLAB PROPT's "Van der Pol Oscillator" example:
//   x1' = (1 - x2^2) x1 - x2 + u,  x2' = x1,  x3' = x1^2 + x2^2 + u^2,  -0.3 <= u <= 1,
//   x(0) = (0, 1, 0),  tf = 5,  final state free;  minimise x3(tf).
// PROPT reports x3(5) = 2.867259538 with 60 collocation points; the converged optimum is
// x3(5) = 2.867261045 (docs/library/van-der-pol.md), which the library compares with.
#include "framework/errors.h"
#include "framework/problem_registry.h"

namespace lobatto {
namespace {

struct VanDerPol {
  template <class T>
  void operator()(const T* x, const T* u, const T&, T* dx) const {
    dx[0] = (1.0 - x[1] * x[1]) * x[0] - x[1] + u[0];
    dx[1] = x[0];
    dx[2] = x[0] * x[0] + x[1] * x[1] + u[0] * u[0];
  }
};

Problem make_van_der_pol(const Settings&) {
  Phase phase("oscillator", VanDerPol{});
  phase.states({{"x1", -10, 10}, {"x2", -10, 10}, {"x3", 0, 100}})
      .controls({{"u", -0.3, 1.0}})
      .time(0.0, 5.0)
      .initial({0, 1, 0})
      .segments(20);
  Problem p;
  p.add(std::move(phase)).minimize(final_value("oscillator", "x3"));
  p.published_optimum(2.867261045,
                      "converged x3(5) (radau and gauss-lobatto-7, 320 segments, Ipopt tol 1e-12, agree to "
                      "3e-10); TOMLAB PROPT's 2.867259538 (60 collocation points) is 1.5e-6 below");
  return p;
}

ProblemInfo info() {
  ProblemInfo i;
  i.description = "Van der Pol oscillator, Balsa-Canto et al. (2002) case 6.1 (PROPT x3(5) = 2.867259538)";
  i.make = make_van_der_pol;
  // The control leaves its bound u = -0.3 at a corner, so the schemes converge slowly, and at
  // Ipopt's default tol (1e-8, scaled) x3(5) carries NLP errors of 1e-6 to 1e-5 on fine meshes,
  // more than the mesh's: this problem asks for tol = 1e-10 (docs/library/van-der-pol.md).
  i.solver_options = {{"ipopt", {{"tol", "1e-10"}}}};
  i.default_segments = {
      {"trapezoid", {400}}, {"hermite-simpson", {80}}, {"gauss-lobatto-7", {80}}, {"radau", {80}}};
  // Three times the measured errors; Hermite-Simpson's mesh error is 2.1e-6, the trapezoid's 4.7e-5.
  i.library =
      LibraryEntry{.relative = 3e-7, .relative_for = {{"trapezoid", 1.5e-4}, {"hermite-simpson", 6e-6}}};
  return i;
}

}  // namespace

LOBATTO_REGISTER_PROBLEM("van-der-pol", "Van der Pol oscillator, bounded control, min integral of x^2 + u^2",
                         info);

}  // namespace lobatto
