// Name -> factory registries for problems, transcriptions and solvers. A plug-in registers
// itself from its own file with one of the LOBATTO_REGISTER_* macros.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "framework/errors.h"
#include "framework/problem.h"
#include "framework/settings.h"
#include "solvers/solver.h"
#include "transcriptions/transcription.h"

namespace lobatto {

struct ProblemCase {
  std::string name, description;
  std::map<std::string, std::string> settings;
  // Published values of summary fields for this case, printed beside the solution's.
  std::map<std::string, double> reference = {};
  std::string reference_source = "";
};

struct ProblemInfo {
  std::string name, description;
  std::vector<SettingSpec> settings;
  // Conditions on several settings together, checked before make() with each setting's domain.
  std::vector<SettingRelation> relations = {};
  std::vector<ProblemCase> cases;
  std::function<Problem(const Settings&)> make;
  std::string default_transcription = "hermite-simpson";
  // Default segments per phase for a transcription, when --segments is not given.
  std::map<std::string, std::vector<int>> default_segments;
};

template <class Factory>
class Registry {
 public:
  struct Entry {
    std::string name, description;
    Factory factory;
  };
  bool add(std::string name, std::string description, Factory f) {
    entries_[name] = Entry{name, std::move(description), std::move(f)};
    return true;
  }
  const Entry& get(const std::string& kind, const std::string& name) const;
  std::vector<const Entry*> list() const {
    std::vector<const Entry*> r;
    for (const auto& [n, e] : entries_) r.push_back(&e);
    return r;
  }

 private:
  std::map<std::string, Entry> entries_;
};

using ProblemFactory = std::function<ProblemInfo()>;
using TranscriptionFactory = std::function<std::unique_ptr<Transcription>()>;
using SolverFactory = std::function<std::unique_ptr<Solver>()>;

Registry<ProblemFactory>& problem_registry();
Registry<TranscriptionFactory>& transcription_registry();
Registry<SolverFactory>& solver_registry();

// Lookups that throw InputError naming the valid choices.
ProblemInfo find_problem(const std::string& name);
std::unique_ptr<Transcription> make_transcription(const std::string& name);
std::unique_ptr<Solver> make_solver(const std::string& name);

std::string join_names(const std::vector<std::string>& names);

template <class Factory>
const typename Registry<Factory>::Entry& Registry<Factory>::get(const std::string& kind,
                                                                const std::string& name) const {
  auto it = entries_.find(name);
  if (it != entries_.end()) return it->second;
  std::vector<std::string> valid;
  for (const auto& [n, e] : entries_) valid.push_back(n);
  throw InputError("unknown " + kind + " '" + name + "'; valid: " + join_names(valid));
}

}  // namespace lobatto

#define LOBATTO_CONCAT_(a, b) a##b
#define LOBATTO_CONCAT(a, b) LOBATTO_CONCAT_(a, b)
#define LOBATTO_REGISTER_PROBLEM(name, description, info_factory)                       \
  static const bool LOBATTO_CONCAT(lobatto_problem_, __LINE__) =                        \
      ::lobatto::problem_registry().add(name, description, info_factory)
#define LOBATTO_REGISTER_TRANSCRIPTION(name, description, factory)                      \
  static const bool LOBATTO_CONCAT(lobatto_transcription_, __LINE__) =                  \
      ::lobatto::transcription_registry().add(name, description, factory)
#define LOBATTO_REGISTER_SOLVER(name, description, factory)                             \
  static const bool LOBATTO_CONCAT(lobatto_solver_, __LINE__) =                         \
      ::lobatto::solver_registry().add(name, description, factory)
