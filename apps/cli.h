// The `lobatto` command line: list, solve, bench. Exit codes: 0 converged, 1 a solve did not
// converge, 2 bad input (nothing written).
#pragma once

namespace lobatto {
int run_cli(int argc, char** argv);
}
