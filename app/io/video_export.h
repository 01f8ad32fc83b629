#pragma once
// Recording frames: a numbered PNG sequence (frame_00000.png, ...) written atomically, or an MP4
// (H.264, yuv420p) through a pipe to `ffmpeg` when it is on PATH. The writer takes frames one at a
// time, so the caller chooses the time step (fixed: no frame is skipped whatever the render speed).
#include <cstdio>
#include <string>

#include "cagelab/status.h"
#include "render/image.h"

namespace cagelab::app {

/// True when `ffmpeg` can be run (found on PATH).
bool ffmpeg_available();

/// "frame_00042.png" inside `folder`.
std::string frame_file_name(const std::string& folder, long k);

class FrameWriter {
 public:
  FrameWriter() = default;
  ~FrameWriter();  ///< cancels an unfinished recording (removes the partial video)
  FrameWriter(const FrameWriter&) = delete;
  FrameWriter& operator=(const FrameWriter&) = delete;

  /// A PNG sequence in `folder` (created when missing).
  Status open_png_sequence(const std::string& folder);
  /// An MP4 at `path`, written to a temporary name and renamed by finish(). The size must be even
  /// (yuv420p); fails with a clear message when ffmpeg is not on PATH.
  Status open_video(const std::string& path, int width, int height, double fps);

  /// Writes the next frame (same size as given to open_video for a video).
  Status write(const render::Image& frame);
  /// Closes the sequence / the pipe; the video is renamed into place when ffmpeg succeeded.
  Status finish();
  /// Stops and removes the partial video (PNG files already written stay).
  void cancel();

  bool is_open() const { return open_; }
  long frames_written() const { return frames_; }

 private:
  bool open_ = false;
  bool video_ = false;
  std::string folder_, path_, temp_path_;
  int width_ = 0, height_ = 0;
  long frames_ = 0;
  std::FILE* pipe_ = nullptr;
};

}  // namespace cagelab::app
