#include "app/io/video_export.h"

#include <unistd.h>

#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <system_error>

namespace cagelab::app {
namespace fs = std::filesystem;

namespace {

/// Single-quoted for /bin/sh.
std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) {
    if (c == '\'')
      q += "'\\''";
    else
      q += c;
  }
  return q + "'";
}

}  // namespace

bool ffmpeg_available() {
  const char* path = std::getenv("PATH");
  if (!path) return false;
  std::string p = path;
  size_t i = 0;
  while (i <= p.size()) {
    size_t j = p.find(':', i);
    if (j == std::string::npos) j = p.size();
    const std::string dir = j > i ? p.substr(i, j - i) : ".";
    const std::string exe = dir + "/ffmpeg";
    if (::access(exe.c_str(), X_OK) == 0) return true;
    i = j + 1;
  }
  return false;
}

std::string frame_file_name(const std::string& folder, long k) {
  char name[32];
  std::snprintf(name, sizeof name, "frame_%05ld.png", k);
  return (fs::path(folder) / name).string();
}

FrameWriter::~FrameWriter() {
  if (open_) cancel();
}

Status FrameWriter::open_png_sequence(const std::string& folder) {
  if (open_) return Status::error("a recording is already open");
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (!fs::is_directory(folder)) return Status::error(folder + ": cannot create the folder");
  folder_ = folder;
  video_ = false;
  frames_ = 0;
  open_ = true;
  return Status::success();
}

Status FrameWriter::open_video(const std::string& path, int width, int height, double fps) {
  if (open_) return Status::error("a recording is already open");
  if (!ffmpeg_available())
    return Status::error(path + ": ffmpeg is not on PATH (install it, or record a PNG sequence)");
  if (width <= 0 || height <= 0 || width % 2 || height % 2)
    return Status::error(path + ": the video size must be even (yuv420p), got " + std::to_string(width) + "x" +
                         std::to_string(height));
  if (!(fps > 0)) return Status::error(path + ": the frame rate must be positive");
  const fs::path target(path);
  std::error_code ec;
  if (target.has_parent_path()) fs::create_directories(target.parent_path(), ec);
  // Keep the extension so ffmpeg picks the container.
  temp_path_ = (target.parent_path() / (target.stem().string() + ".partial" + std::to_string(::getpid()) +
                                        (target.has_extension() ? target.extension().string() : ".mp4")))
                   .string();
  char rate[32];
  std::snprintf(rate, sizeof rate, "%.6g", fps);
  const std::string cmd = "ffmpeg -y -loglevel error -f rawvideo -pix_fmt rgba -s " + std::to_string(width) + "x" +
                          std::to_string(height) + " -r " + rate + " -i - -c:v libx264 -pix_fmt yuv420p " +
                          shell_quote(temp_path_);
  std::signal(SIGPIPE, SIG_IGN);  // a dying ffmpeg must give a write error, not kill the process
  pipe_ = ::popen(cmd.c_str(), "w");
  if (!pipe_) return Status::error(path + ": cannot start ffmpeg");
  path_ = path;
  width_ = width;
  height_ = height;
  video_ = true;
  frames_ = 0;
  open_ = true;
  return Status::success();
}

Status FrameWriter::write(const render::Image& frame) {
  if (!open_) return Status::error("no recording is open");
  if (!video_) {
    Status s = render::write_png(frame_file_name(folder_, frames_), frame);
    if (!s) return s;
    ++frames_;
    return s;
  }
  if (frame.width != width_ || frame.height != height_)
    return Status::error(path_ + ": frame of " + std::to_string(frame.width) + "x" + std::to_string(frame.height) +
                         ", the video is " + std::to_string(width_) + "x" + std::to_string(height_));
  if (std::fwrite(frame.rgba.data(), 1, frame.rgba.size(), pipe_) != frame.rgba.size())
    return Status::error(path_ + ": ffmpeg stopped accepting frames");
  ++frames_;
  return Status::success();
}

Status FrameWriter::finish() {
  if (!open_) return Status::error("no recording is open");
  open_ = false;
  if (!video_) return Status::success();
  const int rc = ::pclose(pipe_);
  pipe_ = nullptr;
  std::error_code ec;
  if (rc != 0) {
    fs::remove(temp_path_, ec);
    return Status::error(path_ + ": ffmpeg failed (exit status " + std::to_string(rc) + ")");
  }
  fs::rename(temp_path_, path_, ec);
  if (ec) {
    fs::remove(temp_path_, ec);
    return Status::error(path_ + ": cannot move the video into place");
  }
  return Status::success();
}

void FrameWriter::cancel() {
  if (!open_) return;
  open_ = false;
  if (video_ && pipe_) {
    ::pclose(pipe_);
    pipe_ = nullptr;
    std::error_code ec;
    fs::remove(temp_path_, ec);
  }
}

}  // namespace cagelab::app
