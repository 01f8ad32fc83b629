#pragma once
/// Object File Format (OFF) reader: `OFF`, `COFF`, `NOFF`, `CNOFF` headers (colour and normal fields
/// skipped), `#` comments anywhere, blank lines, counts on the header line or the next, polygons of
/// any size (fan-split from the first corner). Indices are zero-based. Each vertex and each face is
/// one line; fields after the ones needed (colours, normals) are ignored.
///
/// The declared counts are checked against the bytes left in the file before anything is allocated,
/// so a header declaring 10^12 vertices fails at once with a clear message.
#include <istream>
#include <string>
#include <vector>

#include "../precompiled.h"
#include "../mesh.h"
#include "../status.h"
#include "polygon_faces.h"
#include "text_parse.h"

namespace cagelab {

namespace io_detail {

/// The line without its `#` comment.
inline std::string_view strip_comment(std::string_view line) {
  const size_t h = line.find('#');
  return h == std::string_view::npos ? line : line.substr(0, h);
}

/// Next line with something other than blanks and comments; false at the end of the data.
inline bool next_content_line(LineCursor& cur, std::string_view& line) {
  while (cur.next(line)) {
    line = strip_comment(line);
    Tokens t(line);
    if (!t.at_end()) return true;
  }
  return false;
}

CAGELAB_INLINE Status parse_off_text(std::string_view text, const std::string& name, Mesh& out);

}  // namespace io_detail

/// Reads an OFF from a stream; `name` prefixes every message. On failure `out` is left unchanged.
CAGELAB_INLINE Status read_off(std::istream& in, const std::string& name, Mesh& out);

/// Reads an OFF file. On failure `out` is left unchanged and the message names the path and line.
CAGELAB_INLINE Status read_off(const std::string& path, Mesh& out);

// Definitions: here in the header-only core, compiled once by core/precompiled/ when
// CAGELAB_PRECOMPILED (precompiled.h).
#if !defined(CAGELAB_PRECOMPILED) || defined(CAGELAB_COMPILE_READ_OFF)

CAGELAB_INLINE Status io_detail::parse_off_text(std::string_view text, const std::string& name, Mesh& out) {
  LineCursor cur(text);
  std::string_view line;
  if (!next_content_line(cur, line)) return Status::error(name + ": empty file");
  Tokens tk(line);
  std::string_view head;
  tk.next(head);
  long long counts[3] = {0, 0, 0};
  int have = 0;
  if (head == "OFF" || head == "COFF" || head == "NOFF" || head == "CNOFF" || head == "NCOFF" || head == "STOFF" ||
      head == "STCOFF" || head == "STNOFF" || head == "STCNOFF") {
    // counts may follow on the same line
  } else {
    long long x = 0;
    if (!parse_long(head, x))
      return Status::error_at(name, cur.line(), "not an OFF file (header " + quote_token(head) + ")");
    counts[have++] = x;  // headerless OFF: the first line holds the counts
  }
  auto read_counts = [&](Tokens& t) -> Status {
    std::string_view tok;
    while (have < 3 && t.next(tok)) {
      long long x = 0;
      if (!parse_long(tok, x)) return Status::error_at(name, cur.line(), "malformed count " + quote_token(tok));
      counts[have++] = x;
    }
    return Status::success();
  };
  Status s = read_counts(tk);
  if (!s) return s;
  if (have == 0) {
    if (!next_content_line(cur, line)) return Status::error_at(name, cur.line(), "missing vertex and face counts");
    Tokens t2(line);
    s = read_counts(t2);
    if (!s) return s;
  }
  if (have < 2) return Status::error_at(name, cur.line(), "missing face count");
  const long long nv = counts[0], nf = counts[1];
  const long count_line = cur.line();
  if (nv < 0 || nf < 0) return Status::error_at(name, count_line, "negative vertex or face count");
  if (nv == 0) return Status::error_at(name, count_line, "no vertices");
  if (nf == 0) return Status::error_at(name, count_line, "no faces");
  // Each vertex needs at least "x y z" plus a line end (6 bytes), each face at least 2 (a valid one
  // needs 8, but a short malformed face should get its own message).
  const long double need = 6.0L * nv + 2.0L * nf - 1.0L;
  if (need > static_cast<long double>(cur.bytes_left()) || nv > std::numeric_limits<int>::max())
    return Status::error_at(name, count_line,
                            "declares " + std::to_string(nv) + " vertices and " + std::to_string(nf) +
                                " faces but only " + std::to_string(cur.bytes_left()) + " bytes follow");

  Eigen::MatrixXd V(nv, 3);
  for (long long i = 0; i < nv; ++i) {
    if (!next_content_line(cur, line))
      return Status::error_at(name, cur.line(),
                              "file ends after " + std::to_string(i) + " of " + std::to_string(nv) + " vertices");
    Tokens t(line);
    std::string_view tok;
    for (int c = 0; c < 3; ++c) {
      if (!t.next(tok)) return Status::error_at(name, cur.line(), "vertex has fewer than 3 coordinates");
      double x = 0;
      const NumberError e = parse_double(tok, x);
      if (e == NumberError::NotFinite)
        return Status::error_at(name, cur.line(), "vertex coordinate " + quote_token(tok) + " is not finite");
      if (e != NumberError::None)
        return Status::error_at(name, cur.line(), "malformed vertex coordinate " + quote_token(tok));
      V(i, c) = x;
    }
  }
  PolygonFaces faces;
  faces.triangles.reserve(static_cast<size_t>(3 * nf));
  std::vector<int> corners;
  for (long long f = 0; f < nf; ++f) {
    if (!next_content_line(cur, line))
      return Status::error_at(name, cur.line(),
                              "file ends after " + std::to_string(f) + " of " + std::to_string(nf) + " faces");
    Tokens t(line);
    std::string_view tok;
    t.next(tok);
    long long n = 0;
    if (!parse_long(tok, n)) return Status::error_at(name, cur.line(), "malformed face size " + quote_token(tok));
    if (n < 3)
      return Status::error_at(name, cur.line(), "face has " + std::to_string(n) + " corners, at least 3 needed");
    if (static_cast<unsigned long long>(n) > line.size())
      return Status::error_at(name, cur.line(), "face declares " + std::to_string(n) + " corners but lists fewer");
    corners.clear();
    for (long long k = 0; k < n; ++k) {
      long long idx = 0;
      if (!t.next(tok))
        return Status::error_at(name, cur.line(),
                                "face declares " + std::to_string(n) + " corners but lists " + std::to_string(k));
      if (!parse_long(tok, idx)) return Status::error_at(name, cur.line(), "malformed face index " + quote_token(tok));
      if (idx < 0 || idx >= nv)
        return Status::error_at(
            name, cur.line(),
            "face index " + std::to_string(idx) + " out of range (" + std::to_string(nv) + " vertices)");
      corners.push_back(static_cast<int>(idx));
    }
    faces.add(corners);
  }
  return finish_mesh(name, std::move(V), faces, out);
}

CAGELAB_INLINE Status read_off(std::istream& in, const std::string& name, Mesh& out) {
  return io_detail::parse_stream(in, name, out, [](std::string_view t, const std::string& n, Mesh& m) {
    return io_detail::parse_off_text(t, n, m);
  });
}

CAGELAB_INLINE Status read_off(const std::string& path, Mesh& out) {
  return io_detail::parse_file(
      path, out, [](std::string_view t, const std::string& n, Mesh& m) { return io_detail::parse_off_text(t, n, m); });
}

#endif  // CAGELAB_COMPILE_READ_OFF

}  // namespace cagelab
