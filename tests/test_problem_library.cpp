// The library of published problems (docs/problem-library.md): every problem that declares a
// LibraryEntry reaches its published optimum from its default guess, on its default mesh, with
// every transcription and each back end it names.
#include <gtest/gtest.h>

#include <cctype>

#include "driver/solve.h"

using namespace lobatto;

namespace {

struct LibraryCase {
  std::string problem, transcription, solver;
};
void PrintTo(const LibraryCase& c, std::ostream* os) {
  *os << c.problem << "/" << c.transcription << "/" << c.solver;
}

std::vector<std::string> transcriptions() {
  std::vector<std::string> names;
  for (const auto* e : transcription_registry().list()) names.push_back(e->name);
  return names;
}

std::vector<LibraryCase> library_cases() {
  std::vector<LibraryCase> cases;
  for (const auto* e : problem_registry().list()) {
    const ProblemInfo info = e->factory();
    if (!info.library) continue;
    for (const auto& solver : info.library->solvers)
      for (const auto& tr : transcriptions()) cases.push_back({e->name, tr, solver});
  }
  return cases;
}

TEST(ProblemLibrary, HoldsAtLeastTenProblemsEachWithAMeshForEveryTranscription) {
  int problems = 0;
  for (const auto* e : problem_registry().list()) {
    const ProblemInfo info = e->factory();
    if (!info.library) continue;
    ++problems;
    for (const auto& tr : transcriptions())
      EXPECT_TRUE(info.default_segments.count(tr)) << e->name << " has no default mesh for " << tr;
    SolveRequest r;
    r.problem = e->name;
    const Problem p = build_problem(r);
    EXPECT_TRUE(p.published_value()) << e->name << " has no published optimum";
    EXPECT_FALSE(p.published_source().empty()) << e->name << " does not say where its optimum is from";
  }
  EXPECT_GE(problems, 10);
}

class LibraryProblem : public ::testing::TestWithParam<LibraryCase> {};

TEST_P(LibraryProblem, ReachesItsPublishedOptimumFromItsDefaultGuess) {
  const LibraryCase c = GetParam();
  SolveRequest r;
  r.problem = c.problem;
  r.transcription = c.transcription;
  r.solver = c.solver;
  r.solver_options.quiet = true;
  const SolveOutcome o = solve(r);
  ASSERT_EQ(o.result.status, SolveStatus::optimal) << o.result.message;
  ASSERT_TRUE(o.problem.published_value());
  const LibraryEntry entry = *find_problem(c.problem).library;
  const double reference = entry.reference(c.transcription, *o.problem.published_value());
  std::printf("%s %s %s: %.10g vs %.10g (error %.2e), %d iterations\n", c.problem.c_str(),
              c.transcription.c_str(), c.solver.c_str(), o.objective, reference, o.objective - reference,
              o.result.iterations);
  EXPECT_TRUE(entry.reached(o.objective, reference, c.transcription))
      << o.objective << " vs " << reference << ": allowed " << entry.absolute << " + "
      << entry.relative_bound(c.transcription) << " relative";
  EXPECT_LT(o.result.max_violation, 1e-6);
}

INSTANTIATE_TEST_SUITE_P(Published, LibraryProblem, ::testing::ValuesIn(library_cases()),
                         [](const auto& info) {
                           std::string s =
                               info.param.problem + "_" + info.param.transcription + "_" + info.param.solver;
                           for (char& ch : s)
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           return s;
                         });
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(LibraryProblem);

}  // namespace

namespace {

// A problem's own back-end options (ProblemInfo::solver_options: van-der-pol asks Ipopt for
// tol = 1e-10) apply before the user's, which win.
TEST(ProblemSolverOptions, ComeBeforeTheUsersOwn) {
  SolveRequest r;
  r.problem = "van-der-pol";
  r.transcription = "hermite-simpson";
  r.verify = false;
  r.solver_options.quiet = true;
  const SolveOutcome own = solve(r);
  ASSERT_TRUE(own.result.options_in_force.count("tol"));
  EXPECT_EQ(std::stod(own.result.options_in_force.at("tol")), 1e-10);
  r.solver_options.values = {{"tol", "1e-7"}};
  const SolveOutcome users = solve(r);
  EXPECT_EQ(std::stod(users.result.options_in_force.at("tol")), 1e-7);
  EXPECT_LT(users.result.iterations, own.result.iterations);
}

}  // namespace
