#pragma once
/// Result of a core operation that can fail on user data. The core never prints, exits or throws on
/// bad input: it returns a Status whose message names the file and line, e.g.
/// `cage.obj:12: face index 9 out of range (8 vertices)`.
#include <string>
#include <utility>
#include <vector>

namespace cagelab {

struct [[nodiscard]] Status {
  bool ok = true;
  std::string message;                ///< empty when ok
  std::vector<std::string> warnings;  ///< non-fatal remarks (kept also on success)

  static Status success() { return {}; }
  static Status error(std::string msg) {
    Status s;
    s.ok = false;
    s.message = std::move(msg);
    return s;
  }
  /// `file:line: what` (line 0 means "the whole file" and is left out).
  static Status error_at(const std::string& file, long line, const std::string& what) {
    return error(line > 0 ? file + ":" + std::to_string(line) + ": " + what : file + ": " + what);
  }
  explicit operator bool() const { return ok; }
};

}  // namespace cagelab
