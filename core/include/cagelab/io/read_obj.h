#pragma once
/// Wavefront OBJ reader: the project's own parser of the `v` and `f` lines (every other line is skipped),
/// so that every error names its line and every coordinate is read exactly; big files are parsed in
/// pieces on all cores, with the messages a single pass would give.
///
/// Accepts `f a b c`, `f a/b/c`, `f a//c`, `f a/b`, negative (relative) indices and polygons of any
/// size (fan-split from the first corner; `Mesh::triangulated` is then true). Vertex order is the
/// file's. Rejects, with `file:line:`, index 0, indices out of range, faces with fewer than three
/// corners, NaN/inf or malformed coordinates, and files without vertices or faces.
///
/// Why not tinyobjloader: Debian's build (rc10) only warns about out-of-range indices, never reports
/// line numbers, and parses numbers with its own routine; the coordinates here are parsed with
/// std::from_chars so that a file written at full precision reads back bit for bit.
#include <algorithm>
#include <limits>
#include <string>
#include <thread>
#include <vector>

#include "../precompiled.h"
#include "../mesh.h"
#include "../status.h"
#include "polygon_faces.h"
#include "text_parse.h"

namespace cagelab {

namespace io_detail {

/// Validates one face corner token (`v`, `v/t`, `v//n`, `v/t/n`) and returns its vertex index.
inline bool parse_obj_corner(std::string_view tok, long long& v_index) {
  const size_t s1 = tok.find('/');
  if (!parse_long(tok.substr(0, s1), v_index)) return false;
  if (s1 == std::string_view::npos) return true;
  std::string_view rest = tok.substr(s1 + 1);
  const size_t s2 = rest.find('/');
  long long dummy = 0;
  std::string_view t = rest.substr(0, s2);
  if (s2 == std::string_view::npos) return parse_long(t, dummy);  // v/t
  if (!t.empty() && !parse_long(t, dummy)) return false;          // v/t/n or v//n
  std::string_view n = rest.substr(s2 + 1);
  if (n.find('/') != std::string_view::npos) return false;
  return n.empty() ? !t.empty() : parse_long(n, dummy);
}

/// One piece of an OBJ text, cut after a \n: its lines are numbered from `first_line`, its vertices
/// from `first_vertex` (both counted by count_obj_chunk, so the pieces parse independently).
struct ObjChunk {
  std::string_view text;
  long first_line = 1;
  long long first_vertex = 0;
  long lines = 0;
  size_t vertices = 0, faces = 0;  ///< lines whose first token is `v`, `f`
  PolygonFaces polygons;
  Status status;
};

/// True when the first token of `line` is the one-letter key `key`.
inline bool obj_key_is(std::string_view line, char key) {
  size_t p = 0;
  while (p < line.size() && is_space(line[p])) ++p;
  return p < line.size() && line[p] == key && (p + 1 == line.size() || is_space(line[p + 1]));
}

/// Counts the lines of a chunk, and those that `parse_obj_chunk` reads as vertices and faces (the same
/// test of the first token), so that V and the face list are allocated once and each chunk knows where
/// its vertices go.
inline void count_obj_chunk(ObjChunk& c) {
  LineCursor cur(c.text);
  std::string_view line;
  while (cur.next(line)) {
    if (obj_key_is(line, 'v'))
      ++c.vertices;
    else if (obj_key_is(line, 'f'))
      ++c.faces;
  }
  c.lines = cur.line();
}

/// Parses the `v` and `f` lines of a chunk: vertices into rows first_vertex… of V (sized for the whole
/// file), faces into c.polygons (relative indices resolved against the vertices before them in the
/// whole file, positive ones checked against all of its vertices). Stops at the chunk's first error,
/// in c.status.
inline void parse_obj_chunk(ObjChunk& c, const std::string& name, Eigen::MatrixXd& V) {
  LineCursor cur(c.text, 0, c.first_line);
  std::string_view line;
  std::vector<long long> corners;
  long long nv = c.first_vertex;              // vertices so far in the file
  c.polygons.triangles.reserve(3 * c.faces);  // more only for polygons of four corners or more
  const auto fail = [&](const std::string& what) { c.status = Status::error_at(name, cur.line(), what); };
  while (cur.next(line)) {
    Tokens tk(line);
    std::string_view key;
    if (!tk.next(key)) continue;
    if (key == "v") {
      double xyz[3];
      std::string_view tok;
      int n = 0;
      while (tk.next(tok)) {
        double x = 0;
        const NumberError e = parse_double(tok, x);
        if (e == NumberError::NotFinite) return fail("vertex coordinate " + quote_token(tok) + " is not finite");
        if (e != NumberError::None) return fail("malformed vertex coordinate " + quote_token(tok));
        if (n < 3) xyz[n] = x;
        ++n;
      }
      if (n < 3) return fail("vertex has " + std::to_string(n) + " coordinates, expected 3");
      for (int k = 0; k < 3; ++k) V(nv, k) = xyz[k];
      ++nv;
    } else if (key == "f") {
      corners.clear();
      std::string_view tok;
      while (tk.next(tok)) {
        long long idx = 0;
        if (!parse_obj_corner(tok, idx)) {
          const std::string_view v = tok.substr(0, tok.find('/'));
          const bool digits = !v.empty() && std::all_of(v.begin() + (v[0] == '-' || v[0] == '+'), v.end(),
                                                        [](char ch) { return ch >= '0' && ch <= '9'; });
          if (digits && v.size() > 9) return fail("face index " + quote_token(v) + " out of range");
          return fail("malformed face corner " + quote_token(tok));
        }
        if (idx == 0) return fail("face index 0 (OBJ indices start at 1)");
        if (idx < 0) {
          if (-idx > nv)
            return fail("face index " + std::to_string(idx) + " out of range (" + std::to_string(nv) +
                        " vertices so far)");
          idx = nv + idx;
        } else {
          // Forward references are tolerated: the index is checked against the whole file's count.
          if (idx > V.rows())
            return fail("face index " + std::to_string(idx) + " out of range (" + std::to_string(V.rows()) +
                        " vertices)");
          idx = idx - 1;
        }
        corners.push_back(idx);
      }
      if (corners.size() < 3) return fail("face has " + std::to_string(corners.size()) + " corners, at least 3 needed");
      for (long long idx : corners)
        if (idx >= std::numeric_limits<int>::max())
          return fail("face index " + std::to_string(idx + 1) + " out of range");
      c.polygons.add(corners);
    }
  }
}

/// Parses an OBJ text held in memory. `name` is used in messages. A big text is cut into one chunk per
/// hardware thread at line starts (after a \n); the chunks are counted, then parsed, in parallel, and
/// the first error in file order is reported, as a single pass would.
/// `pieces` > 0 cuts the text into that many chunks whatever its size (for tests).
CAGELAB_INLINE Status parse_obj_text(std::string_view text, const std::string& name, Mesh& out, size_t pieces = 0);

}  // namespace io_detail

/// Reads an OBJ from a stream; `name` (usually the file name) prefixes every message.
/// On failure `out` is left unchanged.
CAGELAB_INLINE Status read_obj(std::istream& in, const std::string& name, Mesh& out);

/// Reads an OBJ file. On failure `out` is left unchanged and the message names the path (and line).
CAGELAB_INLINE Status read_obj(const std::string& path, Mesh& out);

// Definitions: here in the header-only core, compiled once by core/precompiled/ when
// CAGELAB_PRECOMPILED (precompiled.h).
#if !defined(CAGELAB_PRECOMPILED) || defined(CAGELAB_COMPILE_READ_OBJ)

CAGELAB_INLINE Status io_detail::parse_obj_text(std::string_view text, const std::string& name, Mesh& out,
                                                size_t pieces) {
  constexpr size_t kChunkBytes = size_t(8) << 20;  // below this a thread costs more than it saves
  const size_t hw = std::max(1u, std::thread::hardware_concurrency());
  if (pieces == 0) pieces = std::clamp<size_t>(text.size() / kChunkBytes, 1, hw);
  std::vector<ObjChunk> chunks;
  size_t begin = 0;
  for (size_t t = 1; t <= pieces && begin < text.size(); ++t) {
    size_t end = std::max(begin, t == pieces ? text.size() : text.size() * t / pieces);
    if (end < text.size()) {
      const void* nl = std::memchr(text.data() + end, '\n', text.size() - end);
      end = nl ? static_cast<size_t>(static_cast<const char*>(nl) - text.data()) + 1 : text.size();
    }
    ObjChunk c;
    c.text = text.substr(begin, end - begin);
    chunks.push_back(std::move(c));
    begin = end;
  }
  const auto each_chunk = [&](auto&& fn) {
    std::vector<std::thread> pool;
    for (size_t k = 1; k < chunks.size(); ++k) pool.emplace_back([&, k] { fn(chunks[k]); });
    if (!chunks.empty()) fn(chunks[0]);
    for (std::thread& th : pool) th.join();
  };
  each_chunk([](ObjChunk& c) { count_obj_chunk(c); });
  long line = 1;
  long long nv = 0;
  for (ObjChunk& c : chunks) {
    c.first_line = line;
    c.first_vertex = nv;
    line += c.lines;
    nv += static_cast<long long>(c.vertices);
  }
  Eigen::MatrixXd V(nv, 3);
  each_chunk([&](ObjChunk& c) { parse_obj_chunk(c, name, V); });
  for (const ObjChunk& c : chunks)
    if (!c.status) return c.status;
  PolygonFaces faces = chunks.empty() ? PolygonFaces() : std::move(chunks.front().polygons);
  for (size_t k = 1; k < chunks.size(); ++k) faces.append(chunks[k].polygons);
  return finish_mesh(name, std::move(V), faces, out);
}

CAGELAB_INLINE Status read_obj(std::istream& in, const std::string& name, Mesh& out) {
  return io_detail::parse_stream(in, name, out, [](std::string_view t, const std::string& n, Mesh& m) {
    return io_detail::parse_obj_text(t, n, m);
  });
}

CAGELAB_INLINE Status read_obj(const std::string& path, Mesh& out) {
  return io_detail::parse_file(
      path, out, [](std::string_view t, const std::string& n, Mesh& m) { return io_detail::parse_obj_text(t, n, m); });
}

#endif  // CAGELAB_COMPILE_READ_OBJ

}  // namespace cagelab
