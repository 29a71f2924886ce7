// A value or derivative that is not finite is named by its row and variable: the diagnostic for a
// back end's "invalid number". The case is a square root's derivative at 0 (the launch problem's
// norm of the relative velocity at lift-off in issue 28, reduced to one state).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "driver/solve.h"
#include "framework/problem.h"
#include "transcriptions/collocation_nlp.h"

using namespace lobatto;

namespace {

// x' = sqrt(x) from x(0) = 0: the dynamics' derivative by x is infinite at the start.
Problem square_root_growth() {
  Phase ph("climb", [](const auto* x, const auto* u, const auto&, auto* dx) { dx[0] = sqrt(x[0]) + u[0]; });
  ph.states({{"x", 0.0, 10.0}}).controls({{"u", -1.0, 1.0}}).time(0.0, 1.0).segments(4).initial({0.0});
  ph.integral_cost([](const auto*, const auto* u, const auto&) { return u[0] * u[0]; });
  Problem pr;
  pr.add(ph);
  return pr;
}

bool any_named(const std::vector<NonFinite>& v, const std::string& part) {
  for (const auto& e : v)
    if (e.name.find(part) != std::string::npos) return true;
  return false;
}

}  // namespace

TEST(NonFinite, AnInfiniteDerivativeIsNamedByItsRowAndVariable) {
  const Problem pr = square_root_growth();
  CollocationNlp nlp(pr, hermite_simpson_scheme());
  const std::vector<double> x0 = nlp.initial_point();
  const auto found = non_finite_values(nlp, x0, 5);
  ASSERT_FALSE(found.empty());
  EXPECT_TRUE(any_named(found, "Jacobian of 'climb: defect of x in segment 0") &&
              any_named(found, "by 'climb: x at point 0'"))
      << found.front().name;
  // docs/scaling-and-diagnostics.md shows this first entry.
  EXPECT_EQ(found.front().name, "Jacobian of 'climb: defect of x in segment 0' by 'climb: x at point 0'");
  EXPECT_EQ(found.front().value, -INFINITY);
  for (const auto& e : found) EXPECT_FALSE(std::isfinite(e.value)) << e.name;
  EXPECT_LE(found.size(), 5u);
  // Away from 0 everything is finite.
  std::vector<double> x1 = x0;
  for (int i = 0; i < nlp.num_variables(); ++i)
    if (nlp.variable_name(i).find(": x at point") != std::string::npos) x1[i] = 0.5;
  EXPECT_TRUE(non_finite_values(nlp, x1, 5).empty());
}

TEST(NonFinite, AFailedSolveReportsWhereTheValuesAreNotFinite) {
  SolveRequest r;
  r.transcription = "hermite-simpson";
  r.verify = false;
  r.solver_options.quiet = true;
  const SolveOutcome o = solve(square_root_growth(), r);
  // x(0) = 0 is fixed, so every iterate has the infinite derivative.
  ASSERT_FALSE(o.converged());
  EXPECT_TRUE(any_named(o.non_finite, "by 'climb: x at point 0'")) << to_string(o.result.status);
}
