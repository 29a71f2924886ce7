// Helpers shared by the tests: solve a problem built in code with a named transcription.
#pragma once

#include "framework/solve.h"

namespace lobatto::test {

inline SolveOutcome solve_with(const Problem& p, const std::string& transcription, bool verify = false,
                               std::vector<std::pair<std::string, std::string>> options = {}) {
  SolveRequest r;
  r.problem = "test";
  r.transcription = transcription;
  r.verify = verify;
  r.solver_options.quiet = true;
  r.solver_options.values = std::move(options);
  return solve(p, r);
}

inline SolveOutcome solve_named(const std::string& problem, const std::string& transcription,
                                std::vector<int> segments = {}, bool verify = false) {
  SolveRequest r;
  r.problem = problem;
  r.transcription = transcription;
  r.segments = std::move(segments);
  r.verify = verify;
  r.solver_options.quiet = true;
  return solve(r);
}

}  // namespace lobatto::test
