#pragma once
/// Stanford PLY reader: ascii, binary_little_endian and binary_big_endian.
///
/// The `vertex` element's x, y, z may be of any scalar type (char/int8, uchar/uint8, short/int16,
/// ushort/uint16, int/int32, uint/uint32, float/float32, double/float64). The `face` element's
/// `vertex_indices` (or `vertex_index`) list may use any integer count and index type; polygons are
/// fan-split from the first corner. Every other element and property (lists too) is skipped.
///
/// Errors name the file and, for ascii data, the line; for binary data the element, its item number
/// and the byte offset in the file. Declared counts are checked against the bytes left before any
/// allocation, so a header declaring 10^12 vertices fails at once.
#include <cstdint>
#include <cstring>
#include <istream>
#include <string>
#include <type_traits>
#include <vector>

#include "../precompiled.h"
#include "../mesh.h"
#include "../status.h"
#include "polygon_faces.h"
#include "text_parse.h"

namespace cagelab {

namespace io_detail {

enum class PlyType { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64, Invalid };

inline PlyType ply_type(std::string_view s) {
  if (s == "char" || s == "int8") return PlyType::Int8;
  if (s == "uchar" || s == "uint8") return PlyType::UInt8;
  if (s == "short" || s == "int16") return PlyType::Int16;
  if (s == "ushort" || s == "uint16") return PlyType::UInt16;
  if (s == "int" || s == "int32") return PlyType::Int32;
  if (s == "uint" || s == "uint32") return PlyType::UInt32;
  if (s == "float" || s == "float32") return PlyType::Float32;
  if (s == "double" || s == "float64") return PlyType::Float64;
  return PlyType::Invalid;
}

inline size_t ply_size(PlyType t) {
  switch (t) {
    case PlyType::Int8:
    case PlyType::UInt8:
      return 1;
    case PlyType::Int16:
    case PlyType::UInt16:
      return 2;
    case PlyType::Int32:
    case PlyType::UInt32:
    case PlyType::Float32:
      return 4;
    case PlyType::Float64:
      return 8;
    default:
      return 0;
  }
}

inline bool ply_is_integer(PlyType t) {
  return t != PlyType::Float32 && t != PlyType::Float64 && t != PlyType::Invalid;
}

struct PlyProperty {
  std::string name;
  bool is_list = false;
  PlyType type = PlyType::Invalid;        ///< value type (list entries for lists)
  PlyType count_type = PlyType::Invalid;  ///< lists only
};

struct PlyElement {
  std::string name;
  long long count = 0;
  std::vector<PlyProperty> props;
  long line = 0;  ///< of its header line
};

enum class PlyFormat { Ascii, BinaryLE, BinaryBE };

/// Reads one binary scalar at p (which has at least ply_size(t) bytes) as a T: any type as a double;
/// as an integer (exact for 32-bit values), the integer types only (0 for the float types).
template <class T>
T ply_read_binary_as(const unsigned char* p, PlyType t, bool swap) {
  unsigned char b[8];
  const size_t n = ply_size(t);
  if (swap)
    for (size_t i = 0; i < n; ++i) b[i] = p[n - 1 - i];
  else
    std::memcpy(b, p, n);
  const auto as = [&](auto v) {
    std::memcpy(&v, b, sizeof v);
    return static_cast<T>(v);
  };
  switch (t) {
    case PlyType::Int8:
      return as(int8_t{});
    case PlyType::UInt8:
      return as(uint8_t{});
    case PlyType::Int16:
      return as(int16_t{});
    case PlyType::UInt16:
      return as(uint16_t{});
    case PlyType::Int32:
      return as(int32_t{});
    case PlyType::UInt32:
      return as(uint32_t{});
    case PlyType::Float32:
      if constexpr (std::is_floating_point_v<T>)
        return as(float{});
      else
        return 0;
    case PlyType::Float64:
      if constexpr (std::is_floating_point_v<T>)
        return as(double{});
      else
        return 0;
    default:
      return 0;
  }
}

inline double ply_read_binary(const unsigned char* p, PlyType t, bool swap) {
  return ply_read_binary_as<double>(p, t, swap);
}
inline long long ply_read_binary_int(const unsigned char* p, PlyType t, bool swap) {
  return ply_read_binary_as<long long>(p, t, swap);
}

/// Whitespace-separated tokens of ascii PLY data (line structure is not required), with line numbers.
class PlyAsciiTokens {
 public:
  PlyAsciiTokens(std::string_view data, size_t start, long line) : d_(data), p_(start), line_(line) {}
  bool next(std::string_view& tok) {
    while (p_ < d_.size()) {
      const char c = d_[p_];
      if (c == '\n') {
        ++line_;
        ++p_;
      } else if (c == '\r') {
        ++line_;
        ++p_;
        if (p_ < d_.size() && d_[p_] == '\n') ++p_;
      } else if (is_space(c)) {
        ++p_;
      } else {
        break;
      }
    }
    if (p_ >= d_.size()) return false;
    const size_t b = p_;
    while (p_ < d_.size() && !is_space(d_[p_]) && d_[p_] != '\n' && d_[p_] != '\r') ++p_;
    tok = d_.substr(b, p_ - b);
    return true;
  }
  long line() const { return line_; }
  size_t bytes_left() const { return d_.size() - std::min(p_, d_.size()); }

 private:
  std::string_view d_;
  size_t p_;
  long line_;
};

/// Where the mesh is in a PLY's elements: the vertex and face elements, x, y, z and the index list.
struct PlyFields {
  int vertex = -1, face = -1;
  int x = -1, y = -1, z = -1, indices = -1;
  /// The axis of property k of the vertex element (0, 1, 2), or -1.
  int axis(int k) const { return k == x ? 0 : k == y ? 1 : k == z ? 2 : -1; }
};

/// A PLY's header: its format, its elements and where the data begins (byte offset, line).
struct PlyHeader {
  PlyFormat format = PlyFormat::Ascii;
  std::vector<PlyElement> elements;
  size_t data_start = 0;
  long data_line = 0;
};

/// Reads the header of `data` (up to end_header).
CAGELAB_INLINE Status parse_ply_header(std::string_view data, const std::string& name, PlyHeader& h);

/// Finds the vertex and face elements and their x, y, z and vertex_indices properties.
inline Status locate_ply_fields(const PlyHeader& h, const std::string& name, PlyFields& f) {
  const std::vector<PlyElement>& elements = h.elements;
  int &vi = f.vertex, &fi = f.face, &px = f.x, &py = f.y, &pz = f.z, &pf = f.indices;
  for (size_t i = 0; i < elements.size(); ++i) {
    if (elements[i].name == "vertex" && vi < 0) vi = static_cast<int>(i);
    if (elements[i].name == "face" && fi < 0) fi = static_cast<int>(i);
  }
  if (vi < 0 || elements[vi].count == 0) return Status::error(name + ": no vertices");
  if (fi < 0 || elements[fi].count == 0) return Status::error(name + ": no faces");
  for (size_t k = 0; k < elements[vi].props.size(); ++k) {
    const PlyProperty& p = elements[vi].props[k];
    int* slot = p.name == "x" ? &px : p.name == "y" ? &py : p.name == "z" ? &pz : nullptr;
    if (slot && *slot < 0) {
      if (p.is_list) return Status::error(name + ": vertex property " + p.name + " is a list");
      *slot = static_cast<int>(k);
    }
  }
  if (px < 0 || py < 0 || pz < 0) return Status::error(name + ": vertex element lacks x, y or z");
  for (size_t k = 0; k < elements[fi].props.size(); ++k) {
    const PlyProperty& p = elements[fi].props[k];
    if ((p.name == "vertex_indices" || p.name == "vertex_index") && pf < 0) {
      if (!p.is_list) return Status::error(name + ": face property " + p.name + " is not a list");
      if (!ply_is_integer(p.type)) return Status::error(name + ": face indices are not of an integer type");
      pf = static_cast<int>(k);
    }
  }
  if (pf < 0) return Status::error(name + ": face element has no vertex_indices list");
  return Status::success();
}

/// Fails when the smallest data the header declares would not fit in the bytes after it (before
/// anything is allocated from the declared counts).
inline Status check_ply_counts(const PlyHeader& h, const PlyFields& f, size_t data_size, const std::string& name) {
  const std::vector<PlyElement>& elements = h.elements;
  const long long nv = elements[static_cast<size_t>(f.vertex)].count, nf = elements[static_cast<size_t>(f.face)].count;
  const size_t bytes_left = data_size - h.data_start;
  long double need = 0;
  for (size_t i = 0; i < elements.size(); ++i) {
    long double per = 0;
    for (size_t k = 0; k < elements[i].props.size(); ++k) {
      const PlyProperty& p = elements[i].props[k];
      // The smallest possible item: one digit and a separator per ascii value, empty lists; a short
      // malformed face then still gets its own message.
      if (h.format == PlyFormat::Ascii)
        per += 2;
      else
        per += p.is_list ? ply_size(p.count_type) : ply_size(p.type);
    }
    need += per * static_cast<long double>(elements[i].count);
  }
  if (h.format == PlyFormat::Ascii) need -= 1;
  if (need > static_cast<long double>(bytes_left))
    return Status::error(name + ": header declares " + std::to_string(nv) + " vertices and " + std::to_string(nf) +
                         " faces but only " + std::to_string(bytes_left) + " bytes of data follow");
  if (nv > std::numeric_limits<int>::max())
    return Status::error(name + ": too many vertices (" + std::to_string(nv) + ")");
  return Status::success();
}

/// The mesh being read: V sized from the header, faces added as their lists are read and checked.
struct PlyMeshSink {
  Eigen::MatrixXd V;
  PolygonFaces faces;  // grows with the data actually read, never from the declared count alone
  std::vector<long long> corners;
  /// Adds `corners` as a face, or fails through where(message) (which names the place).
  template <class Where>
  Status add_face(Where&& where) {
    const long long nv = V.rows();
    if (corners.size() < 3) return where("face has " + std::to_string(corners.size()) + " corners, at least 3 needed");
    for (long long c : corners)
      if (c < 0 || c >= nv)
        return where("face index " + std::to_string(c) + " out of range (" + std::to_string(nv) + " vertices)");
    faces.add(corners);
    return Status::success();
  }
};

/// Reads the data of an ascii PLY into `m`.
inline Status read_ply_ascii(std::string_view data, const std::string& name, const PlyHeader& h, const PlyFields& f,
                             PlyMeshSink& m) {
  PlyAsciiTokens tk(data, h.data_start, h.data_line);
  std::string_view tok;
  for (size_t ei = 0; ei < h.elements.size(); ++ei) {
    const PlyElement& e = h.elements[ei];
    for (long long item = 0; item < e.count; ++item) {
      for (size_t k = 0; k < e.props.size(); ++k) {
        const PlyProperty& p = e.props[k];
        auto where = [&](const std::string& what) { return Status::error_at(name, tk.line(), what); };
        if (!tk.next(tok))
          return Status::error_at(
              name, tk.line(),
              "file ends in element '" + e.name + "' " + std::to_string(item) + " of " + std::to_string(e.count));
        if (p.is_list) {
          long long n = 0;
          if (!parse_long(tok, n) || n < 0) return where("malformed list count " + quote_token(tok));
          if (static_cast<unsigned long long>(n) > tk.bytes_left())
            return where("list declares " + std::to_string(n) + " entries but the file is shorter");
          const bool is_faces = static_cast<int>(ei) == f.face && static_cast<int>(k) == f.indices;
          if (is_faces) m.corners.clear();
          for (long long j = 0; j < n; ++j) {
            if (!tk.next(tok)) return where("file ends inside a list");
            if (is_faces) {
              long long idx = 0;
              if (!parse_long(tok, idx)) return where("malformed face index " + quote_token(tok));
              m.corners.push_back(idx);
            }
          }
          if (is_faces) {
            Status s = m.add_face(where);
            if (!s) return s;
          }
        } else if (static_cast<int>(ei) == f.vertex && f.axis(static_cast<int>(k)) >= 0) {
          double x = 0;
          const NumberError err = parse_double(tok, x);
          if (err == NumberError::NotFinite) return where("vertex coordinate " + quote_token(tok) + " is not finite");
          if (err != NumberError::None) return where("malformed vertex coordinate " + quote_token(tok));
          m.V(item, f.axis(static_cast<int>(k))) = x;
        }
        // other scalar properties: the token is skipped
      }
    }
  }
  return Status::success();
}

/// Reads the data of a binary PLY (either byte order) into `m`.
inline Status read_ply_binary(std::string_view data, const std::string& name, const PlyHeader& h, const PlyFields& f,
                              PlyMeshSink& m) {
  const bool swap = (h.format == PlyFormat::BinaryBE) == host_little_endian();
  const unsigned char* base = reinterpret_cast<const unsigned char*>(data.data());
  size_t pos = h.data_start;
  const size_t end = data.size();
  for (size_t ei = 0; ei < h.elements.size(); ++ei) {
    const PlyElement& e = h.elements[ei];
    for (long long item = 0; item < e.count; ++item) {
      const size_t item_pos = pos;
      auto where = [&](const std::string& what) {
        return Status::error(name + ": element '" + e.name + "' " + std::to_string(item) + " (byte offset " +
                             std::to_string(item_pos) + "): " + what);
      };
      for (size_t k = 0; k < e.props.size(); ++k) {
        const PlyProperty& p = e.props[k];
        if (p.is_list) {
          const size_t cs = ply_size(p.count_type);
          if (end - pos < cs) return where("file ends inside the element (truncated data)");
          const long long n = ply_read_binary_int(base + pos, p.count_type, swap);
          pos += cs;
          if (n < 0) return where("negative list count");
          const size_t es = ply_size(p.type);
          if (static_cast<unsigned long long>(n) > (end - pos) / es)
            return where("list of " + std::to_string(n) + " entries runs past the end of the file (truncated data)");
          const bool is_faces = static_cast<int>(ei) == f.face && static_cast<int>(k) == f.indices;
          if (is_faces) {
            m.corners.clear();
            for (long long j = 0; j < n; ++j)
              m.corners.push_back(ply_read_binary_int(base + pos + j * es, p.type, swap));
            Status s = m.add_face(where);
            if (!s) return s;
          }
          pos += static_cast<size_t>(n) * es;
        } else {
          const size_t s = ply_size(p.type);
          if (end - pos < s) return where("file ends inside the element (truncated data)");
          if (static_cast<int>(ei) == f.vertex && f.axis(static_cast<int>(k)) >= 0) {
            const double x = ply_read_binary(base + pos, p.type, swap);
            if (!std::isfinite(x)) return where("vertex coordinate is not finite");
            m.V(item, f.axis(static_cast<int>(k))) = x;
          }
          pos += s;
        }
      }
    }
  }
  return Status::success();
}

CAGELAB_INLINE Status parse_ply_data(std::string_view data, const std::string& name, Mesh& out);

}  // namespace io_detail

/// Reads a PLY from a stream; `name` prefixes every message. On failure `out` is left unchanged.
CAGELAB_INLINE Status read_ply(std::istream& in, const std::string& name, Mesh& out);

/// Reads a PLY file. On failure `out` is left unchanged and the message names the path and the line
/// (ascii) or element and byte offset (binary).
CAGELAB_INLINE Status read_ply(const std::string& path, Mesh& out);

// Definitions: here in the header-only core, compiled once by core/precompiled/ when
// CAGELAB_PRECOMPILED (precompiled.h).
#if !defined(CAGELAB_PRECOMPILED) || defined(CAGELAB_COMPILE_READ_PLY)

CAGELAB_INLINE Status io_detail::parse_ply_header(std::string_view data, const std::string& name, PlyHeader& h) {
  LineCursor cur(data);
  std::string_view line;
  {
    std::string_view magic;
    const bool got = cur.next(line);
    Tokens t(line);  // tolerate trailing blanks after the magic word
    if (!got || !t.next(magic) || magic != "ply" || !t.at_end())
      return Status::error_at(name, 1, "not a PLY file (missing 'ply' magic)");
  }
  PlyFormat& format = h.format;
  bool have_format = false, have_end = false;
  std::vector<PlyElement>& elements = h.elements;
  while (cur.next(line)) {
    Tokens t(line);
    std::string_view key;
    if (!t.next(key)) continue;
    if (key == "comment" || key == "obj_info") continue;
    if (key == "end_header") {
      have_end = true;
      break;
    }
    if (key == "format") {
      std::string_view f, ver;
      t.next(f);
      t.next(ver);
      if (f == "ascii")
        format = PlyFormat::Ascii;
      else if (f == "binary_little_endian")
        format = PlyFormat::BinaryLE;
      else if (f == "binary_big_endian")
        format = PlyFormat::BinaryBE;
      else
        return Status::error_at(name, cur.line(), "unknown PLY format " + quote_token(f));
      have_format = true;
    } else if (key == "element") {
      std::string_view en, cnt;
      PlyElement e;
      if (!t.next(en) || !t.next(cnt) || !parse_long(cnt, e.count) || e.count < 0)
        return Status::error_at(name, cur.line(), "malformed element line");
      e.name = std::string(en);
      e.line = cur.line();
      elements.push_back(std::move(e));
    } else if (key == "property") {
      if (elements.empty()) return Status::error_at(name, cur.line(), "property before any element");
      PlyProperty p;
      std::string_view a, b, c, d;
      if (!t.next(a)) return Status::error_at(name, cur.line(), "malformed property line");
      if (a == "list") {
        if (!t.next(b) || !t.next(c) || !t.next(d))
          return Status::error_at(name, cur.line(), "malformed list property");
        p.is_list = true;
        p.count_type = ply_type(b);
        p.type = ply_type(c);
        p.name = std::string(d);
        if (!ply_is_integer(p.count_type))
          return Status::error_at(name, cur.line(), "list count type " + quote_token(b) + " is not an integer type");
        if (p.type == PlyType::Invalid) return Status::error_at(name, cur.line(), "unknown type " + quote_token(c));
      } else {
        if (!t.next(b)) return Status::error_at(name, cur.line(), "malformed property line");
        p.type = ply_type(a);
        p.name = std::string(b);
        if (p.type == PlyType::Invalid) return Status::error_at(name, cur.line(), "unknown type " + quote_token(a));
      }
      elements.back().props.push_back(std::move(p));
    } else {
      return Status::error_at(name, cur.line(), "unexpected header line " + quote_token(key));
    }
  }
  if (!have_end) return Status::error(name + ": missing end_header");
  if (!have_format) return Status::error(name + ": missing format line");
  // Items without properties take no bytes: a huge count of them would only spin the readers.
  for (const PlyElement& e : elements)
    if (e.count > 0 && e.props.empty())
      return Status::error_at(name, e.line,
                              "element '" + e.name + "' has " + std::to_string(e.count) + " items but no properties");
  h.data_start = cur.offset();
  h.data_line = cur.line() + 1;
  return Status::success();
}

CAGELAB_INLINE Status io_detail::parse_ply_data(std::string_view data, const std::string& name, Mesh& out) {
  PlyHeader h;
  Status s = parse_ply_header(data, name, h);
  if (!s) return s;
  PlyFields f;
  s = locate_ply_fields(h, name, f);
  if (!s) return s;
  s = check_ply_counts(h, f, data.size(), name);
  if (!s) return s;
  PlyMeshSink m;
  m.V.resize(h.elements[static_cast<size_t>(f.vertex)].count, 3);
  s = h.format == PlyFormat::Ascii ? read_ply_ascii(data, name, h, f, m) : read_ply_binary(data, name, h, f, m);
  if (!s) return s;
  return finish_mesh(name, std::move(m.V), m.faces, out);
}

CAGELAB_INLINE Status read_ply(std::istream& in, const std::string& name, Mesh& out) {
  return io_detail::parse_stream(in, name, out, [](std::string_view t, const std::string& n, Mesh& m) {
    return io_detail::parse_ply_data(t, n, m);
  });
}

CAGELAB_INLINE Status read_ply(const std::string& path, Mesh& out) {
  return io_detail::parse_file(
      path, out, [](std::string_view t, const std::string& n, Mesh& m) { return io_detail::parse_ply_data(t, n, m); });
}

#endif  // CAGELAB_COMPILE_READ_PLY

}  // namespace cagelab
