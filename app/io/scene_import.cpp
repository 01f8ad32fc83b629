#include "app/io/scene_import.h"

#include <assimp/config.h>
#include <assimp/scene.h>
#include <zlib.h>

#include <Eigen/Dense>
#include <algorithm>
#include <assimp/Exporter.hpp>
#include <assimp/Importer.hpp>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <ostream>
#include <limits>
#include <map>
#include <memory>
#include <sstream>
#include <string_view>
#include <type_traits>
#include <unordered_map>

#include "cagelab/io/atomic_write.h"
#include "cagelab/io/text_parse.h"

namespace cagelab::app {
namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return s;
}

// ---------------------------------------------------------------------------------------------
// FBX files as stored: a tree of named nodes. Only the numbers of `Vertices` and
// `PolygonVertexIndex` (and, in ASCII 7.x, of their `a:` child) are kept.

struct FbxNode {
  std::string name;
  std::vector<double> numbers;
  std::vector<FbxNode> children;
};

bool keeps_numbers(const std::string& name) { return name == "Vertices" || name == "PolygonVertexIndex"; }

constexpr int kMaxFbxDepth = 64;

// ---- ASCII ----

class FbxAsciiReader {
 public:
  FbxAsciiReader(std::string_view data, const std::string& name) : d_(data), name_(name) {}

  Status read(FbxNode& root) {
    Status s = read_children(root, false, 0);
    if (!s) return s;
    if (pos_ < d_.size()) return error("unexpected '}'");
    return Status::success();
  }

 private:
  enum class Tok { End, Key, Value, Comma, Open, Close };

  Status error(const std::string& what) const { return Status::error_at(name_, line_, what); }

  void skip_space() {
    while (pos_ < d_.size()) {
      const char c = d_[pos_];
      if (c == '\n') {
        ++line_;
        ++pos_;
      } else if (c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f') {
        ++pos_;
      } else if (c == ';') {
        while (pos_ < d_.size() && d_[pos_] != '\n') ++pos_;
      } else {
        break;
      }
    }
  }

  // Reads the next token; for Key and Value, `text` is its text (a string without its quotes).
  Status next(Tok& t, std::string_view& text, bool& quoted) {
    skip_space();
    quoted = false;
    if (pos_ >= d_.size()) {
      t = Tok::End;
      return Status::success();
    }
    const char c = d_[pos_];
    if (c == '{' || c == '}' || c == ',') {
      ++pos_;
      t = c == '{' ? Tok::Open : c == '}' ? Tok::Close : Tok::Comma;
      return Status::success();
    }
    if (c == '"') {
      const size_t end = d_.find('"', pos_ + 1);
      if (end == std::string_view::npos) return error("unterminated string");
      text = d_.substr(pos_ + 1, end - pos_ - 1);
      for (char x : text) line_ += x == '\n';
      pos_ = end + 1;
      quoted = true;
      t = Tok::Value;
      return Status::success();
    }
    const size_t start = pos_;
    while (pos_ < d_.size()) {
      const char x = d_[pos_];
      if (x == ' ' || x == '\t' || x == '\r' || x == '\n' || x == '\v' || x == '\f' || x == '{' || x == '}' ||
          x == ',' || x == '"' || x == ';' || x == ':')
        break;
      ++pos_;
    }
    text = d_.substr(start, pos_ - start);
    if (pos_ < d_.size() && d_[pos_] == ':') {
      ++pos_;
      t = Tok::Key;
      return Status::success();
    }
    if (text.empty()) return error("unexpected character " + io_detail::quote_token(d_.substr(pos_, 1)));
    t = Tok::Value;
    return Status::success();
  }

  // Children until the matching '}' (or the end of the file at depth 0).
  Status read_children(FbxNode& parent, bool keep, int depth) {
    if (depth > kMaxFbxDepth) return error("nodes nested too deeply");
    Tok t;
    std::string_view text;
    bool quoted;
    for (;;) {
      Status s = next(t, text, quoted);
      if (!s) return s;
      if (t == Tok::End) {
        if (depth > 0) return error("missing '}' at the end of the file");
        return Status::success();
      }
      if (t == Tok::Close) {
        if (depth == 0) {
          --pos_;  // reported by read()
          return Status::success();
        }
        return Status::success();
      }
      if (t != Tok::Key) return error("expected a name followed by ':', got " + io_detail::quote_token(text));
      parent.children.emplace_back();
      FbxNode& node = parent.children.back();
      node.name = std::string(text);
      const bool keep_here = keeps_numbers(node.name) || (keep && node.name == "a");
      // Properties: values separated by commas (across lines), then an optional { children }.
      bool expect_value = true;
      for (;;) {
        const size_t save_pos = pos_;
        const long save_line = line_;
        s = next(t, text, quoted);
        if (!s) return s;
        if (t == Tok::Value && expect_value) {
          if (keep_here && !quoted && !text.empty() && text[0] != '*') {
            double v = 0;
            if (io_detail::parse_double(text, v) != io_detail::NumberError::None)
              return error("number expected in " + node.name + ", got " + io_detail::quote_token(text));
            node.numbers.push_back(v);
          }
          expect_value = false;
          continue;
        }
        if (t == Tok::Comma) {  // also a leading one, as in `Content: , "..."`
          expect_value = true;
          continue;
        }
        if (t == Tok::Open) {
          s = read_children(node, keep_here, depth + 1);
          if (!s) return s;
          break;
        }
        // Anything else starts the next node (or closes the parent): give it back.
        pos_ = save_pos;
        line_ = save_line;
        break;
      }
    }
  }

  std::string_view d_;
  const std::string& name_;
  size_t pos_ = 0;
  long line_ = 1;
};

// ---- binary ----

class FbxBinaryReader {
 public:
  FbxBinaryReader(std::string_view data, const std::string& name) : d_(data), name_(name) {}

  static bool is_binary(std::string_view d) {
    static const char magic[] = "Kaydara FBX Binary  ";
    return d.size() >= 27 && d.compare(0, sizeof magic - 1, magic) == 0;
  }

  Status read(FbxNode& root) {
    const uint32_t version = u32(23);
    wide_ = version >= 7500;
    size_t pos = 27;
    for (;;) {
      bool end = false;
      Status s = read_record(pos, root, 0, end);
      if (!s) return s;
      if (end) break;
    }
    return Status::success();
  }

 private:
  Status error(size_t at, const std::string& what) const {
    return Status::error(name_ + ": byte " + std::to_string(at) + ": " + what);
  }
  uint64_t le(size_t at, int n) const {
    uint64_t v = 0;
    for (int i = n - 1; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(d_[at + static_cast<size_t>(i)]);
    return v;
  }
  uint32_t u32(size_t at) const { return static_cast<uint32_t>(le(at, 4)); }

  // One node record at `pos` (advanced past it). A null record, or the end of the data at the top
  // level (files without the final null record), sets `end`.
  Status read_record(size_t& pos, FbxNode& parent, int depth, bool& end) {
    if (depth > kMaxFbxDepth) return error(pos, "nodes nested too deeply");
    const size_t header = wide_ ? 25 : 13;
    if (pos + header > d_.size()) {
      if (depth == 0) {
        end = true;
        return Status::success();
      }
      return error(pos, "truncated node record");
    }
    const int w = wide_ ? 8 : 4;
    const uint64_t end_offset = le(pos, w);
    const uint64_t num_props = le(pos + static_cast<size_t>(w), w);
    const uint64_t props_len = le(pos + 2 * static_cast<size_t>(w), w);
    const size_t name_len = static_cast<unsigned char>(d_[pos + 3 * static_cast<size_t>(w)]);
    if (end_offset == 0) {
      pos += header;
      end = true;
      return Status::success();
    }
    const size_t start = pos;
    if (end_offset > d_.size() || end_offset < start + header + name_len)
      return error(start, "node end offset " + std::to_string(end_offset) + " out of range (" +
                              std::to_string(d_.size()) + " bytes)");
    pos += header;
    parent.children.emplace_back();
    FbxNode& node = parent.children.back();
    node.name.assign(d_.data() + pos, name_len);
    pos += name_len;
    const size_t props_end = pos + props_len;
    if (props_len > end_offset - pos) return error(start, "property list runs past the node");
    const bool keep = keeps_numbers(node.name);
    for (uint64_t i = 0; i < num_props; ++i) {
      Status s = read_property(pos, props_end, keep, node);
      if (!s) return s;
    }
    pos = props_end;
    while (pos < end_offset) {
      bool child_end = false;
      Status s = read_record(pos, node, depth + 1, child_end);
      if (!s) return s;
      if (child_end) break;
      if (pos > end_offset) return error(start, "child node runs past its parent");
    }
    pos = static_cast<size_t>(end_offset);
    return Status::success();
  }

  Status read_property(size_t& pos, size_t end, bool keep, FbxNode& node) {
    if (pos >= end) return error(pos, "property list shorter than its count");
    const char type = d_[pos++];
    auto need = [&](size_t n) { return n <= end - pos; };
    size_t scalar = 0;
    switch (type) {
      case 'C':
        scalar = 1;
        break;
      case 'Y':
        scalar = 2;
        break;
      case 'I':
      case 'F':
        scalar = 4;
        break;
      case 'D':
      case 'L':
        scalar = 8;
        break;
      default:
        break;
    }
    if (scalar) {
      if (!need(scalar)) return error(pos, "truncated property");
      pos += scalar;
      return Status::success();
    }
    if (type == 'S' || type == 'R') {
      if (!need(4)) return error(pos, "truncated property");
      const size_t len = u32(pos);
      pos += 4;
      if (!need(len)) return error(pos, "string or raw property runs past its node");
      pos += len;
      return Status::success();
    }
    if (type == 'f' || type == 'd' || type == 'l' || type == 'i' || type == 'b') {
      if (!need(12)) return error(pos, "truncated array header");
      const uint64_t count = u32(pos), encoding = u32(pos + 4), stored = u32(pos + 8);
      pos += 12;
      if (!need(stored)) return error(pos, "array data runs past its node");
      const size_t elem = type == 'd' || type == 'l' ? 8 : type == 'b' ? 1 : 4;
      const std::string_view raw = d_.substr(pos, stored);
      pos += stored;
      if (!keep || type == 'b') return Status::success();
      const uint64_t bytes = count * elem;
      if (bytes > (uint64_t(1) << 31))
        return error(pos, "array of " + std::to_string(count) + " elements is too large");
      std::string inflated;
      std::string_view body = raw;
      if (encoding == 1) {
        inflated.resize(static_cast<size_t>(bytes));
        uLongf out_len = static_cast<uLongf>(bytes);
        const int z = uncompress(reinterpret_cast<Bytef*>(inflated.data()), &out_len,
                                 reinterpret_cast<const Bytef*>(raw.data()), static_cast<uLong>(raw.size()));
        if (z != Z_OK || out_len != bytes) return error(pos, "cannot inflate a compressed array of " + node.name);
        body = inflated;
      } else if (encoding != 0) {
        return error(pos, "unknown array encoding " + std::to_string(encoding));
      } else if (raw.size() != bytes) {
        return error(pos,
                     "array of " + std::to_string(count) + " elements holds " + std::to_string(raw.size()) + " bytes");
      }
      node.numbers.reserve(node.numbers.size() + static_cast<size_t>(count));
      for (size_t k = 0; k < count; ++k) {
        const uint64_t bits = le_view(body, k * elem, static_cast<int>(elem));
        double v = 0;
        if (type == 'd') {
          std::memcpy(&v, &bits, 8);
        } else if (type == 'f') {
          const uint32_t b32 = static_cast<uint32_t>(bits);
          float f;
          std::memcpy(&f, &b32, 4);
          v = f;
        } else if (type == 'l') {
          v = static_cast<double>(static_cast<int64_t>(bits));
        } else {
          v = static_cast<double>(static_cast<int32_t>(static_cast<uint32_t>(bits)));
        }
        node.numbers.push_back(v);
      }
      return Status::success();
    }
    return error(pos - 1, "unknown property type " + io_detail::quote_token(std::string_view(&type, 1)));
  }

  static uint64_t le_view(std::string_view b, size_t at, int n) {
    uint64_t v = 0;
    for (int i = n - 1; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(b[at + static_cast<size_t>(i)]);
    return v;
  }

  std::string_view d_;
  const std::string& name_;
  bool wide_ = false;
};

const std::vector<double>* numbers_of(const FbxNode& n) {
  if (!n.numbers.empty()) return &n.numbers;
  for (const FbxNode& c : n.children)
    if (c.name == "a") return &c.numbers;
  return &n.numbers;
}

void collect_polygon_meshes(const FbxNode& n, std::vector<StoredPolygonMesh>& out) {
  const FbxNode* verts = nullptr;
  const FbxNode* pvi = nullptr;
  for (const FbxNode& c : n.children) {
    if (c.name == "Vertices" && !verts) verts = &c;
    if (c.name == "PolygonVertexIndex" && !pvi) pvi = &c;
  }
  if (verts && pvi) {
    const std::vector<double>& P = *numbers_of(*verts);
    const std::vector<double>& I = *numbers_of(*pvi);
    StoredPolygonMesh m;
    bool ok = P.size() % 3 == 0 && !P.empty() && P.size() / 3 < size_t(std::numeric_limits<int>::max());
    const long long nv = static_cast<long long>(P.size() / 3);
    m.corners.reserve(I.size());
    int size = 0;
    for (size_t k = 0; ok && k < I.size(); ++k) {
      const double x = I[k];
      if (!(x == std::floor(x)) || std::abs(x) > 2147483648.0) {
        ok = false;
        break;
      }
      long long idx = static_cast<long long>(x);
      const bool last = idx < 0;
      if (last) idx = -idx - 1;
      if (idx >= nv) {
        ok = false;
        break;
      }
      m.corners.push_back(static_cast<int>(idx));
      ++size;
      if (last) {
        m.polygon_sizes.push_back(size);
        size = 0;
      }
    }
    if (ok && size > 0) m.polygon_sizes.push_back(size);
    if (ok) {
      m.positions = P;
      out.push_back(std::move(m));
    }
  }
  for (const FbxNode& c : n.children) collect_polygon_meshes(c, out);
}

// ---------------------------------------------------------------------------------------------
// Collada files as stored: just enough XML for <mesh> elements (sources, vertices, polygons).

struct XmlElement {
  std::string name;
  std::vector<std::pair<std::string, std::string>> attributes;
  std::string text;
  std::vector<XmlElement> children;

  std::string attribute(const std::string& key) const {
    for (const auto& a : attributes)
      if (a.first == key) return a.second;
    return {};
  }
  const XmlElement* child(const std::string& n) const {
    for (const XmlElement& c : children)
      if (c.name == n) return &c;
    return nullptr;
  }
};

class XmlReader {
 public:
  XmlReader(std::string_view data, const std::string& name) : d_(data), name_(name) {}

  Status read(XmlElement& root) { return content(root, 0); }

 private:
  Status error(const std::string& what) const {
    long line = 1;
    for (size_t i = 0; i < std::min(pos_, d_.size()); ++i) line += d_[i] == '\n';
    return Status::error_at(name_, line, what);
  }
  bool starts(std::string_view s) const { return d_.compare(pos_, s.size(), s) == 0; }
  Status skip_past(std::string_view end) {
    const size_t e = d_.find(end, pos_);
    if (e == std::string_view::npos) return error("missing " + std::string(end));
    pos_ = e + end.size();
    return Status::success();
  }
  static bool name_char(char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.' || c == ':';
  }
  std::string read_name() {
    const size_t start = pos_;
    while (pos_ < d_.size() && name_char(d_[pos_])) ++pos_;
    std::string n(d_.substr(start, pos_ - start));
    const size_t colon = n.rfind(':');  // drop a namespace prefix
    return colon == std::string::npos ? n : n.substr(colon + 1);
  }
  void skip_space() {
    while (pos_ < d_.size() && std::isspace(static_cast<unsigned char>(d_[pos_]))) ++pos_;
  }

  // Children and text of `parent` up to its end tag (or the end of the data at depth 0).
  Status content(XmlElement& parent, int depth) {
    if (depth > 256) return error("elements nested too deeply");
    while (pos_ < d_.size()) {
      if (d_[pos_] != '<') {
        const size_t e = std::min(d_.find('<', pos_), d_.size());
        parent.text.append(d_.data() + pos_, e - pos_);
        pos_ = e;
        continue;
      }
      Status s;
      if (starts("<!--")) {
        s = skip_past("-->");
      } else if (starts("<![CDATA[")) {
        const size_t e = d_.find("]]>", pos_);
        if (e == std::string_view::npos) return error("unterminated CDATA");
        parent.text.append(d_.data() + pos_ + 9, e - pos_ - 9);
        pos_ = e + 3;
      } else if (starts("<?")) {
        s = skip_past("?>");
      } else if (starts("<!")) {
        s = skip_past(">");
      } else if (starts("</")) {
        pos_ += 2;
        const std::string n = read_name();
        if (depth == 0 || n != parent.name) return error("unexpected </" + n + ">");
        return skip_past(">");
      } else {
        ++pos_;
        XmlElement e;
        e.name = read_name();
        if (e.name.empty()) return error("malformed tag");
        for (;;) {
          skip_space();
          if (pos_ >= d_.size()) return error("unterminated <" + e.name + ">");
          if (d_[pos_] == '/' || d_[pos_] == '>') break;
          std::string key = read_name();
          skip_space();
          if (key.empty() || pos_ >= d_.size() || d_[pos_] != '=')
            return error("malformed attribute in <" + e.name + ">");
          ++pos_;
          skip_space();
          if (pos_ >= d_.size() || (d_[pos_] != '"' && d_[pos_] != '\'')) return error("unquoted attribute value");
          const char q = d_[pos_++];
          const size_t end = d_.find(q, pos_);
          if (end == std::string_view::npos) return error("unterminated attribute value");
          e.attributes.emplace_back(std::move(key), std::string(d_.substr(pos_, end - pos_)));
          pos_ = end + 1;
        }
        if (d_[pos_] == '/') {
          pos_ += 2;  // "/>"
        } else {
          ++pos_;
          s = content(e, depth + 1);
        }
        parent.children.push_back(std::move(e));
      }
      if (!s) return s;
    }
    if (depth > 0) return error("missing </" + parent.name + ">");
    return Status::success();
  }

  std::string_view d_;
  const std::string& name_;
  size_t pos_ = 0;
};

template <class T>
bool parse_numbers(const std::string& text, std::vector<T>& out) {
  const char* p = text.data();
  const char* end = p + text.size();
  for (;;) {
    while (p < end && std::isspace(static_cast<unsigned char>(*p))) ++p;
    if (p >= end) return true;
    const char* q = p;
    while (q < end && !std::isspace(static_cast<unsigned char>(*q))) ++q;
    const std::string_view tok(p, static_cast<size_t>(q - p));
    if constexpr (std::is_same_v<T, double>) {
      double v = 0;
      if (io_detail::parse_double(tok, v) != io_detail::NumberError::None) return false;
      out.push_back(v);
    } else {
      long long v = 0;
      if (!io_detail::parse_long(tok, v) || v < 0 || v > std::numeric_limits<int>::max()) return false;
      out.push_back(static_cast<T>(v));
    }
    p = q;
  }
}

std::string strip_hash(const std::string& s) { return !s.empty() && s[0] == '#' ? s.substr(1) : s; }

// One stored polygon mesh per <mesh>, its primitive elements (triangles, polylist, polygons) one
// after the other in file order; a <mesh> this cannot follow is left out.
void collect_collada_meshes(const XmlElement& e, std::vector<StoredPolygonMesh>& out) {
  if (e.name == "mesh") {
    std::map<std::string, std::vector<double>> positions_of;  // source id -> x y z ...
    for (const XmlElement& c : e.children) {
      if (c.name != "source") continue;
      const XmlElement* fa = c.child("float_array");
      std::vector<double> values;
      if (!fa || !parse_numbers(fa->text, values)) continue;
      size_t stride = 3, offset = 0, count = values.size() / 3;
      if (const XmlElement* tc = c.child("technique_common"))
        if (const XmlElement* acc = tc->child("accessor")) {
          long long v = 0;
          if (io_detail::parse_long(acc->attribute("stride"), v) && v >= 3) stride = static_cast<size_t>(v);
          if (io_detail::parse_long(acc->attribute("offset"), v) && v >= 0) offset = static_cast<size_t>(v);
          if (io_detail::parse_long(acc->attribute("count"), v) && v >= 0) count = static_cast<size_t>(v);
        }
      if (count > 0 && offset + (count - 1) * stride + 3 > values.size()) continue;
      std::vector<double> P(3 * count);
      for (size_t i = 0; i < count; ++i)
        for (size_t a = 0; a < 3; ++a) P[3 * i + a] = values[offset + i * stride + a];
      positions_of[c.attribute("id")] = std::move(P);
    }
    std::string vertices_id, position_source;
    if (const XmlElement* v = e.child("vertices")) {
      vertices_id = v->attribute("id");
      for (const XmlElement& in : v->children)
        if (in.name == "input" && in.attribute("semantic") == "POSITION")
          position_source = strip_hash(in.attribute("source"));
    }
    auto it = positions_of.find(position_source);
    if (it == positions_of.end()) return;
    StoredPolygonMesh m;
    m.positions = it->second;
    const long long nv = static_cast<long long>(m.positions.size() / 3);
    for (const XmlElement& prim : e.children) {
      if (prim.name != "triangles" && prim.name != "polylist" && prim.name != "polygons") continue;
      long long stride = 1, vertex_offset = -1, v = 0;
      for (const XmlElement& in : prim.children) {
        if (in.name != "input") continue;
        long long off = 0;
        if (!in.attribute("offset").empty() && !io_detail::parse_long(in.attribute("offset"), off)) return;
        stride = std::max(stride, off + 1);
        if (in.attribute("semantic") == "VERTEX") {
          if (strip_hash(in.attribute("source")) != vertices_id) return;
          vertex_offset = off;
        }
      }
      if (vertex_offset < 0 || stride > 64) return;
      std::vector<std::vector<int>> ps;
      for (const XmlElement& pc : prim.children)
        if (pc.name == "p") {
          ps.emplace_back();
          if (!parse_numbers(pc.text, ps.back())) return;
        }
      std::vector<int> sizes;
      if (prim.name == "polygons") {
        for (const auto& p : ps) sizes.push_back(static_cast<int>(p.size() / static_cast<size_t>(stride)));
      } else if (ps.size() == 1) {
        const long long corners = static_cast<long long>(ps[0].size()) / stride;
        if (prim.name == "triangles") {
          sizes.assign(static_cast<size_t>(corners / 3), 3);
        } else {
          const XmlElement* vc = prim.child("vcount");
          if (!vc || !parse_numbers(vc->text, sizes)) return;
        }
      } else if (!ps.empty()) {
        return;
      }
      std::vector<int> all;
      for (const auto& p : ps) all.insert(all.end(), p.begin(), p.end());
      long long used = 0;
      for (int sz : sizes) {
        if (sz < 1) return;  // an empty (or negative) polygon: not a geometry to match against
        used += sz;
      }
      if (used * stride > static_cast<long long>(all.size())) return;
      for (long long k = 0; k < used; ++k) {
        v = all[static_cast<size_t>(k * stride + vertex_offset)];
        if (v < 0 || v >= nv) return;
        m.corners.push_back(static_cast<int>(v));
      }
      m.polygon_sizes.insert(m.polygon_sizes.end(), sizes.begin(), sizes.end());
    }
    if (!m.corners.empty()) out.push_back(std::move(m));
    return;
  }
  for (const XmlElement& c : e.children) collect_collada_meshes(c, out);
}

// ---------------------------------------------------------------------------------------------
// From assimp meshes to entries.

Eigen::Matrix4d to_eigen(const aiMatrix4x4& m) {
  Eigen::Matrix4d e;
  e << m.a1, m.a2, m.a3, m.a4, m.b1, m.b2, m.b3, m.b4, m.c1, m.c2, m.c3, m.c4, m.d1, m.d2, m.d3, m.d4;
  return e;
}

/// Stored vertex of every vertex assimp returned, found by matching the mesh's faces, in order, to
/// a subsequence of a stored geometry's polygons (assimp splits a geometry by material, keeping the
/// polygon order within each part). Returns the geometry's index, or -1.
long match_stored_polygons(const aiMesh& m, const std::vector<StoredPolygonMesh>& stored, std::vector<int>& vertex_of) {
  for (size_t s = 0; s < stored.size(); ++s) {
    const StoredPolygonMesh& g = stored[s];
    double scale = 0;
    for (double x : g.positions) scale = std::max(scale, std::abs(x));
    // assimp keeps single-precision positions: allow a few float roundings of the largest coordinate.
    const double tol = 1e-6 * std::max(scale, std::numeric_limits<double>::min());
    std::vector<int> map(m.mNumVertices, -1);
    size_t p = 0, offset = 0;
    bool ok = true;
    for (unsigned f = 0; f < m.mNumFaces && ok; ++f) {
      const aiFace& face = m.mFaces[f];
      if (face.mNumIndices < 3) continue;  // points and lines are dropped anyway
      bool found = false;
      while (p < g.polygon_sizes.size() && !found) {
        const size_t n = static_cast<size_t>(g.polygon_sizes[p]);
        if (n == face.mNumIndices) {
          bool same = true;
          for (size_t k = 0; k < n && same; ++k) {
            const unsigned vi = face.mIndices[k];
            const int sv = g.corners[offset + k];
            const aiVector3D& a = m.mVertices[vi];
            const double* b = &g.positions[3 * static_cast<size_t>(sv)];
            same = std::abs(a.x - b[0]) <= tol && std::abs(a.y - b[1]) <= tol && std::abs(a.z - b[2]) <= tol &&
                   (map[vi] < 0 || map[vi] == sv);
          }
          if (same) {
            for (size_t k = 0; k < n; ++k) map[face.mIndices[k]] = g.corners[offset + k];
            found = true;
          }
        }
        offset += n;
        ++p;
      }
      ok = found;
    }
    if (!ok) continue;
    vertex_of = std::move(map);
    return static_cast<long>(s);
  }
  return -1;
}

bool per_corner_layout(const aiMesh& m) {
  unsigned next = 0;
  for (unsigned f = 0; f < m.mNumFaces; ++f)
    for (unsigned k = 0; k < m.mFaces[f].mNumIndices; ++k)
      if (m.mFaces[f].mIndices[k] != next++) return false;
  return next == m.mNumVertices;
}

struct EntryBuilder {
  std::vector<double> positions;  // local coordinates, 3 per vertex
  std::vector<std::vector<int>> polygons;
  std::map<long, int> stored_block;  // stored geometry -> first vertex of its block
  bool stored_order = true;
};

std::string format_of(const std::string& ext) {
  if (ext == ".fbx") return "FBX";
  if (ext == ".gltf") return "glTF";
  if (ext == ".glb") return "GLB";
  if (ext == ".dae") return "Collada";
  return "scene";
}

std::string describe_entry(const SceneFile& s, long i) {
  const SceneMeshInfo& m = s.meshes[static_cast<size_t>(i)];
  std::ostringstream o;
  o << "[" << i << "] " << (m.node_name.empty() ? "(unnamed node)" : "'" + m.node_name + "'") << ": " << m.vertices
    << " vertices, " << m.faces << " faces";
  return o.str();
}

std::string list_entries(const SceneFile& s) {
  std::string out;
  for (size_t i = 0; i < s.meshes.size(); ++i) out += (i ? "; " : "") + describe_entry(s, static_cast<long>(i));
  return out;
}

// Entries matching `name`: exact, else any case, else (when `contains`) containing it in any case.
std::vector<long> find_by_name(const SceneFile& s, const std::string& name, bool contains, std::string& rule) {
  std::vector<long> hit;
  for (size_t i = 0; i < s.meshes.size(); ++i)
    if (s.meshes[i].node_name == name) hit.push_back(static_cast<long>(i));
  rule = "named " + name;
  if (!hit.empty()) return hit;
  const std::string ln = lower(name);
  for (size_t i = 0; i < s.meshes.size(); ++i)
    if (lower(s.meshes[i].node_name) == ln) hit.push_back(static_cast<long>(i));
  rule = "named " + ln + " (any case)";
  if (!hit.empty() || !contains) return hit;
  for (size_t i = 0; i < s.meshes.size(); ++i)
    if (lower(s.meshes[i].node_name).find(ln) != std::string::npos) hit.push_back(static_cast<long>(i));
  rule = "whose name contains \"" + ln + "\"";
  return hit;
}

Status pick_one(const SceneFile& s, long index, const std::string& what, long& out) {
  if (index < 0 || index >= static_cast<long>(s.meshes.size()))
    return Status::error(s.path + ": there is no mesh " + std::to_string(index) + " to use as the " + what +
                         " (the file holds " + std::to_string(s.meshes.size()) + ": " + list_entries(s) + ")");
  out = index;
  return Status::success();
}

// The picks and how they were made, for print_scene_info.
Status pick_with_reasons(const SceneFile& s, const SceneChoice& choice, long& character, long& cage,
                         std::string& character_why, std::string& cage_why) {
  long cg = -1, ch = -1;
  if (choice.cage >= 0) {
    Status st = pick_one(s, choice.cage, "cage", cg);
    if (!st) return st;
    cage_why = "chosen";
  } else {
    std::string rule;
    const std::vector<long> hit = find_by_name(s, "Cage", true, rule);
    if (hit.empty())
      return Status::error(s.path +
                           ": no node named Cage (in any case, or containing \"cage\") holds a mesh; choose "
                           "the cage among the file's " +
                           std::to_string(s.meshes.size()) + " meshes: " + list_entries(s));
    if (hit.size() > 1) {
      std::string which;
      for (long h : hit) which += (which.empty() ? "" : "; ") + describe_entry(s, h);
      return Status::error(s.path + ": " + std::to_string(hit.size()) + " nodes " + rule + " could be the cage (" +
                           which + "); choose one");
    }
    cg = hit[0];
    cage_why = "node " + rule;
  }
  if (choice.character >= 0) {
    Status st = pick_one(s, choice.character, "character", ch);
    if (!st) return st;
    character_why = "chosen";
  } else {
    std::string rule;
    std::vector<long> hit = find_by_name(s, "Character", false, rule);
    hit.erase(std::remove(hit.begin(), hit.end(), cg), hit.end());
    if (hit.size() > 1) {
      std::string which;
      for (long h : hit) which += (which.empty() ? "" : "; ") + describe_entry(s, h);
      return Status::error(s.path + ": " + std::to_string(hit.size()) + " nodes " + rule + " could be the character (" +
                           which + "); choose one");
    }
    if (hit.size() == 1) {
      ch = hit[0];
      character_why = "node " + rule;
    } else {
      for (size_t i = 0; i < s.meshes.size(); ++i)
        if (static_cast<long>(i) != cg && (ch < 0 || s.meshes[i].vertices > s.meshes[static_cast<size_t>(ch)].vertices))
          ch = static_cast<long>(i);
      if (ch < 0)
        return Status::error(s.path + ": the file holds only the cage (" + describe_entry(s, cg) +
                             "); no mesh is left for the character");
      character_why = "no node named Character: the largest mesh other than the cage";
    }
  }
  if (ch == cg)
    return Status::error(s.path + ": the character and the cage would be the same mesh (" + describe_entry(s, ch) +
                         ")");
  character = ch;
  cage = cg;
  return Status::success();
}

aiMesh* to_ai_mesh(const Mesh& m, const char* name) {
  auto* a = new aiMesh;
  a->mName = name;
  a->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
  a->mMaterialIndex = 0;
  a->mNumVertices = static_cast<unsigned>(m.V.rows());
  a->mVertices = new aiVector3D[a->mNumVertices];
  for (unsigned i = 0; i < a->mNumVertices; ++i)
    a->mVertices[i] =
        aiVector3D(static_cast<ai_real>(m.V(i, 0)), static_cast<ai_real>(m.V(i, 1)), static_cast<ai_real>(m.V(i, 2)));
  a->mNumFaces = static_cast<unsigned>(m.F.rows());
  a->mFaces = new aiFace[a->mNumFaces];
  for (unsigned f = 0; f < a->mNumFaces; ++f) {
    a->mFaces[f].mNumIndices = 3;
    a->mFaces[f].mIndices = new unsigned[3];
    for (int k = 0; k < 3; ++k) a->mFaces[f].mIndices[k] = static_cast<unsigned>(m.F(f, k));
  }
  return a;
}

}  // namespace

bool is_scene_file(const std::string& path) {
  const std::string ext = io_detail::lower_extension(path);
  return ext == ".fbx" || ext == ".gltf" || ext == ".glb" || ext == ".dae";
}

Status read_fbx_polygon_meshes(const std::string& bytes, const std::string& name, std::vector<StoredPolygonMesh>& out) {
  FbxNode root;
  Status s = FbxBinaryReader::is_binary(bytes) ? FbxBinaryReader(bytes, name).read(root)
                                               : FbxAsciiReader(bytes, name).read(root);
  if (!s) return s;
  std::vector<StoredPolygonMesh> found;
  collect_polygon_meshes(root, found);
  out.swap(found);
  return Status::success();
}

Status read_collada_polygon_meshes(const std::string& bytes, const std::string& name,
                                   std::vector<StoredPolygonMesh>& out) {
  XmlElement root;
  Status s = XmlReader(bytes, name).read(root);
  if (!s) return s;
  std::vector<StoredPolygonMesh> found;
  collect_collada_meshes(root, found);
  out.swap(found);
  return Status::success();
}

Status read_scene(const std::string& path, SceneFile& out) {
  Status s = io_detail::check_readable_file(path);
  if (!s) return s;
  const std::string ext = io_detail::lower_extension(path);
  if (!is_scene_file(path)) return Status::error(path + ": not a scene file (expected .fbx, .gltf, .glb or .dae)");

  Assimp::Importer importer;
  importer.SetPropertyBool(AI_CONFIG_IMPORT_FBX_PRESERVE_PIVOTS, false);  // no $AssimpFbx$ helper nodes
  importer.SetPropertyBool(AI_CONFIG_IMPORT_FBX_READ_ANIMATIONS, false);
  importer.SetPropertyBool(AI_CONFIG_IMPORT_FBX_READ_CAMERAS, false);
  importer.SetPropertyBool(AI_CONFIG_IMPORT_FBX_READ_LIGHTS, false);
  importer.SetPropertyBool(AI_CONFIG_IMPORT_FBX_READ_TEXTURES, false);
  // No post-processing at all: every step that could touch vertices (join, split, sort, triangulate)
  // would break the vertex order that weight and animation files rely on.
  const aiScene* sc = importer.ReadFile(path, 0);
  if (!sc || !sc->mRootNode) {
    std::string why = importer.GetErrorString();
    if (why.empty()) why = "unknown error";
    return Status::error(path + ": cannot read the scene (" + why + ")");
  }

  // assimp's FBX and Collada importers split vertices per face corner: read the stored geometries
  // to undo it.
  std::vector<StoredPolygonMesh> stored;
  Status warn;
  if (ext == ".fbx" || ext == ".dae") {
    std::string bytes;
    Status r = io_detail::read_file_to_string(path, bytes);
    if (r)
      r = ext == ".fbx" ? read_fbx_polygon_meshes(bytes, path, stored)
                        : read_collada_polygon_meshes(bytes, path, stored);
    if (!r) {
      stored.clear();
      warn.warnings.push_back(path + ": cannot read the stored geometry (" + r.message +
                              "); vertices are re-welded in order of first use");
    }
  }
  const bool splits_corners = ext == ".fbx" || ext == ".dae";

  SceneFile scene;
  scene.path = path;
  scene.format = format_of(ext);
  scene.assimp_mesh_count = sc->mNumMeshes;
  long dropped = 0, rewelded = 0;
  Status failure;

  std::function<void(const aiNode*, const Eigen::Matrix4d&, int, const std::string&)> visit =
      [&](const aiNode* node, const Eigen::Matrix4d& parent, int depth, const std::string& parent_path) {
        if (!failure || depth > 1000) return;
        const Eigen::Matrix4d M = parent * to_eigen(node->mTransformation);
        std::string name = node->mName.C_Str();
        // assimp's FBX pivot helpers ("Character_$AssimpFbx$_Translation") stand for their model.
        const size_t helper = name.find("_$AssimpFbx$");
        if (helper != std::string::npos) name.erase(helper);
        const std::string node_path = parent_path.empty() ? name : parent_path + "/" + name;
        SceneNodeInfo ni;
        ni.name = name;
        ni.depth = depth;
        ni.mesh_count = static_cast<int>(node->mNumMeshes);
        const size_t node_index = scene.nodes.size();
        scene.nodes.push_back(ni);

        EntryBuilder b;
        std::string mesh_names;
        int meshes_used = 0;
        for (unsigned k = 0; k < node->mNumMeshes; ++k) {
          if (node->mMeshes[k] >= sc->mNumMeshes) {
            failure = Status::error(path + ": node '" + name + "' refers to mesh " + std::to_string(node->mMeshes[k]) +
                                    " of " + std::to_string(sc->mNumMeshes));
            return;
          }
          const aiMesh& m = *sc->mMeshes[node->mMeshes[k]];
          for (unsigned f = 0; f < m.mNumFaces; ++f)
            for (unsigned c = 0; c < m.mFaces[f].mNumIndices; ++c)
              if (m.mFaces[f].mIndices[c] >= m.mNumVertices) {
                failure =
                    Status::error(path + ": mesh '" + std::string(m.mName.C_Str()) + "' face " + std::to_string(f) +
                                  " refers to vertex " + std::to_string(m.mFaces[f].mIndices[c]) + " of " +
                                  std::to_string(m.mNumVertices));
                return;
              }
          mesh_names += (mesh_names.empty() ? "" : " + ") + std::string(m.mName.C_Str());
          ++meshes_used;
          // vertex_of[i]: the entry vertex of assimp vertex i.
          std::vector<int> vertex_of(m.mNumVertices, -1);
          std::vector<int> stored_of;
          const long g = stored.empty() ? -1 : match_stored_polygons(m, stored, stored_of);
          if (g >= 0) {
            auto it = b.stored_block.find(g);
            int base;
            if (it != b.stored_block.end()) {
              base = it->second;
            } else {
              base = static_cast<int>(b.positions.size() / 3);
              b.stored_block[g] = base;
              const std::vector<double>& P = stored[static_cast<size_t>(g)].positions;
              b.positions.insert(b.positions.end(), P.begin(), P.end());
            }
            for (unsigned i = 0; i < m.mNumVertices; ++i)
              if (stored_of[i] >= 0) vertex_of[i] = base + stored_of[i];
          } else if (splits_corners && per_corner_layout(m) && m.mNumFaces > 0) {
            // Re-weld: bit-identical positions become one vertex, in order of first use.
            struct Key {
              float x, y, z;
              bool operator<(const Key& o) const { return std::memcmp(this, &o, sizeof(Key)) < 0; }
            };
            std::map<Key, int> seen;
            for (unsigned i = 0; i < m.mNumVertices; ++i) {
              Key key{m.mVertices[i].x, m.mVertices[i].y, m.mVertices[i].z};
              auto [it, fresh] = seen.emplace(key, static_cast<int>(b.positions.size() / 3));
              if (fresh) {
                b.positions.push_back(m.mVertices[i].x);
                b.positions.push_back(m.mVertices[i].y);
                b.positions.push_back(m.mVertices[i].z);
              }
              vertex_of[i] = it->second;
            }
            b.stored_order = false;
            ++rewelded;
          } else {
            const int base = static_cast<int>(b.positions.size() / 3);
            for (unsigned i = 0; i < m.mNumVertices; ++i) {
              b.positions.push_back(m.mVertices[i].x);
              b.positions.push_back(m.mVertices[i].y);
              b.positions.push_back(m.mVertices[i].z);
              vertex_of[i] = base + static_cast<int>(i);
            }
          }
          for (unsigned f = 0; f < m.mNumFaces; ++f) {
            const aiFace& face = m.mFaces[f];
            if (face.mNumIndices < 3) {
              ++dropped;
              continue;
            }
            std::vector<int> poly(face.mNumIndices);
            for (unsigned c = 0; c < face.mNumIndices; ++c) poly[c] = vertex_of[face.mIndices[c]];
            b.polygons.push_back(std::move(poly));
          }
        }
        if (meshes_used > 0 && !b.polygons.empty()) {
          Mesh mesh;
          const long nv = static_cast<long>(b.positions.size() / 3);
          mesh.V.resize(nv, 3);
          const Eigen::Matrix3d A = M.topLeftCorner<3, 3>();
          const Eigen::Vector3d t = M.topRightCorner<3, 1>();
          for (long i = 0; i < nv; ++i) {
            const Eigen::Vector3d p(b.positions[3 * i], b.positions[3 * i + 1], b.positions[3 * i + 2]);
            mesh.V.row(i) = (A * p + t).transpose();
          }
          const bool mirror = A.determinant() < 0;
          long tris = 0;
          for (const auto& p : b.polygons) tris += static_cast<long>(p.size()) - 2;
          mesh.F.resize(tris, 3);
          long r = 0;
          for (const auto& p : b.polygons) {
            for (size_t c = 1; c + 1 < p.size(); ++c, ++r) {
              mesh.F(r, 0) = p[0];
              mesh.F(r, 1) = mirror ? p[c + 1] : p[c];
              mesh.F(r, 2) = mirror ? p[c] : p[c + 1];
            }
          }
          mesh.polygon_count = static_cast<long>(b.polygons.size());
          mesh.triangulated = tris != mesh.polygon_count;
          if (!mesh.V.allFinite()) {
            failure = Status::error(path + ": node '" + name + "' has non-finite vertex positions");
            return;
          }
          SceneMeshInfo info;
          info.node_name = name;
          info.mesh_name = mesh_names;
          info.node_path = node_path;
          info.vertices = nv;
          info.faces = mesh.polygon_count;
          info.triangles = tris;
          info.mesh_count = meshes_used;
          info.stored_order = b.stored_order;
          scene.nodes[node_index].entry = static_cast<long>(scene.meshes.size());
          scene.meshes.push_back(std::move(info));
          scene.geometry.push_back(std::move(mesh));
        }
        for (unsigned c = 0; c < node->mNumChildren; ++c) visit(node->mChildren[c], M, depth + 1, node_path);
      };
  visit(sc->mRootNode, Eigen::Matrix4d::Identity(), 0, "");
  if (!failure) return failure;
  if (scene.meshes.empty()) return Status::error(path + ": the scene holds no triangle mesh");
  if (rewelded > 0)
    warn.warnings.push_back(path + ": " + std::to_string(rewelded) +
                            " mesh(es) came back split per face corner and were re-welded: vertices are numbered in "
                            "order of first use by the faces, which may differ from the file's order");
  if (dropped > 0) warn.warnings.push_back(path + ": dropped " + std::to_string(dropped) + " points and lines");
  out = std::move(scene);
  return warn;
}

Status pick_scene_meshes(const SceneFile& scene, const SceneChoice& choice, long& character, long& cage) {
  std::string a, b;
  return pick_with_reasons(scene, choice, character, cage, a, b);
}

Status list_scene_meshes(const std::string& path, std::vector<SceneMeshInfo>& out) {
  SceneFile scene;
  Status s = read_scene(path, scene);
  if (!s) return s;
  out = scene.meshes;
  return s;
}

Status import_scene(const std::string& path, Mesh& character, Mesh& cage, const SceneChoice& choice) {
  SceneFile scene;
  Status s = read_scene(path, scene);
  if (!s) return s;
  long ch = -1, cg = -1;
  Status p = pick_scene_meshes(scene, choice, ch, cg);
  if (!p) return p;
  character = std::move(scene.geometry[static_cast<size_t>(ch)]);
  cage = std::move(scene.geometry[static_cast<size_t>(cg)]);
  return s;
}

void print_scene_info(const std::string& path, const SceneFile& scene, std::ostream& out) {
  out << path << ": " << scene.format << " scene, " << scene.nodes.size() << " nodes, " << scene.assimp_mesh_count
      << " meshes\n";
  out << "  nodes:\n";
  for (const SceneNodeInfo& n : scene.nodes) {
    out << "    " << std::string(static_cast<size_t>(2 * n.depth), ' ') << (n.name.empty() ? "(unnamed)" : n.name);
    if (n.mesh_count > 0) out << "  (" << n.mesh_count << (n.mesh_count == 1 ? " mesh" : " meshes") << ")";
    if (n.entry >= 0) out << "  [" << n.entry << "]";
    out << "\n";
  }
  out << "  meshes:\n";
  for (size_t i = 0; i < scene.meshes.size(); ++i) {
    const SceneMeshInfo& m = scene.meshes[i];
    const Mesh& g = scene.geometry[i];
    out << "    [" << i << "] " << (m.node_path.empty() ? "(unnamed)" : m.node_path) << " (mesh "
        << (m.mesh_name.empty() ? "(unnamed)" : "'" + m.mesh_name + "'") << "): " << m.vertices << " vertices, "
        << m.faces << " faces, " << m.triangles << " triangles";
    if (!m.stored_order) out << ", vertices re-welded";
    out << "\n";
    std::ostringstream bb;
    bb.precision(6);
    // A plain loop: Eigen's vectorised colwise min/max trips a false -Wmaybe-uninitialized in GCC 12.
    double lo[3] = {g.V(0, 0), g.V(0, 1), g.V(0, 2)}, hi[3] = {lo[0], lo[1], lo[2]};
    for (long r = 1; r < g.V.rows(); ++r)
      for (int a = 0; a < 3; ++a) {
        lo[a] = std::min(lo[a], g.V(r, a));
        hi[a] = std::max(hi[a], g.V(r, a));
      }
    const double diag = std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                                  (hi[2] - lo[2]) * (hi[2] - lo[2]));
    bb << "        bbox [" << lo[0] << ", " << lo[1] << ", " << lo[2] << "] - [" << hi[0] << ", " << hi[1] << ", "
       << hi[2] << "], diagonal " << diag;
    out << bb.str() << "\n";
  }
  long ch = -1, cg = -1;
  std::string ch_why, cg_why;
  Status p = pick_with_reasons(scene, {}, ch, cg, ch_why, cg_why);
  if (p) {
    out << "  character: [" << ch << "] " << scene.meshes[static_cast<size_t>(ch)].node_name << " (" << ch_why << ")\n";
    out << "  cage: [" << cg << "] " << scene.meshes[static_cast<size_t>(cg)].node_name << " (" << cg_why << ")\n";
  } else {
    out << "  character and cage: not found by name (" << p.message << ")\n";
  }
}

Status write_scene_file(const std::string& path, const Mesh& character, const Mesh& cage,
                        const std::string& character_name, const std::string& cage_name) {
  const std::string ext = io_detail::lower_extension(path);
  const char* format = ext == ".fbx" ? "fbxa" : ext == ".glb" ? "glb2" : ext == ".dae" ? "collada" : nullptr;
  if (!format) return Status::error(path + ": cannot write a scene of this type (use .fbx, .glb or .dae)");
  for (const Mesh* m : {&character, &cage}) {
    if (m->empty()) return Status::error(path + ": cannot write an empty mesh");
    if (!m->V.allFinite()) return Status::error(path + ": cannot write non-finite vertex positions");
    if (m->F.minCoeff() < 0 || m->F.maxCoeff() >= m->V.rows())
      return Status::error(path + ": a face index is out of range");
  }
  auto scene = std::make_unique<aiScene>();
  scene->mRootNode = new aiNode("Root");
  scene->mNumMaterials = 1;
  scene->mMaterials = new aiMaterial*[1];
  scene->mMaterials[0] = new aiMaterial;
  scene->mNumMeshes = 2;
  scene->mMeshes = new aiMesh*[2];
  scene->mMeshes[0] = to_ai_mesh(character, character_name.c_str());
  scene->mMeshes[1] = to_ai_mesh(cage, cage_name.c_str());
  scene->mRootNode->mNumChildren = 2;
  scene->mRootNode->mChildren = new aiNode*[2];
  const std::string* names[2] = {&character_name, &cage_name};
  for (unsigned i = 0; i < 2; ++i) {
    auto* n = new aiNode(*names[i]);
    n->mParent = scene->mRootNode;
    n->mNumMeshes = 1;
    n->mMeshes = new unsigned[1];
    n->mMeshes[0] = i;
    scene->mRootNode->mChildren[i] = n;
  }
  Assimp::Exporter exporter;
  const aiExportDataBlob* blob = exporter.ExportToBlob(scene.get(), format);
  if (!blob) return Status::error(path + ": cannot export the scene (" + std::string(exporter.GetErrorString()) + ")");
  if (blob->next) return Status::error(path + ": the exporter made several files; use a single-file format");
  return write_file_atomically(path, std::string(static_cast<const char*>(blob->data), blob->size));
}

}  // namespace cagelab::app
