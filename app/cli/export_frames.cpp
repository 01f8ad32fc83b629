// `cagelab export-frames`: the deformed character and/or the posed cage of an animation, one mesh file
// per frame (no OpenGL).
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include "app/cli/cli.h"
#include "app/cli/output.h"
#include "app/cli/options.h"
#include "cagelab/animation_io.h"
#include "cagelab/frame_export.h"
#include "cagelab/keyframe_track.h"

namespace cagelab::app {
namespace {

struct ExportFramesArgs {
  SceneInput scene;
  BindInput bind;
  std::string anim;
  std::string what = "character";
  std::string format = "obj";
  std::string interpolation = "linear";
  std::string output;
  std::string prefix;
  double fps = 30;
  bool keyframes_only = false;
  bool binary_ply = true;
};

int run_export_frames(const ExportFramesArgs& a) {
  FrameExportOptions opt;
  if (a.what == "character")
    opt.character = true, opt.cage = false;
  else if (a.what == "cage")
    opt.character = false, opt.cage = true;
  else if (a.what == "both")
    opt.character = true, opt.cage = true;
  else
    return fail(Status::error("--what must be character, cage or both (got '" + a.what + "')"));
  if (a.format == "obj")
    opt.format = ExportFormat::Obj;
  else if (a.format == "ply")
    opt.format = ExportFormat::Ply;
  else
    return fail(Status::error("--format must be obj or ply (got '" + a.format + "')"));
  Interpolation interp = Interpolation::Linear;
  if (!parse_interpolation(a.interpolation, interp))
    return fail(Status::error("--interpolation must be linear or smooth (got '" + a.interpolation + "')"));
  opt.binary_ply = a.binary_ply;
  opt.keyframes_only = a.keyframes_only;
  opt.fps = a.fps;
  opt.directory = a.output;
  opt.prefix = a.prefix.empty() ? std::filesystem::path(a.anim).stem().string() : a.prefix;
  if (opt.prefix.empty()) opt.prefix = "frame";

  Mesh character, cage;
  Status s = read_scene_input(a.scene, character, cage);
  if (!s) return fail(s);
  print_warnings(s);
  KeyframeTrack track;
  track.set_interpolation(interp);
  s = read_animation(a.anim, cage.V, track);
  if (!s) return fail(s);

  Binding binding;
  if (opt.character) {
    s = bind_for_command(a.bind, character, cage, a.scene.cage_name(), binding);
    if (!s) return fail(s);
    print_warnings(s);
  }
  std::vector<std::string> written;
  s = export_frames(track, character, cage, opt.character ? &binding : nullptr, opt, stderr_progress("exporting"),
                    &written);
  if (!s) return fail(s);
  const size_t frames = export_frame_list(track, opt).size();
  std::cout << "wrote " << frames << (frames == 1 ? " frame" : " frames") << " (" << written.size()
            << (written.size() == 1 ? " file" : " files") << ") to " << opt.directory << "\n";
  return 0;
}

}  // namespace

void add_export_frames_command(CLI::App& cli, CommandRunner& run) {
  auto ea = std::make_shared<ExportFramesArgs>();
  CLI::App* ce = cli.add_subcommand(
      "export-frames", "Write the deformed character and/or posed cage of an animation, one mesh file per frame");
  add_scene_options(ce, ea->scene);
  ce->add_option("--anim", ea->anim, "Animation file (original CageLab format: k and c lines)")->required();
  add_bind_options(ce, ea->bind);
  add_fps_option(ce, ea->fps, "Frames per second: frame k is at k / fps seconds (default 30)");
  ce->add_option("--what", ea->what, "character, cage or both (default character)");
  ce->add_option("--format", ea->format, "obj or ply (default obj)");
  ce->add_flag("!--ascii", ea->binary_ply, "Write PLY as ascii instead of binary");
  ce->add_option("--interpolation", ea->interpolation, "linear (as the original) or smooth (default linear)");
  ce->add_flag("--keyframes-only", ea->keyframes_only, "One file per keyframe instead of every 1 / fps seconds");
  ce->add_option("-o,--output", ea->output, "Output folder (created when missing)")->required();
  ce->add_option("--prefix", ea->prefix,
                 "File name prefix: <prefix>_<frame>_<time>.<ext>, the cage as <prefix>_cage_... "
                 "(default: the animation file's name)");
  ce->callback([ea, &run] { run = [ea] { return run_export_frames(*ea); }; });
}

}  // namespace cagelab::app
