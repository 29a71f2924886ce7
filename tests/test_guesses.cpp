// Guesses by names (TranscribedNlp::set_initial_point): a solution of another mesh or problem
// starts a solve, each phase, state and control taken from the guess's namesake, the rest from
// the phase's own guess.
#include <gtest/gtest.h>

#include <algorithm>

#include "tests/test_support.h"
#include "transcriptions/transcription_registry.h"

using namespace lobatto;

namespace {

SolveOutcome brachistochrone(std::optional<Trajectory> guess, std::vector<int> segments = {12}) {
  SolveRequest r;
  r.problem = "brachistochrone";
  r.transcription = "hermite-simpson";
  r.segments = std::move(segments);
  r.verify = false;
  r.solver_options.quiet = true;
  r.guess = std::move(guess);
  return solve(r);
}

// The guess's columns reordered: states (x, y, v) as (v, x, y).
Trajectory permuted(const Trajectory& t) {
  Trajectory g = t;
  for (auto& p : g.phases) {
    p.state_names = {p.state_names[2], p.state_names[0], p.state_names[1]};
    for (auto& x : p.states) x = {x[2], x[0], x[1]};
    p.segments.clear();
    p.derivatives.clear();
  }
  return g;
}

TEST(Guesses, StatesAreTakenByNameInAnyOrder) {
  const SolveOutcome coarse = brachistochrone(std::nullopt, {6});
  ASSERT_TRUE(coarse.converged());
  Trajectory plain = coarse.trajectory;
  for (auto& p : plain.phases) p.segments.clear(), p.derivatives.clear();
  const SolveOutcome a = brachistochrone(plain), b = brachistochrone(permuted(coarse.trajectory));
  ASSERT_TRUE(a.converged());
  ASSERT_TRUE(b.converged());
  EXPECT_EQ(a.result.iterations, b.result.iterations);
  EXPECT_EQ(a.result.x, b.result.x);  // the same starting point, bit for bit
}

TEST(Guesses, AMissingStateKeepsThePhasesOwnGuessAndAnExtraOneIsIgnored) {
  const SolveOutcome coarse = brachistochrone(std::nullopt, {6});
  ASSERT_TRUE(coarse.converged());
  Trajectory g = coarse.trajectory;
  for (auto& p : g.phases) {
    p.segments.clear();
    p.derivatives.clear();
    p.state_names = {"x", "y", "w"};  // v missing; w (v's column) not the problem's
  }
  SolveRequest r;
  r.problem = "brachistochrone";
  r.segments = {12};
  const Problem problem = build_problem(r);
  auto nlp = make_transcription("hermite-simpson")->transcribe(problem);
  const std::vector<double> cold = nlp->initial_point();
  nlp->set_initial_point(g);
  const std::vector<double> warm = nlp->initial_point();
  int v_kept = 0, x_moved = 0;
  for (int i = 0; i < nlp->num_variables(); ++i) {
    const std::string n = nlp->variable_name(i);
    if (n.find(": v at point") != std::string::npos) {
      EXPECT_EQ(warm[i], cold[i]) << n;
      ++v_kept;
    }
    if (n.find(": x at point") != std::string::npos && warm[i] != cold[i]) ++x_moved;
  }
  EXPECT_GT(v_kept, 10);
  EXPECT_GT(x_moved, 10);  // x came from the guess
  const SolveOutcome o = brachistochrone(g);
  ASSERT_TRUE(o.converged()) << o.result.message;
  EXPECT_NEAR(o.objective, coarse.objective, 1e-3);
}

TEST(Guesses, APhaseWithoutANamesakeKeepsItsOwnGuessAndNoneInCommonIsRefused) {
  // Two double integrators in sequence; the guess names only the first.
  const auto dynamics = [](const auto* x, const auto* u, const auto&, auto* dx) {
    dx[0] = x[1];
    dx[1] = u[0];
  };
  const auto build = [&] {
    Problem p;
    for (const char* n : {"first", "second"}) {
      Phase ph(n, dynamics);
      ph.states({{"x", -10, 10}, {"v", -10, 10}}).controls({{"u", -10, 10}}).segments(8);
      ph.integral_cost([](const auto*, const auto* u, const auto&) { return u[0] * u[0]; });
      if (std::string(n) == "first")
        ph.time(0, 1).initial({0, 0});
      else
        ph.initial_time(1, 1).final_time(2, 2).final({1, 0});
      p.add(ph);
    }
    p.link_continuity("first", "second");
    return p;
  };
  SolveRequest r;
  r.problem = "test";
  r.verify = false;
  r.solver_options.quiet = true;
  const SolveOutcome cold = solve(build(), r);
  ASSERT_TRUE(cold.converged());
  Trajectory g;
  g.phases.push_back(cold.trajectory.phases[0]);
  r.guess = g;
  const SolveOutcome warm = solve(build(), r);
  ASSERT_TRUE(warm.converged()) << warm.result.message;
  EXPECT_NEAR(warm.objective, cold.objective, 1e-8 * (1 + std::abs(cold.objective)));
  g.phases[0].name = "elsewhere";
  r.guess = g;
  EXPECT_THROW(solve(build(), r), InputError);
}

}  // namespace
