#include "apps/cli.h"

int main(int argc, char** argv) { return lobatto::run_cli(argc, argv); }
