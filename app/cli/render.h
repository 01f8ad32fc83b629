#pragma once
// `cagelab render`: an animation rendered offscreen at a fixed time step, to a PNG sequence or an MP4.
#include "app/cli/cli.h"

namespace cagelab::app {

void add_render_command(CLI::App& cli, CommandRunner& run);

}  // namespace cagelab::app
