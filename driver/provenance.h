// Where a solution came from: lobatto's version and build, the back end with every option in
// force, the date and the command line (solution.json's "provenance", docs/solution-format.md).
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace lobatto {

// lobatto_version, git_commit (full sha, "unknown" when not built from a git checkout),
// git_dirty, compiler, build_type, build_flags: fixed when this library was built.
nlohmann::json build_provenance();
// One line for `lobatto --version`: "lobatto 0.1.0 (git abc1234-dirty, GCC 12.2.0, Release)".
std::string version_line();

// The command line of the process, recorded by main() for the solutions it writes; empty in a
// process that did not record one (the Python package, a test).
void set_command_line(int argc, char** argv);
const std::vector<std::string>& command_line();

// build_provenance() with solver {name, version}, solver_options (what the back end reports in
// force: NlpResult::options_in_force), date (ISO 8601 UTC, now) and command_line.
nlohmann::json solve_provenance(const std::string& solver_name,
                                const std::map<std::string, std::string>& options_in_force);

}  // namespace lobatto
