#include "app/cli/cli.h"

#include "app/cli/compare.h"
#include "app/cli/export_gltf.h"
#include "app/cli/render.h"

#include <exception>
#include <iostream>

namespace cagelab::app {

int run_cli(int argc, char** argv) {
  CLI::App cli{"CageLab: cage-based deformation of 3D characters"};
  cli.set_version_flag("--version", std::string("cagelab ") + CAGELAB_VERSION);
  CommandRunner run;
  add_core_commands(cli, run);
  add_viewer_commands(cli, run);
  add_anim_commands(cli, run);
  add_gltf_command(cli, run);
  add_render_command(cli, run);
  add_compare_command(cli, run);
  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return cli.exit(e);
  }
  if (!run) {
    std::cerr << "cagelab: nothing to do (see --help)\n";
    return 2;
  }
  try {
    return run();
  } catch (const std::exception& e) {
    std::cerr << "cagelab: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace cagelab::app
