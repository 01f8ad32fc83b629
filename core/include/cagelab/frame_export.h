#pragma once
/// Exporting an animation as one mesh file per frame: the deformed character and/or the posed cage,
/// either at every frame at a fixed rate (frame k at t = k / fps, from 0 s to the last keyframe
/// inclusive) or at every keyframe (as the original CageLab's Export Cage / Export Character did).
///
///   FrameExportOptions opt;
///   opt.directory = "out";  opt.prefix = "walk";  opt.fps = 10;
///   std::vector<std::string> files;
///   Status s = export_frames(track, character, cage, &binding, opt, progress, &files);
///   // out/walk_0000_0.000.obj … out/walk_0030_3.000.obj for a 3 s animation
///
/// Names are `<prefix>_<frame>_<time>.<ext>` for the character and `<prefix>_cage_<frame>_<time>.<ext>`
/// for the cage; the frame number is zero-padded to the width of the largest one (at least 4 digits)
/// so the files sort, the time is in seconds with fixed decimals (3, more at rates above 1000 fps).
/// Meshes are written at full precision through write_mesh (atomically).
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

#include "binding.h"
#include "io/write_mesh.h"
#include "keyframe_track.h"
#include "mesh.h"
#include "progress.h"
#include "status.h"

namespace cagelab {

enum class ExportFormat { Obj, Ply };

/// "obj" / "ply".
inline const char* export_format_extension(ExportFormat f) { return f == ExportFormat::Ply ? "ply" : "obj"; }

struct FrameExportOptions {
  std::string directory = ".";  ///< created when missing
  std::string prefix = "frame";
  ExportFormat format = ExportFormat::Obj;
  bool binary_ply = true;       ///< PLY only: binary little-endian (exact doubles) or ascii
  bool character = true;        ///< write the deformed character (needs a binding)
  bool cage = false;            ///< write the posed cage
  bool keyframes_only = false;  ///< one frame per keyframe instead of every 1 / fps seconds
  double fps = 30;              ///< frames per second (every-frame mode)
};

/// One frame to export: its number, its time in seconds, and (keyframes-only mode) its keyframe.
struct ExportFrame {
  long index = 0;
  double time = 0;
  long keyframe = -1;  ///< the keyframe exported as is, or -1 for a sampled frame
};

/// The frames an export writes: k = 0 … track.frame_count(fps) - 1 at t = k / fps, or one per keyframe.
inline std::vector<ExportFrame> export_frame_list(const KeyframeTrack& track, const FrameExportOptions& opt) {
  std::vector<ExportFrame> frames;
  if (opt.keyframes_only) {
    for (size_t i = 0; i < track.size(); ++i)
      frames.push_back({static_cast<long>(i), track.keyframe(i).time, static_cast<long>(i)});
  } else {
    const long n = track.frame_count(opt.fps);
    frames.reserve(static_cast<size_t>(n));
    for (long k = 0; k < n; ++k) frames.push_back({k, frame_time(k, opt.fps), -1});
  }
  return frames;
}

/// Decimals of the time in file names: 3, or enough to tell frames apart at rates above 1000 fps.
inline int export_time_decimals(const FrameExportOptions& opt) {
  if (opt.keyframes_only || !(opt.fps > 1000)) return 3;
  return std::min(9, static_cast<int>(std::ceil(std::log10(opt.fps))));
}

/// `<prefix>_<frame>_<time>.<ext>`, the frame number padded to `width` digits.
inline std::string frame_file_name(const std::string& prefix, long frame, int width, double time, int decimals,
                                   const std::string& extension) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "_%0*ld_%.*f.", width, frame, decimals, time);
  return prefix + buf + extension;
}

/// Digits of the largest frame number of `frames` (at least 4).
inline int frame_number_width(const std::vector<ExportFrame>& frames) {
  long largest = 0;
  for (const ExportFrame& f : frames) largest = std::max(largest, f.index);
  int w = 1;
  for (long x = largest; x >= 10; x /= 10) ++w;
  return std::max(4, w);
}

/// Writes the frames of `track` (poses of `cage`, #C×3) as mesh files: the character deformed by
/// `binding` (V' #V×3 with the character's faces) and/or the posed cage (with the cage's faces).
/// `binding` may be null when only the cage is written. `written` (optional) receives the paths in
/// order. Reports progress after each frame; when cancelled, or when a file cannot be written, stops
/// and returns the error ("cancelled" or naming the file); the files already written stay.
inline Status export_frames(const KeyframeTrack& track, const Mesh& character, const Mesh& cage, const Binding* binding,
                            const FrameExportOptions& opt, const Progress& progress = {},
                            std::vector<std::string>* written = nullptr) {
  if (!opt.character && !opt.cage) return Status::error("nothing to export: choose the character, the cage or both");
  if (track.empty()) return Status::error("the animation has no keyframes");
  if (track.cage_vertex_count() != cage.vertex_count())
    return Status::error("the animation is for a cage of " + std::to_string(track.cage_vertex_count()) +
                         " vertices, the cage has " + std::to_string(cage.vertex_count()));
  if (!opt.keyframes_only && !(std::isfinite(opt.fps) && opt.fps > 0))
    return Status::error("frames per second must be a positive number");
  if (opt.prefix.empty() || opt.prefix.find('/') != std::string::npos)
    return Status::error("the file name prefix must be a non-empty name without '/'");
  if (opt.character) {
    if (!binding || binding->kind() == CoordKind::None || binding->vertex_count() == 0)
      return Status::error("exporting the character needs computed or loaded weights");
    if (binding->vertex_count() != character.vertex_count() || binding->cage_vertex_count() != cage.vertex_count())
      return Status::error("the weights do not match this character and cage");
  }
  std::error_code ec;
  std::filesystem::create_directories(opt.directory, ec);
  if (!std::filesystem::is_directory(opt.directory))
    return Status::error(opt.directory + ": cannot create the output folder" + (ec ? " (" + ec.message() + ")" : ""));

  const std::vector<ExportFrame> frames = export_frame_list(track, opt);
  const int width = frame_number_width(frames);
  const int decimals = export_time_decimals(opt);
  const std::string ext = export_format_extension(opt.format);
  WriteOptions wo;
  wo.binary_ply = opt.binary_ply;
  const std::filesystem::path dir(opt.directory);

  Mesh posed_character = with_positions(character, Eigen::MatrixXd()),
       posed_cage = with_positions(cage, Eigen::MatrixXd());
  Eigen::MatrixXd C;
  if (!report(progress, 0.0)) return Status::error("cancelled");
  for (size_t f = 0; f < frames.size(); ++f) {
    const ExportFrame& fr = frames[f];
    if (fr.keyframe >= 0)
      C = track.keyframe(static_cast<size_t>(fr.keyframe)).pose;
    else
      track.sample(fr.time, C);
    if (opt.character) {
      posed_character.V = binding->deform(C);
      const std::string path = (dir / frame_file_name(opt.prefix, fr.index, width, fr.time, decimals, ext)).string();
      Status s = write_mesh(path, posed_character, wo);
      if (!s) return s;
      if (written) written->push_back(path);
    }
    if (opt.cage) {
      posed_cage.V = C;
      const std::string path =
          (dir / frame_file_name(opt.prefix + "_cage", fr.index, width, fr.time, decimals, ext)).string();
      Status s = write_mesh(path, posed_cage, wo);
      if (!s) return s;
      if (written) written->push_back(path);
    }
    if (!report(progress, static_cast<double>(f + 1) / static_cast<double>(frames.size())))
      return Status::error("cancelled");
  }
  return Status::success();
}

}  // namespace cagelab
