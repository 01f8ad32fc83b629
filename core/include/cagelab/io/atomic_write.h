#pragma once
/// Saving that never corrupts: the data goes to a temporary file in the target's folder, which is
/// flushed, synced to disk and then renamed over the target. When anything fails (cannot create the
/// temporary, disk full, the writer reports an error or throws) the temporary is removed, an existing
/// target is left byte-identical and the Status names the path.
///
///   Status s = write_file_atomically("walk.txt", [&](std::ostream& os) {
///     os << "k 0\n";
///     return bool(os);
///   });
///
/// Every writer of the project (meshes, weights, animations, sessions, exports) goes through here.
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <functional>
#include <ostream>
#include <streambuf>
#include <string>
#include <vector>

#include "../precompiled.h"
#include "../status.h"

namespace cagelab {

namespace io_detail {

/// A std::streambuf writing to a POSIX file descriptor, remembering the first errno it hit.
class FdStreambuf : public std::streambuf {
 public:
  explicit FdStreambuf(int fd) : fd_(fd), buf_(1 << 16) { setp(buf_.data(), buf_.data() + buf_.size()); }
  int error() const { return err_; }
  bool flush_all() { return flush_buffer() && err_ == 0; }

 protected:
  int_type overflow(int_type ch) override {
    if (!flush_buffer()) return traits_type::eof();
    if (!traits_type::eq_int_type(ch, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(ch);
      pbump(1);
    }
    return traits_type::not_eof(ch);
  }
  int sync() override { return flush_buffer() ? 0 : -1; }
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    if (err_) return 0;
    const std::streamsize room = epptr() - pptr();
    if (n <= room) {
      std::memcpy(pptr(), s, static_cast<size_t>(n));
      pbump(static_cast<int>(n));
      return n;
    }
    if (!flush_buffer()) return 0;
    if (n < static_cast<std::streamsize>(buf_.size())) {
      std::memcpy(pptr(), s, static_cast<size_t>(n));
      pbump(static_cast<int>(n));
      return n;
    }
    return write_all(s, static_cast<size_t>(n)) ? n : 0;
  }

 private:
  bool write_all(const char* p, size_t n) {
    while (n > 0) {
      const ssize_t w = ::write(fd_, p, n);
      if (w < 0) {
        if (errno == EINTR) continue;
        err_ = errno;
        return false;
      }
      if (w == 0) {
        err_ = ENOSPC;
        return false;
      }
      p += w;
      n -= static_cast<size_t>(w);
    }
    return true;
  }
  bool flush_buffer() {
    if (err_) return false;
    const size_t n = static_cast<size_t>(pptr() - pbase());
    const bool ok = write_all(pbase(), n);
    setp(buf_.data(), buf_.data() + buf_.size());
    return ok;
  }
  int fd_;
  std::vector<char> buf_;
  int err_ = 0;
};

inline std::string errno_text(int e) { return e ? std::string(std::strerror(e)) : std::string("write error"); }

}  // namespace io_detail

/// Writes `path` atomically through `write`, which receives a stream on a temporary file in the same
/// folder and returns false to abort (the stream state is checked too). Returns an error naming the
/// path when the temporary cannot be created, the writer fails or throws, the disk is full, or the
/// rename fails; the old file, if any, is then unchanged and no temporary is left behind.
CAGELAB_INLINE Status write_file_atomically(const std::string& path, const std::function<bool(std::ostream&)>& write);

/// Writes `bytes` to `path` atomically (see above).
CAGELAB_INLINE Status write_file_atomically(const std::string& path, const std::string& bytes);

// Definitions: here in the header-only core, compiled once by core/precompiled/ when
// CAGELAB_PRECOMPILED (precompiled.h).
#if !defined(CAGELAB_PRECOMPILED) || defined(CAGELAB_COMPILE_ATOMIC_WRITE)

CAGELAB_INLINE Status write_file_atomically(const std::string& path, const std::function<bool(std::ostream&)>& write) {
  namespace fs = std::filesystem;
  if (path.empty()) return Status::error("cannot write: empty file name");
  std::error_code ec;
  fs::path target(path);
  // Write through a symbolic link to the file it points to, so the link survives.
  if (fs::is_symlink(fs::symlink_status(target, ec))) {
    fs::path resolved = fs::canonical(target, ec);
    if (!ec) target = resolved;
  }
  ec.clear();
  if (fs::is_directory(target, ec)) return Status::error(path + ": cannot write: is a directory");
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  const std::string base = target.filename().string();
  if (base.empty() || base == "." || base == "..") return Status::error(path + ": cannot write: not a file name");

  // Keep the permissions of an existing target; new files get 0666 minus the umask (via open()).
  struct stat old_st;
  const bool had_target = ::stat(target.c_str(), &old_st) == 0;

  static std::atomic<unsigned> counter{0};
  std::string tmp;
  int fd = -1;
  for (int attempt = 0; attempt < 64 && fd < 0; ++attempt) {
    const auto tick = static_cast<unsigned long long>(std::chrono::steady_clock::now().time_since_epoch().count());
    tmp = (dir / ("." + base + ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter++) + "-" +
                  std::to_string(tick % 1000000)))
              .string();
    fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0 && errno != EEXIST) break;
  }
  if (fd < 0)
    return Status::error(path + ": cannot create a file in '" + dir.string() + "' (" + io_detail::errno_text(errno) +
                         ")");
  if (had_target) (void)::fchmod(fd, old_st.st_mode & 07777);

  auto fail = [&](const std::string& why) {
    if (fd >= 0) ::close(fd);
    ::unlink(tmp.c_str());
    return Status::error(path + ": cannot write (" + why + ")");
  };

  bool ok = false;
  int err = 0;
  std::string thrown;
  {
    io_detail::FdStreambuf sb(fd);
    std::ostream os(&sb);
    try {
      ok = write(os);
    } catch (const std::exception& e) {
      ok = false;
      thrown = e.what();
    } catch (...) {
      ok = false;
      thrown = "unknown exception";
    }
    const bool flushed = sb.flush_all();
    err = sb.error();
    if (!os || !flushed) ok = false;
  }
  if (!ok) {
    if (err) return fail(io_detail::errno_text(err));
    if (!thrown.empty()) return fail(thrown);
    return fail("the data could not be written");
  }
  if (::fsync(fd) != 0) return fail(std::string("sync failed: ") + io_detail::errno_text(errno));
  const int fd_copy = fd;
  fd = -1;
  if (::close(fd_copy) != 0) return fail(std::string("close failed: ") + io_detail::errno_text(errno));
  if (::rename(tmp.c_str(), target.c_str()) != 0)
    return fail(std::string("rename failed: ") + io_detail::errno_text(errno));
  // Make the rename itself durable (best effort: some file systems do not support syncing folders).
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    (void)::fsync(dfd);
    ::close(dfd);
  }
  return Status::success();
}

CAGELAB_INLINE Status write_file_atomically(const std::string& path, const std::string& bytes) {
  return write_file_atomically(path, [&](std::ostream& os) {
    os.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    return bool(os);
  });
}

#endif  // CAGELAB_COMPILE_ATOMIC_WRITE

}  // namespace cagelab
