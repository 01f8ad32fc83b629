// The stored geometry of Collada files (read_collada_polygon_meshes): the XML as pugixml parses it, and
// malformed files refused with the file and line.
#include <catch2/catch.hpp>
#include <string>
#include <vector>

#include "app/io/scene_import.h"

using cagelab::Status;
using cagelab::app::read_collada_polygon_meshes;
using cagelab::app::StoredPolygonMesh;

namespace {

// A quad's mesh, its <mesh> element and its <p> text given.
std::string quad_document(const std::string& mesh_open, const std::string& mesh_close, const std::string& p) {
  return "<?xml version=\"1.0\"?>\n<COLLADA><library_geometries><geometry id=\"g\">" + mesh_open +
         "\n<source id=\"p\"><float_array id=\"pa\" count=\"12\">0 0 0 1 0 0 1 1 0 0 1 0</float_array></source>\n"
         "<vertices id=\"v\"><input semantic=\"POSITION\" source=\"#p\"/></vertices>\n"
         "<polylist count=\"1\"><input semantic=\"VERTEX\" source=\"#v\" offset=\"0\"/><vcount>4</vcount><p>" +
         p + "</p></polylist>\n" + mesh_close + "</geometry></library_geometries></COLLADA>\n";
}

}  // namespace

TEST_CASE("Collada stored geometry: positions and corners of a polylist", "[io][app]") {
  std::vector<StoredPolygonMesh> out;
  const Status s = read_collada_polygon_meshes(quad_document("<mesh>", "</mesh>", "3 2 1 0"), "quad.dae", out);
  INFO(s.message);
  REQUIRE(s.ok);
  REQUIRE(out.size() == 1);
  CHECK(out[0].positions == std::vector<double>{0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0});
  CHECK(out[0].corners == std::vector<int>{3, 2, 1, 0});
  CHECK(out[0].polygon_sizes == std::vector<int>{4});
}

TEST_CASE("Collada stored geometry: namespace prefixes, comments, CDATA and entities", "[io][app]") {
  std::vector<StoredPolygonMesh> out;
  // A prefixed <mesh>, a comment inside <p> and the corners partly in a CDATA section.
  const std::string doc =
      quad_document("<c:mesh xmlns:c=\"urn:x\">", "</c:mesh>", "3 2<!-- between --> 1 <![CDATA[0]]>");
  Status s = read_collada_polygon_meshes(doc, "prefixed.dae", out);
  INFO(s.message);
  REQUIRE(s.ok);
  REQUIRE(out.size() == 1);
  CHECK(out[0].corners == std::vector<int>{3, 2, 1, 0});

  // Ids with an entity match the references that spell it the same way.
  std::string escaped = quad_document("<mesh>", "</mesh>", "0 1 2 3");
  for (const char* id : {"id=\"p\"", "source=\"#p\""}) {
    const std::string from(id), to = from.substr(0, from.size() - 2) + "p&amp;q\"";
    escaped.replace(escaped.find(from), from.size(), to);
  }
  out.clear();
  s = read_collada_polygon_meshes(escaped, "entity.dae", out);
  REQUIRE(s.ok);
  CHECK(out.size() == 1);
}

TEST_CASE("Collada stored geometry: data without elements holds no mesh", "[io][app]") {
  for (const char* doc : {"", "   \n", "<?xml version=\"1.0\"?>\n", "just text"}) {
    std::vector<StoredPolygonMesh> out(1);
    const Status s = read_collada_polygon_meshes(doc, "empty.dae", out);
    INFO(doc);
    CHECK(s.ok);
    CHECK(out.empty());
  }
}

TEST_CASE("Collada stored geometry: malformed XML fails with the file and line, leaving the output", "[io][app]") {
  const std::string good = quad_document("<mesh>", "</mesh>", "0 1 2 3");
  struct Case {
    std::string doc;
    std::string message;
  };
  const std::vector<Case> cases = {
      {good.substr(0, good.find("</polylist>")), "bad.dae:5: missing </COLLADA>"},
      {"<a>\n<b>\n</c>\n</a>", "bad.dae:3: unexpected </c>"},
      {"<a>\n</a>\n</a>", "bad.dae:3: unexpected </a>"},
      {"<a>\n<!-- never closed\n</a>", "bad.dae:2: missing -->"},
      {"<a><![CDATA[ 1 2 3 </a>", "bad.dae:1: unterminated CDATA"},
      {"<a>\n<b c=1/></a>", "bad.dae:2: unquoted attribute value"},
      {"<a>\n<b c=\"1/></a>", "bad.dae:2: unterminated attribute value"},
      {"<a>\n<b c/></a>", "bad.dae:2: malformed attribute in <b>"},
      {"<a>\n<b c='1'", "bad.dae:2: unterminated <b>"},
      {"<a>< b/></a>", "bad.dae:1: malformed tag"},
      {"<?xml version=\"1.0\"\n<a/>", "bad.dae:1: missing ?>"},
  };
  for (const Case& c : cases) {
    std::vector<StoredPolygonMesh> out(1);
    out[0].positions = {42.0};
    const Status s = read_collada_polygon_meshes(c.doc, "bad.dae", out);
    INFO(c.doc);
    CHECK_FALSE(s.ok);
    CHECK(s.message == c.message);
    REQUIRE(out.size() == 1);
    CHECK(out[0].positions == std::vector<double>{42.0});
  }
}

TEST_CASE("Collada stored geometry: elements nested too deeply are refused", "[io][app]") {
  std::string doc;
  for (int i = 0; i < 300; ++i) doc += "<n>\n";
  for (int i = 0; i < 300; ++i) doc += "</n>";
  std::vector<StoredPolygonMesh> out;
  const Status s = read_collada_polygon_meshes(doc, "deep.dae", out);
  CHECK_FALSE(s.ok);
  CHECK(s.message == "deep.dae:257: elements nested too deeply");
  // As deep as allowed is read.
  doc.clear();
  for (int i = 0; i < 256; ++i) doc += "<n>";
  for (int i = 0; i < 256; ++i) doc += "</n>";
  CHECK(read_collada_polygon_meshes(doc, "deep.dae", out).ok);
}
