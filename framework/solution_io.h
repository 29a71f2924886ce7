// solution.json ("lobatto-solution/1") and one CSV per phase.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "framework/solve.h"

namespace lobatto {

nlohmann::json solution_json(const SolveOutcome& outcome);
// Writes DIR/solution.json and DIR/<phase>.csv, each atomically (temporary file, then rename).
void write_solution(const SolveOutcome& outcome, const std::string& dir);
// Reads the trajectory of a solution.json (for warm starts).
Trajectory read_trajectory(const std::string& path);
void write_file_atomically(const std::string& path, const std::string& content);

}  // namespace lobatto
