// Every writer of the application on a tiny, full file system: each save fails with a message naming
// the file, leaves the previous file byte-identical and leaves no temporary file behind.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <functional>

#include "app/state/animation_state.h"
#include "app/app_test_util.h"
#include "app/state/commands.h"
#include "app/io/gltf_export.h"
#include "app/state/session.h"
#include "cagelab/io/atomic_write.h"
#include "test_util.h"

using namespace cagelab;
using namespace cagelab::app;
namespace fs = std::filesystem;

namespace {

/// Fills the file system holding `folder` with one file until it is full.
void fill(const fs::path& folder) {
  std::ofstream out(folder / "filler", std::ios::binary);
  const std::string chunk(512, 'f');
  while (out.write(chunk.data(), static_cast<std::streamsize>(chunk.size())) && out.flush()) {
  }
}

}  // namespace

TEST_CASE("every writer on a full tmpfs keeps the old file and leaves no temporary", "[app][io]") {
  const std::string dir = cagelab_test::temp_folder("full_disk");
  cagelab_test::PrivateTmpfs tmpfs(dir, "256k");
  if (!tmpfs.ok()) CAGELAB_SKIP("cannot mount a tmpfs here (needs CAP_SYS_ADMIN)");

  AppState s;
  cagelab_test::open_default_scene(s);
  REQUIRE(add_keyframe(s, 0.0));
  Eigen::MatrixXd moved = s.document.cage_pose;
  moved.col(1).array() += 0.05 * s.scene.cage_diagonal;
  REQUIRE(apply(s, SetCagePose{moved}));
  REQUIRE(add_keyframe(s, 1.0));

  // Each writer with the file it overwrites.
  const std::vector<std::pair<std::string, std::function<bool(const std::string&)>>> writers = {
      {"character.obj", [&](const std::string& p) { return save_character(s, p); }},
      {"character.ply", [&](const std::string& p) { return save_character(s, p); }},
      {"cage.off", [&](const std::string& p) { return save_cage(s, p); }},
      {"weights.txt", [&](const std::string& p) { return save_weights(s, p); }},
      {"walk.txt", [&](const std::string& p) { return save_animation(s, p); }},
      {"camera.json", [&](const std::string& p) { return save_camera(s, p); }},
      {"work.cagelab", [&](const std::string& p) { return save_session(s, p); }},
      {"walk.glb",
       [&](const std::string& p) {
         const Status st =
             export_animation_gltf(*s.document.character, *s.scene.binding, animation_track(s), GltfExportOptions{}, p);
         if (!st) report_error(s, st.message);
         return st.ok;
       }},
  };
  for (const auto& w : writers) REQUIRE(write_file_atomically(dir + "/" + w.first, "old " + w.first + "\n").ok);
  fill(dir);
  const std::vector<std::string> before = cagelab_test::listing(dir);
  for (const auto& w : writers) {
    INFO(w.first);
    const std::string path = dir + "/" + w.first;
    s.ui.messages.clear();
    CHECK_FALSE(w.second(path));
    REQUIRE_FALSE(s.ui.messages.empty());
    CHECK_THAT(s.ui.messages.back().text, Catch::Contains(w.first));
    CHECK(cagelab_test::slurp(path) == "old " + w.first + "\n");
    CHECK(cagelab_test::listing(dir) == before);
  }
  // Room again: the small ones go through.
  fs::remove(dir + "/filler");
  CHECK(save_camera(s, dir + "/camera.json"));
  CHECK(cagelab_test::slurp(dir + "/camera.json") != "old camera.json\n");
  CHECK(save_cage(s, dir + "/cage.off"));
}
