// The whole `lobatto` command line (list, solve, bench), with this folder's problem added:
// burn_coast_burn.cpp registers it from a static initialiser when the program starts.
#include "apps/cli.h"

int main(int argc, char** argv) { return lobatto::run_cli(argc, argv); }
