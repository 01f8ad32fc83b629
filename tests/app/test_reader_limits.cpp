// The camera and session readers on finite values that overflow in what is computed from them
// (cagelab/value_limits.h): the camera file the fuzzer found (a rotation component of 1e200) now
// loads as a unit rotation, and a target, distance, pose or keyframe time past its limit is refused,
// naming the file and the value, leaving the output unchanged; so is a scene's vertex past the limit.
#include <cmath>
#include <fstream>
#include <glm/gtc/quaternion.hpp>

#include "app/io/scene_import.h"
#include "app/io/session_file.h"
#include "cagelab/value_limits.h"
#include "render/camera.h"
#include "test_util.h"

using cagelab::Status;
using cagelab::app::SessionData;
using cagelab::render::Camera;

namespace {

/// A fuzzer-found input that must load (tests/fuzz/corpus/<target>/<name>).
std::string reader_limits_corpus(const std::string& target, const std::string& name) {
  return cagelab_test::test_data("../fuzz/corpus/" + target + "/" + name);
}

double reader_limits_norm(const glm::dquat& q) { return std::sqrt(glm::dot(q, q)); }

}  // namespace

TEST_CASE("camera: a rotation component of 1e200 normalises to a unit rotation", "[app][io]") {
  Camera c;
  REQUIRE(cagelab::render::read_camera(reader_limits_corpus("camera", "huge_rotation_component.json"), c).ok);
  CHECK(std::fabs(reader_limits_norm(c.rotation) - 1.0) < 1e-15);
  CHECK(c.rotation.z == 1.0);  // (0.9, 0.1, -0.2, 1e200) is the half turn about z, to double precision
  CHECK(std::fabs(c.rotation.w) < 1e-199);
  CHECK(c.distance == 3.25);
  CHECK(std::isfinite(c.eye().x));
  CHECK(std::isfinite(c.eye().y));
  CHECK(std::isfinite(c.eye().z));
  // Components whose squares underflow.
  REQUIRE(cagelab::render::read_camera(reader_limits_corpus("camera", "tiny_rotation.json"), c).ok);
  CHECK(std::fabs(reader_limits_norm(c.rotation) - 1.0) < 1e-15);
  CHECK(c.rotation.y == Approx(-2 / std::sqrt(5.0)).epsilon(1e-12));
  // A saved camera reads back bit for bit, rotation included.
  Camera back;
  REQUIRE(back.from_json(c.to_json(), "again").ok);
  CHECK(back.rotation == c.rotation);
  CHECK(back.target == c.target);
}

TEST_CASE("camera: values past their limits are refused, naming the file", "[app][io]") {
  const std::pair<const char*, const char*> files[] = {
      {"camera_rotation_overflow.json", "camera_rotation_overflow.json: not a camera"},  // 1e999: not JSON
      {"camera_target_too_large.json", "camera_target_too_large.json: \"target\" 1e+200 is too large (limit 1e+30)"},
      {"camera_distance_too_large.json", "camera_distance_too_large.json: \"distance\" 1e+300 is too large"},
      {"camera_zero_rotation.json", "camera_zero_rotation.json: \"rotation\" is not a rotation (zero quaternion)"},
  };
  for (const auto& f : files) {
    INFO(f.first);
    Camera c;
    c.distance = 7;
    c.target = {1, 2, 3};
    const Camera before = c;
    const Status s = cagelab::render::read_camera(cagelab_test::test_data(std::string("bad/") + f.first), c);
    CHECK_FALSE(s.ok);
    CHECK_THAT(s.message, Catch::Contains(f.second));
    CHECK(c.distance == before.distance);
    CHECK(c.target == before.target);
    CHECK(c.rotation == before.rotation);
  }
  // At the limits: a target at 1e30 and a distance of 1e33 load.
  Camera c;
  REQUIRE(c.from_json("{\"cagelab_camera\": 1, \"target\": [-1e30, 0, 1e30], \"distance\": 1e33, "
                      "\"rotation\": [1, 0, 0, 0]}")
              .ok);
  CHECK(c.target.x == -1e30);
  CHECK(c.distance == cagelab::kMaxCameraDistance);
}

TEST_CASE("session: a camera rotation component of 1e200 normalises to a unit rotation", "[app][io]") {
  const std::string text =
      cagelab_test::slurp(reader_limits_corpus("session", "camera_huge_rotation_component.cagelab"));
  SessionData d;
  REQUIRE(cagelab::app::session_from_json(text, "s.cagelab", cagelab_test::test_data(), d).ok);
  const auto& q = d.camera.rotation;
  CHECK(std::fabs(std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]) - 1.0) < 1e-15);
  CHECK(q[3] == 1.0);
  // Written and read again, bit for bit.
  SessionData back;
  REQUIRE(cagelab::app::session_from_json(cagelab::app::session_to_json(d, cagelab_test::test_data()), "again",
                                          cagelab_test::test_data(), back)
              .ok);
  CHECK(back.camera.rotation == d.camera.rotation);
}

TEST_CASE("session: poses, keyframe times and camera values past their limits are refused", "[app][io]") {
  const std::pair<const char*, const char*> files[] = {
      {"session_pose_too_large.cagelab", "session_pose_too_large.cagelab: \"pose\"[2][1]: 1e+200 is too large"},
      {"session_keyframe_pose_too_large.cagelab",
       "\"animation\".\"keyframes\"[1].\"pose\"[3][0]: -1e+200 is too large (limit 1e+30)"},
      {"session_keyframe_time_too_large.cagelab",
       "\"animation\".\"keyframes\"[1].\"time\": 1e+300 is too large (limit 1e+09)"},
      {"session_camera_target_too_large.cagelab", "\"camera\".\"target\"[2]: 1e+200 is too large"},
      {"session_camera_distance_too_large.cagelab", "\"camera\".\"distance\": 1e+300 is too large (limit 1e+33)"},
      {"session_camera_rotation_overflow.cagelab", "number overflow parsing '1e999'"},
  };
  for (const auto& f : files) {
    INFO(f.first);
    SessionData d;
    d.character_path = "sentinel";
    const Status s = cagelab::app::read_session_file(cagelab_test::test_data(std::string("bad/") + f.first), d);
    CHECK_FALSE(s.ok);
    CHECK_THAT(s.message, Catch::Contains(f.second));
    CHECK(d.character_path == "sentinel");
    CHECK(d.cage_pose.size() == 0);
  }
}

TEST_CASE("scene import: a vertex past the coordinate limit is refused, naming the node", "[app][io]") {
  // A Collada tetrahedron whose vertex 3 lies at 1e35: finite, within float range (assimp reads floats)
  // and past kMaxCoordinate.
  const std::string doc =
      "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n"
      "<COLLADA xmlns=\"http://www.collada.org/2005/11/COLLADASchema\" version=\"1.4.1\">\n"
      "<asset><unit name=\"meter\" meter=\"1\"/><up_axis>Y_UP</up_axis></asset>\n"
      "<library_geometries><geometry id=\"g\" name=\"g\"><mesh>\n"
      "<source id=\"p\"><float_array id=\"pa\" count=\"12\">0 0 0 1 0 0 0 1e35 0 0 0 1</float_array>\n"
      "<technique_common><accessor source=\"#pa\" count=\"4\" stride=\"3\"><param name=\"X\" type=\"float\"/>"
      "<param name=\"Y\" type=\"float\"/><param name=\"Z\" type=\"float\"/></accessor></technique_common></source>\n"
      "<vertices id=\"v\"><input semantic=\"POSITION\" source=\"#p\"/></vertices>\n"
      "<triangles count=\"4\"><input semantic=\"VERTEX\" source=\"#v\" offset=\"0\"/><p>0 2 1 0 1 3 0 3 2 1 2 3</p>"
      "</triangles>\n</mesh></geometry></library_geometries>\n"
      "<library_visual_scenes><visual_scene id=\"s\"><node id=\"Character\" name=\"Character\">"
      "<instance_geometry url=\"#g\"/></node></visual_scene></library_visual_scenes>\n"
      "<scene><instance_visual_scene url=\"#s\"/></scene>\n</COLLADA>\n";
  cagelab_test::TempDir dir;
  const std::string path = dir.file("huge.dae");
  { std::ofstream(path) << doc; }
  cagelab::app::SceneFile scene;
  const Status s = cagelab::app::read_scene(path, scene);
  INFO(s.message);
  CHECK_FALSE(s.ok);
  CHECK_THAT(s.message, Catch::Contains("huge.dae: node 'Character' vertex 3 coordinate 1e+35 is too large"));
  CHECK(scene.meshes.empty());
  CHECK(scene.geometry.empty());
}
