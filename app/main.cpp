// Entry point: the command line chooses between the viewer's GLFW loop and the batch commands.
#include "app/cli/cli.h"
#include "app/state/memory_policy.h"

int main(int argc, char** argv) {
  cagelab::app::keep_freed_memory_for_reuse();
  return cagelab::app::run_cli(argc, argv);
}
