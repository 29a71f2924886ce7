// solution.json ("lobatto-solution/2"; "/1" files are still read) and the CSV files beside it.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "driver/output_folder.h"  // write_file_atomically, fnv1a64
#include "driver/solve.h"

namespace lobatto {

inline constexpr const char* kSolutionFormat = "lobatto-solution/2";
inline constexpr const char* kSolutionFormatV1 = "lobatto-solution/1";  // read, not written

nlohmann::json solution_json(const SolveOutcome& outcome);
// Writes DIR/solution.json and DIR/<phase>.csv, each atomically (temporary file, then rename).
void write_solution(const SolveOutcome& outcome, const std::string& dir);
// The failed-solve rule (docs/solution-format.md): a solve that did not converge never replaces a
// converged DIR/solution.json unless `force`; it goes to DIR/failed instead. Returns the path of
// the solution.json written.
std::string write_solution_keeping_converged(const SolveOutcome& outcome, const std::string& dir, bool force);
// The same files from a solution.json's content (a solution read back, or built elsewhere).
void write_solution_json(const nlohmann::json& solution, const std::string& dir);
// The segment fractions of every phase of a solution.json (to repeat a solve on its mesh).
std::vector<std::vector<double>> read_mesh(const std::string& path);
// phases[i].degrees (a Radau solution's degree per segment); empty when no phase has them.
std::vector<std::vector<int>> read_mesh_degrees(const std::string& path);
// The same two from a solution.json's content (read_solution_file), read once for both; `origin`
// names it in messages.
std::vector<std::vector<double>> mesh_from_json(const nlohmann::json& solution, const std::string& origin);
std::vector<std::vector<int>> mesh_degrees_from_json(const nlohmann::json& solution,
                                                     const std::string& origin);
// A solution.json's content; InputError when it cannot be read or is not JSON. Read it once for
// both its trajectory and its multipliers (a warm start).
nlohmann::json read_solution_file(const std::string& path);
// Reads the trajectory of a solution.json (for warm starts).
Trajectory read_trajectory(const std::string& path);
// The same from a solution.json's content; `origin` names it in messages.
Trajectory trajectory_from_json(const nlohmann::json& solution, const std::string& origin);
// The multipliers of a solution.json, with their places, for a warm start (start_multipliers);
// empty for a file without the defects' (written before they were) or with a non-finite one.
SolutionMultipliers read_multipliers(const std::string& path);
SolutionMultipliers multipliers_from_json(const nlohmann::json& solution, const std::string& origin);

}  // namespace lobatto
