// The polygon meshes a Collada file stores: the XML is parsed by pugixml, then each <mesh> is walked for
// the positions of its <vertices> and the corners of its <triangles>, <polylist> and <polygons>.
#include <algorithm>
#include <cctype>
#include <limits>
#include <map>
#include <pugixml.hpp>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "app/io/scene_import.h"
#include "cagelab/io/text_parse.h"

namespace cagelab::app {
namespace {

// Deeper nesting is refused, so that the recursive walk below stays bounded.
constexpr int kMaxXmlDepth = 256;

// Byte offset pugixml reports (negative when it has none), within the data.
size_t clamp_offset(std::ptrdiff_t offset, std::string_view d) {
  return offset < 0 ? 0 : std::min(static_cast<size_t>(offset), d.size());
}

// `name:line: what` for a byte offset (`name: what` without one).
Status error_at_offset(const std::string& name, std::string_view d, std::ptrdiff_t offset, const std::string& what) {
  const auto end = d.begin() + static_cast<std::ptrdiff_t>(clamp_offset(offset, d));
  return Status::error_at(name, offset < 0 ? 0 : 1 + static_cast<long>(std::count(d.begin(), end, '\n')), what);
}

bool xml_name_char(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.' || c == ':';
}

// What is wrong with the start tag at `lt` (its '<'), which pugixml refused: its attributes are
// followed one by one as `name="value"` or `name='value'`. `at` is set to where the fault is.
std::string start_tag_error(std::string_view d, size_t lt, size_t& at) {
  size_t& p = at;
  p = lt + 1;
  const auto name_at = [&]() {
    const size_t b = p;
    while (p < d.size() && xml_name_char(d[p])) ++p;
    return std::string(d.substr(b, p - b));
  };
  const auto skip_space = [&]() {
    while (p < d.size() && std::isspace(static_cast<unsigned char>(d[p]))) ++p;
  };
  const std::string tag = name_at();
  if (tag.empty()) return "malformed tag";
  for (;;) {
    skip_space();
    if (p >= d.size()) return "unterminated <" + tag + ">";
    if (d[p] == '/' || d[p] == '>') return "malformed tag <" + tag + ">";
    const std::string key = name_at();
    skip_space();
    if (key.empty() || p >= d.size() || d[p] != '=') return "malformed attribute in <" + tag + ">";
    ++p;
    skip_space();
    if (p >= d.size() || (d[p] != '"' && d[p] != '\'')) return "unquoted attribute value";
    const size_t close = d.find(d[p], p + 1);
    if (close == std::string_view::npos) {
      ++p;
      return "unterminated attribute value";
    }
    p = close + 1;
  }
}

// What pugixml refused, in the words of a reader, naming the tag concerned. `at` comes in as the
// offset pugixml stopped at and goes out as the place to report: the start of an unterminated
// comment, CDATA section or declaration, the fault in a start tag, the end of the data for a missing
// end tag. `doc` holds what was parsed before the error.
std::string xml_error(const pugi::xml_parse_result& r, std::string_view d, const pugi::xml_document& doc, size_t& at) {
  const auto name_from = [&](size_t from) {
    size_t e = from;
    while (e < d.size() && xml_name_char(d[e])) ++e;
    return std::string(d.substr(from, e - from));
  };
  // The last `opener` at or before `at` (unchanged when there is none).
  const auto back_to = [&](std::string_view opener) {
    const size_t o = d.rfind(opener, at);
    if (o != std::string_view::npos) at = o;
  };
  switch (r.status) {
    case pugi::status_bad_comment:
      back_to("<!--");
      return "missing -->";
    case pugi::status_bad_cdata:
      back_to("<![CDATA[");
      return "unterminated CDATA";
    case pugi::status_bad_pi:
      back_to("<?");
      return "missing ?>";
    case pugi::status_bad_doctype:
      back_to("<!");
      return "missing >";
    case pugi::status_unrecognized_tag:
      return "malformed tag";
    case pugi::status_bad_start_element:
    case pugi::status_bad_attribute: {
      const size_t lt = d.rfind('<', at);
      return lt == std::string_view::npos ? "malformed tag" : start_tag_error(d, lt, at);
    }
    case pugi::status_bad_end_element: {
      const size_t lt = d.rfind("</", at);
      return lt == std::string_view::npos ? "malformed end tag" : "malformed end tag </" + name_from(lt + 2) + ">";
    }
    case pugi::status_end_element_mismatch: {
      // At the name of an end tag: the wrong one. Anywhere else the data ended with elements still open,
      // the last top-level element certainly (the others open are its last descendants).
      if (at >= 2 && d.compare(at - 2, 2, "</") == 0) return "unexpected </" + name_from(at) + ">";
      at = d.size();
      pugi::xml_node open;
      for (const pugi::xml_node& c : doc.children())
        if (c.type() == pugi::node_element) open = c;
      return open ? "missing </" + std::string(open.name()) + ">" : "missing an end tag";
    }
    default:
      return "malformed XML (" + std::string(r.description()) + ")";
  }
}

// Element and attribute names without a namespace prefix.
std::string_view local_name(const char* name) {
  const std::string_view n(name);
  const size_t colon = n.rfind(':');
  return colon == std::string_view::npos ? n : n.substr(colon + 1);
}

bool is_element(const pugi::xml_node& n, std::string_view name) {
  return n.type() == pugi::node_element && local_name(n.name()) == name;
}

// The first child element called `name`, or an empty node.
pugi::xml_node child_element(const pugi::xml_node& e, std::string_view name) {
  for (const pugi::xml_node& c : e.children())
    if (is_element(c, name)) return c;
  return {};
}

// The value of the first attribute called `key`, or "".
std::string attribute_value(const pugi::xml_node& e, std::string_view key) {
  for (const pugi::xml_attribute& a : e.attributes())
    if (local_name(a.name()) == key) return a.value();
  return {};
}

// The element's own text: its character data and CDATA sections, children's text left out.
std::string element_text(const pugi::xml_node& e) {
  std::string text;
  for (const pugi::xml_node& c : e.children())
    if (c.type() == pugi::node_pcdata || c.type() == pugi::node_cdata) text += c.value();
  return text;
}

// The first element nested deeper than kMaxXmlDepth (top-level elements are at depth 1), or an empty node.
pugi::xml_node too_deep(pugi::xml_document& doc) {
  struct Walker : pugi::xml_tree_walker {
    pugi::xml_node found;
    bool for_each(pugi::xml_node& n) override {
      if (n.type() == pugi::node_element && depth() + 1 > kMaxXmlDepth) {
        found = n;
        return false;
      }
      return true;
    }
  } walker;
  doc.traverse(walker);
  return walker.found;
}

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
void collect_collada_meshes(const pugi::xml_node& e, std::vector<StoredPolygonMesh>& out) {
  if (is_element(e, "mesh")) {
    std::map<std::string, std::vector<double>> positions_of;  // source id -> x y z ...
    for (const pugi::xml_node& c : e.children()) {
      if (!is_element(c, "source")) continue;
      const pugi::xml_node fa = child_element(c, "float_array");
      std::vector<double> values;
      if (!fa || !parse_numbers(element_text(fa), values)) continue;
      size_t stride = 3, offset = 0, count = values.size() / 3;
      if (const pugi::xml_node tc = child_element(c, "technique_common"))
        if (const pugi::xml_node acc = child_element(tc, "accessor")) {
          long long v = 0;
          if (io_detail::parse_long(attribute_value(acc, "stride"), v) && v >= 3) stride = static_cast<size_t>(v);
          if (io_detail::parse_long(attribute_value(acc, "offset"), v) && v >= 0) offset = static_cast<size_t>(v);
          if (io_detail::parse_long(attribute_value(acc, "count"), v) && v >= 0) count = static_cast<size_t>(v);
        }
      if (count > 0 && offset + (count - 1) * stride + 3 > values.size()) continue;
      std::vector<double> P(3 * count);
      for (size_t i = 0; i < count; ++i)
        for (size_t a = 0; a < 3; ++a) P[3 * i + a] = values[offset + i * stride + a];
      positions_of[attribute_value(c, "id")] = std::move(P);
    }
    std::string vertices_id, position_source;
    if (const pugi::xml_node v = child_element(e, "vertices")) {
      vertices_id = attribute_value(v, "id");
      for (const pugi::xml_node& in : v.children())
        if (is_element(in, "input") && attribute_value(in, "semantic") == "POSITION")
          position_source = strip_hash(attribute_value(in, "source"));
    }
    auto it = positions_of.find(position_source);
    if (it == positions_of.end()) return;
    StoredPolygonMesh m;
    m.positions = it->second;
    const long long nv = static_cast<long long>(m.positions.size() / 3);
    for (const pugi::xml_node& prim : e.children()) {
      const bool triangles = is_element(prim, "triangles"), polygons = is_element(prim, "polygons");
      if (!triangles && !polygons && !is_element(prim, "polylist")) continue;
      long long stride = 1, vertex_offset = -1, v = 0;
      for (const pugi::xml_node& in : prim.children()) {
        if (!is_element(in, "input")) continue;
        long long off = 0;
        const std::string offset_text = attribute_value(in, "offset");
        if (!offset_text.empty() && !io_detail::parse_long(offset_text, off)) return;
        stride = std::max(stride, off + 1);
        if (attribute_value(in, "semantic") == "VERTEX") {
          if (strip_hash(attribute_value(in, "source")) != vertices_id) return;
          vertex_offset = off;
        }
      }
      if (vertex_offset < 0 || stride > 64) return;
      std::vector<std::vector<int>> ps;
      for (const pugi::xml_node& pc : prim.children())
        if (is_element(pc, "p")) {
          ps.emplace_back();
          if (!parse_numbers(element_text(pc), ps.back())) return;
        }
      std::vector<int> sizes;
      if (polygons) {
        for (const auto& p : ps) sizes.push_back(static_cast<int>(p.size() / static_cast<size_t>(stride)));
      } else if (ps.size() == 1) {
        const long long corners = static_cast<long long>(ps[0].size()) / stride;
        if (triangles) {
          sizes.assign(static_cast<size_t>(corners / 3), 3);
        } else {
          const pugi::xml_node vc = child_element(prim, "vcount");
          if (!vc || !parse_numbers(element_text(vc), sizes)) return;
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
  for (const pugi::xml_node& c : e.children())
    if (c.type() == pugi::node_element) collect_collada_meshes(c, out);
}

}  // namespace

Status read_collada_polygon_meshes(const std::string& bytes, const std::string& name,
                                   std::vector<StoredPolygonMesh>& out) {
  pugi::xml_document doc;
  // The bytes as they are (no encoding guess), so that offsets and lines are those of the file.
  const pugi::xml_parse_result r =
      doc.load_buffer(bytes.data(), bytes.size(), pugi::parse_default, pugi::encoding_utf8);
  // Data without any element holds no mesh; it is not malformed.
  if (!r && r.status != pugi::status_no_document_element) {
    size_t at = clamp_offset(r.offset, bytes);
    const std::string what = xml_error(r, bytes, doc, at);
    return error_at_offset(name, bytes, static_cast<std::ptrdiff_t>(at), what);
  }
  if (const pugi::xml_node deep = too_deep(doc))
    return error_at_offset(name, bytes, deep.offset_debug(), "elements nested too deeply");
  std::vector<StoredPolygonMesh> found;
  collect_collada_meshes(doc, found);
  out.swap(found);
  return Status::success();
}

}  // namespace cagelab::app
