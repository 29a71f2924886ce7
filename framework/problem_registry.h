// The problems by name: a problem registers its ProblemInfo from its own file with
// LOBATTO_REGISTER_PROBLEM (docs/tutorial.md).
#pragma once

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "framework/library_entry.h"
#include "framework/named_registry.h"
#include "framework/problem.h"
#include "framework/settings.h"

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
  std::vector<ProblemCase> cases;
  std::function<Problem(const Settings&)> make;
  std::string default_transcription = "hermite-simpson";
  // Default segments per phase for a transcription, when --segments is not given.
  std::map<std::string, std::vector<int>> default_segments;
  // Per transcription of a degree per segment (radau): the degree per phase with the default
  // segments (one value, or one per phase).
  std::map<std::string, std::vector<int>> default_degrees;
  // Conditions on several settings together, checked before make() with each setting's domain.
  std::vector<SettingRelation> relations = {};
  // Options a back end gets for this problem before the user's own (which win), by back end:
  // e.g. {{"ipopt", {{"tol", "1e-10"}}}} for a problem whose optimum the default tol leaves loose.
  std::map<std::string, std::vector<std::pair<std::string, std::string>>> solver_options = {};
  // Set for a problem of the library of published problems (framework/library_entry.h).
  std::optional<LibraryEntry> library = {};
};

using ProblemFactory = std::function<ProblemInfo()>;
Registry<ProblemFactory>& problem_registry();
// Throws InputError naming the registered problems.
ProblemInfo find_problem(const std::string& name);

}  // namespace lobatto

#define LOBATTO_REGISTER_PROBLEM(name, description, info_factory) \
  static const bool LOBATTO_CONCAT(lobatto_problem_, __LINE__) =  \
      ::lobatto::problem_registry().add(name, description, info_factory)
