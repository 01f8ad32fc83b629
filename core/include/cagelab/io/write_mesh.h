#pragma once
/// Mesh writers: OBJ, OFF, PLY (ascii or binary little-endian), at full precision (shortest text that
/// reads back to the same double, or raw doubles in binary PLY), always written atomically
/// (atomic_write.h), so a failed save leaves the previous file intact.
///
///   write_mesh("out.ply", mesh);                          // binary PLY
///   write_mesh("out.ply", mesh, WriteOptions{false});     // ascii PLY
///   write_mesh("out.obj", mesh);                          // format from the extension
#include <cmath>
#include <cstdint>
#include <cstring>
#include <ostream>
#include <string>

#include "../precompiled.h"
#include "../mesh.h"
#include "../status.h"
#include "atomic_write.h"
#include "text_parse.h"

namespace cagelab {

struct WriteOptions {
  bool binary_ply = true;  ///< PLY only: binary_little_endian (true) or ascii (false)
};

enum class MeshFormat { Obj, Off, PlyAscii, PlyBinary };

namespace io_detail {

/// Checks shapes, finiteness and index ranges before anything is written.
inline Status check_writable_mesh(const std::string& name, const Mesh& m) {
  if (m.V.cols() != 3 && m.V.rows() > 0) return Status::error(name + ": vertex matrix must have 3 columns");
  if (m.F.cols() != 3 && m.F.rows() > 0) return Status::error(name + ": face matrix must have 3 columns");
  if (!m.V.allFinite()) return Status::error(name + ": cannot write non-finite vertex coordinates");
  for (long i = 0; i < m.F.rows(); ++i)
    for (int c = 0; c < 3; ++c)
      if (m.F(i, c) < 0 || m.F(i, c) >= m.V.rows())
        return Status::error(name + ": face " + std::to_string(i) + " has index " + std::to_string(m.F(i, c)) +
                             " out of range (" + std::to_string(m.V.rows()) + " vertices)");
  const std::string bad_quad = quad_layout_error(m);
  if (!bad_quad.empty()) return Status::error(name + ": " + bad_quad);
  return Status::success();
}

/// Writes `buf` to `os` when it grows past a chunk, to keep memory flat on big meshes.
inline bool flush_chunk(std::ostream& os, std::string& buf, bool force = false) {
  if (force || buf.size() > (1u << 20)) {
    os.write(buf.data(), static_cast<std::streamsize>(buf.size()));
    buf.clear();
  }
  return bool(os);
}

/// The text OBJ, OFF and ascii PLY share, after their headers: one line per vertex,
/// `<vertex_prefix>x y z`, then one per face (triangle or quad, polygon_faces() order),
/// `<face_prefix>a b c` or `<quad_prefix>a b c d` with the indices plus `index_base`.
/// `b` holds what is not written yet (the header); it is flushed in chunks and at the end.
inline bool write_text_body(std::ostream& os, std::string& b, const Mesh& m, const char* vertex_prefix,
                            const char* face_prefix, const char* quad_prefix, long long index_base) {
  for (long i = 0; i < m.V.rows(); ++i) {
    b += vertex_prefix;
    append_double(b, m.V(i, 0));
    b += ' ';
    append_double(b, m.V(i, 1));
    b += ' ';
    append_double(b, m.V(i, 2));
    b += '\n';
    if (!flush_chunk(os, b)) return false;
  }
  for (const PolygonFace& f : polygon_faces(m)) {
    b += f.corners == 4 ? quad_prefix : face_prefix;
    for (int c = 0; c < f.corners; ++c) {
      if (c) b += ' ';
      append_int(b, f.v[c] + index_base);
    }
    b += '\n';
    if (!flush_chunk(os, b)) return false;
  }
  return flush_chunk(os, b, true);
}

inline bool write_obj_stream(std::ostream& os, const Mesh& m) {
  std::string b;
  b.reserve(1 << 21);
  b += "# CageLab\n";
  return write_text_body(os, b, m, "v ", "f ", "f ", 1);
}

inline bool write_off_stream(std::ostream& os, const Mesh& m) {
  std::string b;
  b.reserve(1 << 21);
  b += "OFF\n";
  append_int(b, m.V.rows());
  b += ' ';
  append_int(b, m.F.rows() - m.Q.rows());
  b += " 0\n";
  return write_text_body(os, b, m, "", "3 ", "4 ", 0);
}

template <class T>
inline void append_le(std::string& b, T v) {
  unsigned char bytes[sizeof(T)];
  std::memcpy(bytes, &v, sizeof(T));
  if (!host_little_endian())
    for (size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(bytes[i], bytes[sizeof(T) - 1 - i]);
  b.append(reinterpret_cast<const char*>(bytes), sizeof(T));
}

inline bool write_ply_stream(std::ostream& os, const Mesh& m, bool binary) {
  std::string b;
  b.reserve(1 << 21);
  b += "ply\nformat ";
  b += binary ? "binary_little_endian" : "ascii";
  b += " 1.0\ncomment CageLab\nelement vertex ";
  append_int(b, m.V.rows());
  b += "\nproperty double x\nproperty double y\nproperty double z\nelement face ";
  append_int(b, m.F.rows() - m.Q.rows());
  b += "\nproperty list uchar int vertex_indices\nend_header\n";
  if (!binary) return write_text_body(os, b, m, "", "3 ", "4 ", 0);
  for (long i = 0; i < m.V.rows(); ++i) {
    for (int c = 0; c < 3; ++c) append_le<double>(b, m.V(i, c));
    if (!flush_chunk(os, b)) return false;
  }
  for (const PolygonFace& f : polygon_faces(m)) {
    b += char(f.corners);
    for (int c = 0; c < f.corners; ++c) append_le<int32_t>(b, f.v[c]);
    if (!flush_chunk(os, b)) return false;
  }
  return flush_chunk(os, b, true);
}

}  // namespace io_detail

/// Writes `m` to a stream in the given format (no atomicity: the caller owns the stream).
CAGELAB_INLINE Status write_mesh(std::ostream& os, const std::string& name, const Mesh& m, MeshFormat format);

/// The format write_mesh picks for `path`; false for an unknown extension.
inline bool mesh_format_for(const std::string& path, const WriteOptions& opt, MeshFormat& out) {
  const std::string ext = io_detail::lower_extension(path);
  if (ext == ".obj")
    out = MeshFormat::Obj;
  else if (ext == ".off")
    out = MeshFormat::Off;
  else if (ext == ".ply")
    out = opt.binary_ply ? MeshFormat::PlyBinary : MeshFormat::PlyAscii;
  else
    return false;
  return true;
}

/// Writes `m` (V #V×3, F #F×3) to `path`, the format from the extension (.obj .off .ply, any case),
/// atomically. Fails, naming the path, for an unknown extension, out-of-range indices, non-finite
/// coordinates or any file-system error; an existing file is then left unchanged.
CAGELAB_INLINE Status write_mesh(const std::string& path, const Mesh& m, const WriteOptions& opt = {});

// Definitions: here in the header-only core, compiled once by core/precompiled/ when
// CAGELAB_PRECOMPILED (precompiled.h).
#if !defined(CAGELAB_PRECOMPILED) || defined(CAGELAB_COMPILE_WRITE_MESH)

CAGELAB_INLINE Status write_mesh(std::ostream& os, const std::string& name, const Mesh& m, MeshFormat format) {
  Status s = io_detail::check_writable_mesh(name, m);
  if (!s) return s;
  bool ok = false;
  switch (format) {
    case MeshFormat::Obj:
      ok = io_detail::write_obj_stream(os, m);
      break;
    case MeshFormat::Off:
      ok = io_detail::write_off_stream(os, m);
      break;
    case MeshFormat::PlyAscii:
      ok = io_detail::write_ply_stream(os, m, false);
      break;
    case MeshFormat::PlyBinary:
      ok = io_detail::write_ply_stream(os, m, true);
      break;
  }
  return ok ? Status::success() : Status::error(name + ": write error");
}

CAGELAB_INLINE Status write_mesh(const std::string& path, const Mesh& m, const WriteOptions& opt) {
  MeshFormat format;
  if (!mesh_format_for(path, opt, format))
    return Status::error(path + ": unknown mesh format '" + io_detail::lower_extension(path) +
                         "' (expected .obj, .off or .ply)");
  Status s = io_detail::check_writable_mesh(path, m);
  if (!s) return s;
  return write_file_atomically(path, [&](std::ostream& os) { return write_mesh(os, path, m, format).ok; });
}

#endif  // CAGELAB_COMPILE_WRITE_MESH

}  // namespace cagelab
