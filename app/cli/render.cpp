// `cagelab render --mesh M --cage C --anim A (-o frames_dir | --video out.mp4)`: frame k of the
// animation at t = k / fps (0 to the duration inclusive), rendered in a hidden window's framebuffer
// through the same document commands the viewer uses.
#include "app/cli/cli.h"

#include <unistd.h>

#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include "app/state/commands.h"
#include "app/cli/options.h"
#include "app/cli/snapshot.h"
#include "app/io/video_export.h"
#include "app/viewer/viewer.h"
#include "cagelab/animation_io.h"
#include "cagelab/keyframe_track.h"
#include "render/canvas.h"
#include "render/gl_context.h"

namespace cagelab::app {
namespace {

struct RenderArgs {
  SceneInput scene;
  BindInput bind;
  std::string anim;
  std::string interpolation = "linear";
  std::string camera;
  std::string size = "1280x720";
  std::string output;
  std::string video;
  double fps = 30;
};

int render_failure(const std::string& m) {
  std::cerr << "cagelab render: " << m << "\n";
  return 1;
}

int run_render(const RenderArgs& a) {
  if (a.output.empty() == a.video.empty()) return render_failure("give either -o frames_dir or --video out.mp4");
  int width = 0, height = 0;
  if (!parse_size(a.size, width, height)) return render_failure("--size: '" + a.size + "' is not WxH (e.g. 1280x720)");
  if (!a.video.empty() && (width % 2 || height % 2))
    return render_failure("--size: a video needs an even width and height (yuv420p), got " + a.size);
  CoordKind kind = CoordKind::MeanValue;
  Status st = parse_coords_option(a.bind.coords, kind, true);
  if (!st) return render_failure(st.message);
  Interpolation interp = Interpolation::Linear;
  if (!parse_interpolation(a.interpolation, interp))
    return render_failure("--interpolation: '" + a.interpolation + "' (expected linear or smooth)");
  if (!a.video.empty() && !ffmpeg_available())
    return render_failure(a.video + ": ffmpeg is not on PATH (use -o for PNG frames)");

  AppState s;
  s.ui.auto_bind = false;
  s.document.coords = kind;
  auto character = std::make_shared<Mesh>();
  auto cage = std::make_shared<Mesh>();
  st = read_scene_input(a.scene, *character, *cage);
  if (!st) return render_failure(st.message);
  KeyframeTrack track;
  track.set_interpolation(interp);
  st = read_animation(a.anim, cage->V, track);
  if (!st) return render_failure(st.message);
  if (track.empty()) return render_failure(a.anim + ": no keyframes");
  if (!apply(s, ReplaceScene{character, a.scene.character_name(), cage, a.scene.cage_name()}))
    return render_failure("empty character or cage");
  if (!bind_document(s, a.bind, kind, a.scene.cage_name())) return 1;
  s.ui.canvas_width = width;
  s.ui.canvas_height = height;

  // The camera frames the character and every keyframe's cage, so nothing leaves the picture.
  render::Camera& cam = s.view.camera;
  cam.rotation = render::default_camera_rotation();
  BoundingBox box = bounding_box(character->V);
  for (const Keyframe& k : track.keyframes()) box.extend(k.pose);
  const Eigen::RowVector3d &lo = box.min, &hi = box.max;
  cam.frame({lo[0], lo[1], lo[2]}, {hi[0], hi[1], hi[2]}, double(width) / height);
  if (!a.camera.empty() && !load_camera(s, a.camera)) return 1;
  const Eigen::RowVector3d c = box.centre();
  cam.scene_centre = {c[0], c[1], c[2]};
  cam.scene_radius = 0.5 * box.diagonal();
  s.view.render.handle_radius = handle_radius(s);

  std::string error;
  auto context = render::OffscreenContext::create(error);
  if (!context) {
    std::cerr << "cagelab render: " << error << "\n";
    return kExitNoDisplay;
  }
  FrameWriter writer;
  st = a.video.empty() ? writer.open_png_sequence(a.output) : writer.open_video(a.video, width, height, a.fps);
  if (!st) return render_failure(st.message);

  const long frames = track.frame_count(a.fps);
  const bool tty = ::isatty(2);
  int last_pct = -1;
  const std::uint64_t gesture = begin_gesture(s);  // the whole playback is one undo step
  try {
    render::Canvas canvas;
    canvas.set_character(character_vertices(s), s.document.character->F, s.scene.character_front);
    canvas.set_cage(s.document.cage_pose, s.document.cage->F, s.document.cage->Q);
    canvas.set_selection(s.ui.selected);
    for (long k = 0; k < frames; ++k) {
      apply(s, SetCagePose{track.sample(frame_time(k, a.fps))}, gesture);
      canvas.update_character(character_vertices(s));
      canvas.update_cage(s.document.cage_pose);
      const render::Image img = canvas.render_image(cam, s.view.render, width, height);
      st = writer.write(img);
      if (!st) {
        writer.cancel();
        return render_failure(st.message);
      }
      const int pct = static_cast<int>(100 * (k + 1) / frames);
      if (tty)
        std::fprintf(stderr, "\rrendering frame %ld/%ld %3d%%%s", k + 1, frames, pct, k + 1 == frames ? "\n" : "");
      else if (pct / 10 != last_pct / 10 || k + 1 == frames)
        std::fprintf(stderr, "rendering frame %ld/%ld %d%%\n", k + 1, frames, pct);
      last_pct = pct;
    }
  } catch (const std::exception& e) {
    writer.cancel();
    return render_failure(e.what());
  }
  st = writer.finish();
  if (!st) return render_failure(st.message);
  std::cout << "rendered " << frames << (frames == 1 ? " frame" : " frames") << " (" << width << "x" << height << ", "
            << a.fps << " fps) to " << (a.video.empty() ? a.output : a.video) << "\n";
  return 0;
}

}  // namespace

void add_render_command(CLI::App& cli, CommandRunner& run) {
  auto ra = std::make_shared<RenderArgs>();
  CLI::App* c = cli.add_subcommand(
      "render", "Render an animation offscreen at a fixed time step to a PNG sequence or an MP4 (needs a display)");
  add_scene_options(c, ra->scene);
  c->add_option("--anim", ra->anim, "Animation file (original CageLab format: k and c lines)")->required();
  BindOptionsSpec spec;
  spec.allow_none = true;
  add_bind_options(c, ra->bind, spec);
  c->add_option("--interpolation", ra->interpolation, "linear or smooth (default linear)");
  add_fps_option(c, ra->fps, "Frames per second: frame k is at k / fps seconds (default 30)");
  c->add_option("--size", ra->size, "Image size WxH (default 1280x720; even for a video)");
  c->add_option("--camera", ra->camera, "Camera JSON saved by the viewer (default: frame the animation)");
  c->add_option("-o,--output", ra->output, "Folder for frame_00000.png, frame_00001.png, ...");
  c->add_option("--video", ra->video, "MP4 file (H.264, yuv420p) through ffmpeg");
  c->callback([ra, &run] { run = [ra] { return run_render(*ra); }; });
}

}  // namespace cagelab::app
