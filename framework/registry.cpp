#include "framework/registry.h"

#include "framework/errors.h"

namespace lobatto {

Registry<ProblemFactory>& problem_registry() {
  static Registry<ProblemFactory> r;
  return r;
}
Registry<TranscriptionFactory>& transcription_registry() {
  static Registry<TranscriptionFactory> r;
  return r;
}
Registry<SolverFactory>& solver_registry() {
  static Registry<SolverFactory> r;
  return r;
}

std::string join_names(const std::vector<std::string>& names) {
  std::string r;
  for (const auto& n : names) r += (r.empty() ? "" : ", ") + n;
  return r;
}

ProblemInfo find_problem(const std::string& name) {
  ProblemInfo info = problem_registry().get("problem", name).factory();
  info.name = name;
  return info;
}

std::unique_ptr<Transcription> make_transcription(const std::string& name) {
  return transcription_registry().get("transcription", name).factory();
}

std::unique_ptr<Solver> make_solver(const std::string& name) {
  return solver_registry().get("solver", name).factory();
}

}  // namespace lobatto
