#pragma once
/// Small building blocks shared by the readers: whole-file loading with clear errors (FileView maps a
/// file instead of copying it: the readers parse the page cache's bytes in place), a line cursor
/// that accepts \n, \r\n and \r (mixed), strict token parsing with std::from_chars (exact: the same
/// doubles as strtod, and fast), and helpers for file extensions.
#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <istream>
#include <iterator>
#include <limits>
#include <string>
#include <string_view>
#include <system_error>

#include "../status.h"

namespace cagelab::io_detail {

/// Lower-case extension with its dot (".obj"), or "" when the name has none.
inline std::string lower_extension(const std::string& path) {
  const std::string name = std::filesystem::path(path).filename().string();
  const auto dot = name.rfind('.');
  if (dot == std::string::npos || dot == 0) return {};
  std::string ext = name.substr(dot);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return ext;
}

/// Checks that `path` names a regular, readable file; the message names the path.
inline Status check_readable_file(const std::string& path) {
  std::error_code ec;
  const auto st = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(st)) return Status::error(path + ": no such file");
  if (std::filesystem::is_directory(st)) return Status::error(path + ": is a directory, not a file");
  if (!std::filesystem::is_regular_file(st)) return Status::error(path + ": not a regular file");
  return Status::success();
}

/// Reads the whole file into `out`. Fails (naming the path) for a missing file, a directory, or a
/// file that cannot be opened or read.
inline Status read_file_to_string(const std::string& path, std::string& out) {
  Status s = check_readable_file(path);
  if (!s) return s;
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::error(path + ": cannot open for reading (" + std::strerror(errno) + ")");
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size < 0) return Status::error(path + ": cannot read");
  in.seekg(0, std::ios::beg);
  std::string data;
  data.resize(static_cast<size_t>(size));
  if (size > 0 && !in.read(&data[0], size)) return Status::error(path + ": read error");
  out.swap(data);
  return Status::success();
}

/// Reads everything left in a stream.
inline Status read_stream_to_string(std::istream& in, const std::string& name, std::string& out) {
  if (!in) return Status::error(name + ": stream is not readable");
  std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) return Status::error(name + ": read error");
  out.swap(data);
  return Status::success();
}

/// A read-only view of a whole file: memory-mapped when possible (no copy of big weight files),
/// otherwise read into memory.
class FileView {
 public:
  FileView() = default;
  FileView(const FileView&) = delete;
  FileView& operator=(const FileView&) = delete;
  ~FileView() {
    if (map_) ::munmap(map_, size_);
  }
  Status open(const std::string& path) {
    Status s = check_readable_file(path);
    if (!s) return s;
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) return Status::error(path + ": cannot open for reading (" + std::strerror(errno) + ")");
    struct stat st;
    if (::fstat(fd, &st) != 0) {
      ::close(fd);
      return Status::error(path + ": cannot read");
    }
    size_ = static_cast<size_t>(st.st_size);
    if (size_ > 0) {
      void* p = ::mmap(nullptr, size_, PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, 0);
      if (p != MAP_FAILED) {
        map_ = p;
        (void)::madvise(p, size_, MADV_SEQUENTIAL);
      }
    }
    ::close(fd);
    if (!map_) {
      size_ = 0;
      s = read_file_to_string(path, copy_);
      if (!s) return s;
    }
    return Status::success();
  }
  std::string_view view() const {
    return map_ ? std::string_view(static_cast<const char*>(map_), size_) : std::string_view(copy_);
  }

 private:
  void* map_ = nullptr;
  size_t size_ = 0;
  std::string copy_;
};

/// The readers' two public forms: parse(text, name, out) on everything left in a stream (`name`
/// prefixes every message), or on a whole file, mapped rather than copied. `parse` leaves `out`
/// unchanged on failure.
template <class Out, class Parse>
Status parse_stream(std::istream& in, const std::string& name, Out& out, Parse&& parse) {
  std::string text;
  Status s = read_stream_to_string(in, name, text);
  if (!s) return s;
  return parse(std::string_view(text), name, out);
}
template <class Out, class Parse>
Status parse_file(const std::string& path, Out& out, Parse&& parse) {
  FileView file;
  Status s = file.open(path);
  if (!s) return s;
  return parse(file.view(), path, out);
}

/// Iterates over the lines of a buffer. Line ends may be \n, \r\n or \r, mixed freely; the returned
/// line excludes them. line() is the 1-based number of the line last returned.
class LineCursor {
 public:
  explicit LineCursor(std::string_view data, size_t start = 0, long first_line = 1)
      : data_(data),
        pos_(start),
        line_(first_line - 1),
        has_cr_(start < data.size() && std::memchr(data.data() + start, '\r', data.size() - start)) {}
  bool next(std::string_view& line) {
    if (pos_ >= data_.size()) return false;
    const char* base = data_.data();
    const size_t n = data_.size();
    // The next \n, then any \r before it (memchr: fast on long lines; the second scan only when the
    // data holds a \r at all).
    const void* nl = std::memchr(base + pos_, '\n', n - pos_);
    size_t end = nl ? static_cast<size_t>(static_cast<const char*>(nl) - base) : n;
    const void* cr = has_cr_ ? std::memchr(base + pos_, '\r', end - pos_) : nullptr;
    if (cr) end = static_cast<size_t>(static_cast<const char*>(cr) - base);
    line = std::string_view(base + pos_, end - pos_);
    if (end < n && base[end] == '\r' && end + 1 < n && base[end + 1] == '\n')
      end += 2;
    else if (end < n)
      end += 1;
    pos_ = end;
    ++line_;
    return true;
  }
  long line() const { return line_; }
  size_t offset() const { return pos_; }  ///< byte offset of the next unread line
  size_t bytes_left() const { return data_.size() - std::min(pos_, data_.size()); }

 private:
  std::string_view data_;
  size_t pos_;
  long line_;
  bool has_cr_;  // a \r somewhere after the start
};

inline bool is_space(char c) { return c == ' ' || c == '\t' || c == '\v' || c == '\f'; }

/// Splits a line into whitespace-separated tokens, one at a time.
class Tokens {
 public:
  explicit Tokens(std::string_view line) : s_(line) {}
  bool next(std::string_view& tok) {
    while (p_ < s_.size() && is_space(s_[p_])) ++p_;
    if (p_ >= s_.size()) return false;
    const size_t b = p_;
    while (p_ < s_.size() && !is_space(s_[p_])) ++p_;
    tok = s_.substr(b, p_ - b);
    return true;
  }
  bool at_end() {
    while (p_ < s_.size() && is_space(s_[p_])) ++p_;
    return p_ >= s_.size();
  }
  std::string_view rest() const { return s_.substr(std::min(p_, s_.size())); }

 private:
  std::string_view s_;
  size_t p_ = 0;
};

enum class NumberError { None, Syntax, NotFinite };

/// Parses a whole token as a double (exactly as strtod would round). A leading '+' is accepted.
/// nan / inf / overflow give NotFinite; anything else that is not a number gives Syntax.
inline NumberError parse_double(std::string_view tok, double& v) {
  if (!tok.empty() && tok[0] == '+') tok.remove_prefix(1);
  if (tok.empty()) return NumberError::Syntax;
  const char* b = tok.data();
  const char* e = b + tok.size();
  double x = 0;
  auto r = std::from_chars(b, e, x, std::chars_format::general);
  if (r.ec == std::errc::result_out_of_range && r.ptr == e) {
    // Overflow is not finite; underflow (|x| below the smallest subnormal) rounds like strtod does.
    std::string tmp(tok);
    errno = 0;
    char* endp = nullptr;
    x = std::strtod(tmp.c_str(), &endp);
    if (endp != tmp.c_str() + tmp.size()) return NumberError::Syntax;
    if (!std::isfinite(x)) return NumberError::NotFinite;
    v = x;
    return NumberError::None;
  }
  if (r.ec != std::errc() || r.ptr != e) return NumberError::Syntax;
  if (!std::isfinite(x)) return NumberError::NotFinite;
  v = x;
  return NumberError::None;
}

/// Parses a whole token as a signed integer (base 10, optional leading '+').
inline bool parse_long(std::string_view tok, long long& v) {
  if (!tok.empty() && tok[0] == '+') tok.remove_prefix(1);
  if (tok.empty()) return false;
  auto r = std::from_chars(tok.data(), tok.data() + tok.size(), v);
  return r.ec == std::errc() && r.ptr == tok.data() + tok.size();
}

/// A token quoted for an error message, shortened when it is long and with bytes that are not
/// printable ASCII escaped, so messages stay one readable line.
inline std::string quote_token(std::string_view tok) {
  std::string s = "'";
  const size_t max_len = 40;
  for (size_t i = 0; i < tok.size() && i < max_len; ++i) {
    const unsigned char c = static_cast<unsigned char>(tok[i]);
    if (c >= 32 && c < 127)
      s += char(c);
    else {
      static const char* hex = "0123456789abcdef";
      s += "\\x";
      s += hex[c >> 4];
      s += hex[c & 15];
    }
  }
  if (tok.size() > max_len) s += "...";
  s += "'";
  return s;
}

/// Shortest decimal text that reads back to exactly the same double (std::to_chars).
inline void append_double(std::string& out, double v) {
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

inline bool host_little_endian() {
  const uint16_t one = 1;
  unsigned char c;
  std::memcpy(&c, &one, 1);
  return c == 1;
}

inline void append_int(std::string& out, long long v) {
  char buf[24];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

}  // namespace cagelab::io_detail
