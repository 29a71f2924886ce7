// Problems as data: a problem file ("lobatto-problem/1", docs/problem-format.md) read into the same
// registration a compiled-in problem has, its functions evaluated as expression tapes
// (framework/expression_tape.h). The Python package hands its problems to the engine this way.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "framework/problem_registry.h"

namespace lobatto {

inline constexpr const char* kProblemFormat = "lobatto-problem/1";

// The whole document checked (every field, every graph against the inputs its function may read)
// before it is accepted; throws InputError naming the field, e.g. "x.json: phases[0].states[1].lower".
// `origin` names the document in messages.
ProblemInfo problem_info_from_json(const nlohmann::json& doc, const std::string& origin);

// Registers a problem document under its own name and returns the name. A later document of the
// same name replaces an earlier one; a compiled-in problem's name is refused.
std::string register_problem_json(const std::string& text, const std::string& origin);
std::string register_problem_file(const std::string& path);

// A command's problem argument: a path ending in ".json" is read and registered (its problem's
// name returned), anything else is a problem name and returned as it is.
std::string resolve_problem(const std::string& name_or_file);

}  // namespace lobatto
