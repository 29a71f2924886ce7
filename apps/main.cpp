#include "apps/cli.h"
#include "driver/provenance.h"

int main(int argc, char** argv) {
  lobatto::set_command_line(argc, argv);  // for the provenance of the solutions written
  return lobatto::run_cli(argc, argv);
}
