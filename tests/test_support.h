// Helpers shared by the tests: solve a problem built in code with a named transcription.
#pragma once

#include <string>

#include "framework/errors.h"
#include "framework/solve.h"

namespace lobatto::test {

// Planar two-body motion with mu = 1, states (x, y, vx, vy): nonlinear, with the closed-form
// circular orbit x = cos t, y = sin t from (1, 0, 0, 1).
struct TwoBody {
  template <class T>
  void operator()(const T* x, const T*, const T&, T* dx) const {
    const T r2 = x[0] * x[0] + x[1] * x[1];
    const T r3 = r2 * sqrt(r2);
    dx[0] = x[2];
    dx[1] = x[3];
    dx[2] = -x[0] / r3;
    dx[3] = -x[1] / r3;
  }
};

// The message of the InputError that adding the phase to a problem raises; "" when accepted.
inline std::string error_adding(Phase phase) {
  Problem problem;
  try {
    problem.add(std::move(phase));
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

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

// A registered problem's request on a transcription and mesh: quiet, without the re-integration.
inline SolveRequest quiet_request(const std::string& problem, const std::string& transcription,
                                  std::vector<int> segments = {}) {
  SolveRequest r;
  r.problem = problem;
  r.transcription = transcription;
  r.segments = std::move(segments);
  r.verify = false;
  r.solver_options.quiet = true;
  return r;
}

inline SolveOutcome solve_named(const std::string& problem, const std::string& transcription,
                                std::vector<int> segments = {}, bool verify = false,
                                const std::string& solver = "ipopt") {
  SolveRequest r = quiet_request(problem, transcription, std::move(segments));
  r.solver = solver;
  r.verify = verify;
  return solve(r);
}

}  // namespace lobatto::test
