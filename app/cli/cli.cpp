#include "app/cli/cli.h"

#include <exception>
#include <iostream>

namespace cagelab::app {

int run_cli(int argc, char** argv) {
  CLI::App cli{"CageLab: cage-based deformation of 3D characters"};
  cli.set_version_flag("--version", std::string("cagelab ") + CAGELAB_VERSION);
  CommandRunner run;
  add_coords_command(cli, run);
  add_info_command(cli, run);
  add_weights_deform_commands(cli, run);
  add_fit_pose_command(cli, run);
  add_viewer_commands(cli, run);
  add_snapshot_command(cli, run);
  add_export_frames_command(cli, run);
  add_gltf_commands(cli, run);
  add_render_command(cli, run);
  add_compare_command(cli, run);
  add_cage_command(cli, run);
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
