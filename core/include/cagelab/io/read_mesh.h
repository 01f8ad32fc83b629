#pragma once
/// Reads a triangle mesh from OBJ, OFF or PLY, chosen by the file extension (case-insensitive).
///
///   Mesh m;
///   Status s = read_mesh("cage.obj", m);   // on failure m is unchanged, s.message names file:line
///
/// Polygons are split into triangles (fan from the first corner) and `Mesh::triangulated` says so.
#include <string>

#include "../precompiled.h"
#include "../mesh.h"
#include "../status.h"
#include "read_obj.h"
#include "read_off.h"
#include "read_ply.h"
#include "text_parse.h"

namespace cagelab {

/// True when the extension of `path` is one read_mesh understands (.obj .off .ply, any case).
inline bool is_mesh_file(const std::string& path) {
  const std::string ext = io_detail::lower_extension(path);
  return ext == ".obj" || ext == ".off" || ext == ".ply";
}

/// Reads `path` into `out` (V #V×3, F #F×3, zero-based). Fails, leaving `out` unchanged, for a
/// missing file, a directory, an unreadable file, an unknown extension or any error in the data.
CAGELAB_INLINE Status read_mesh(const std::string& path, Mesh& out);

// Definitions: here in the header-only core, compiled once by core/precompiled/ when
// CAGELAB_PRECOMPILED (precompiled.h).
#if !defined(CAGELAB_PRECOMPILED) || defined(CAGELAB_COMPILE_READ_MESH)

CAGELAB_INLINE Status read_mesh(const std::string& path, Mesh& out) {
  Status s = io_detail::check_readable_file(path);
  if (!s) return s;
  const std::string ext = io_detail::lower_extension(path);
  if (ext == ".obj") return read_obj(path, out);
  if (ext == ".off") return read_off(path, out);
  if (ext == ".ply") return read_ply(path, out);
  return Status::error(path + ": unknown mesh format '" + ext + "' (expected .obj, .off or .ply)");
}

#endif  // CAGELAB_COMPILE_READ_MESH

}  // namespace cagelab
