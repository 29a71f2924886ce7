// The `lobatto` command line: list, solve, bench. Exit codes: 0 converged, 1 a solve did not
// converge, 2 bad input (nothing written).
#pragma once

#include <string>
#include <vector>

namespace lobatto {

struct SolveOutcome;

int run_cli(int argc, char** argv);
// The same command (arguments without the program name) for a caller of its own, e.g. the
// Python package: bad input is thrown as InputError instead of printed with exit code 2.
int run_command(const std::vector<std::string>& args);
// The summary `lobatto solve` prints.
std::string summary_text(const SolveOutcome& outcome);

}  // namespace lobatto
