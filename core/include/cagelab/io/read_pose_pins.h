#pragma once
/// Reading the pins of `cagelab fit-pose`: one line per pinned character vertex,
///
///   # vertex  x  y  z
///   1203  0.1 1.2 0.3
///   88    0.0 0.0 0.1
///
/// the vertex's 0-based index in the character's file order and its target position. '#' starts a
/// comment (to the end of the line); blank lines are skipped.
///
///   std::vector<PosePin> pins;
///   Status s = read_pose_pins("targets.txt", character.vertex_count(), pins);
#include <istream>
#include <string>
#include <string_view>
#include <vector>

#include "../fit_pose.h"
#include "../status.h"
#include "text_parse.h"

namespace cagelab {

/// Parses the text of a pins file (`name` names it in messages) for a character of `vertex_count`
/// vertices into `out`. Fails, leaving `out` untouched, with `name:line: what` on a malformed line (not
/// an integer and three numbers), an index out of range, a coordinate that is not finite, an index
/// given twice (naming the first line), or no pins at all.
inline Status parse_pose_pins(std::string_view text, const std::string& name, long vertex_count,
                              std::vector<PosePin>& out) {
  using namespace io_detail;
  std::vector<PosePin> pins;
  std::vector<long> first_line(static_cast<size_t>(std::max(0L, vertex_count)), 0);
  LineCursor cur(text);
  std::string_view line;
  while (cur.next(line)) {
    const size_t hash = line.find('#');
    if (hash != std::string_view::npos) line = line.substr(0, hash);
    Tokens tok(line);
    if (tok.at_end()) continue;
    const long ln = cur.line();
    std::string_view t;
    tok.next(t);
    long long index = 0;
    if (!parse_long(t, index))
      return Status::error_at(name, ln, "expected a vertex index and x y z, got " + quote_token(t));
    if (index < 0 || index >= vertex_count)
      return Status::error_at(
          name, ln,
          "vertex index " + std::to_string(index) + " out of range (" + std::to_string(vertex_count) + " vertices)");
    PosePin p;
    p.vertex = static_cast<long>(index);
    for (int d = 0; d < 3; ++d) {
      if (!tok.next(t)) return Status::error_at(name, ln, "expected x y z after vertex index " + std::to_string(index));
      const NumberError e = parse_double(t, p.target[d]);
      if (e == NumberError::NotFinite)
        return Status::error_at(name, ln, "coordinate " + quote_token(t) + " is not finite");
      if (e != NumberError::None) return Status::error_at(name, ln, "bad coordinate " + quote_token(t));
    }
    if (!tok.at_end()) return Status::error_at(name, ln, "unexpected " + quote_token(tok.rest()) + " after x y z");
    long& first = first_line[static_cast<size_t>(index)];
    if (first)
      return Status::error_at(
          name, ln, "vertex " + std::to_string(index) + " pinned twice (first on line " + std::to_string(first) + ")");
    first = ln;
    pins.push_back(p);
  }
  if (pins.empty()) return Status::error_at(name, 0, "no pins (each line: vertex index, then x y z)");
  out = std::move(pins);
  return Status::success();
}

/// The same from a stream.
inline Status read_pose_pins(std::istream& in, const std::string& name, long vertex_count, std::vector<PosePin>& out) {
  std::string text;
  Status s = io_detail::read_stream_to_string(in, name, text);
  if (!s) return s;
  return parse_pose_pins(text, name, vertex_count, out);
}

/// The same from a file.
inline Status read_pose_pins(const std::string& path, long vertex_count, std::vector<PosePin>& out) {
  std::string text;
  Status s = io_detail::read_file_to_string(path, text);
  if (!s) return s;
  return parse_pose_pins(text, path, vertex_count, out);
}

}  // namespace cagelab
