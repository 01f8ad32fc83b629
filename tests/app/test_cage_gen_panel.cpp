// Generate cage… in the viewer without OpenGL: the same functions the Cage panel's buttons call. A
// background run replaces the cage as one undoable step, keeps it in a file, binds it with the
// current coordinates, and a saved session carries its own copy; Cancel and bad input change nothing.
#include <filesystem>

#include "app/state/session.h"
#include "cagelab/io/write_mesh.h"
#include "app_test_util.h"
#include "core/cage_fixtures.h"

using namespace cagelab;
using namespace cagelab::app;

namespace {

namespace fs = std::filesystem;

/// A state holding only a character (an icosphere), its state folder in a fresh temporary folder.
void open_ball(AppState& s, const std::string& folder, std::shared_ptr<const Mesh>& ball) {
  ball = std::make_shared<Mesh>(cagelab_test::icosphere(3));
  REQUIRE(write_mesh(folder + "/ball.obj", *ball).ok);  // a session refers to it
  s.ui.auto_bind = false;
  s.session.state_folder = folder;
  REQUIRE(apply(s, ReplaceCharacter{ball, folder + "/ball.obj"}));
  s.undo_stack.clear();
  s.dirty = false;
  s.document.coords = CoordKind::MeanValue;
}

/// Infos go to the status line, warnings and errors to the message queue.
bool said(const AppState& s, MessageLevel level, const std::string& words) {
  if (level == MessageLevel::Info) return s.ui.status_line.find(words) != std::string::npos;
  for (const Message& m : s.ui.messages)
    if (m.level == level && m.text.find(words) != std::string::npos) return true;
  return false;
}

}  // namespace

TEST_CASE("Generate cage replaces the cage in one undo step, binds it and keeps it in a file", "[app][cage_gen]") {
  const std::string folder = cagelab_test::temp_folder("cage_gen_panel");
  AppState s;
  std::shared_ptr<const Mesh> ball;
  open_ball(s, folder, ball);
  s.ui.cage_gen.vertices = 60;
  REQUIRE(start_generate_cage(s));
  CHECK_FALSE(start_generate_cage(s));  // one at a time
  wait_for_generate_cage(s);
  INFO((s.ui.messages.empty() ? std::string() : s.ui.messages.back().text));
  REQUIRE(s.has_cage());
  const std::shared_ptr<const Mesh> cage = s.document.cage;
  CHECK(4 * cage->vertex_count() >= 3 * 60);
  CHECK(4 * cage->vertex_count() <= 5 * 60);
  CHECK(s.scene.cage_report.ok());
  CHECK(s.dirty);
  CHECK(said(s, MessageLevel::Info, "generated a cage of"));
  // The cage is in a file of the generated folder, and reads back the same.
  CHECK(is_generated_cage_path(s, s.document.cage_path));
  Mesh back;
  REQUIRE(read_mesh(s.document.cage_path, back).ok);
  CHECK(back.F == cage->F);
  CHECK((back.V - cage->V).cwiseAbs().maxCoeff() == 0.0);
  // Bound with the current coordinates: the character is reproduced at rest.
  wait_for_weights(s);
  REQUIRE(s.scene.binding != nullptr);
  CHECK(s.scene.binding == cached_binding(s, CoordKind::MeanValue));
  CHECK((character_vertices(s) - ball->V).rowwise().norm().maxCoeff() < 1e-5);
  // One undo step back to no cage; redo brings the same cage back.
  REQUIRE(undo(s));
  CHECK_FALSE(s.has_cage());
  REQUIRE(redo(s));
  CHECK(s.document.cage == cage);

  // A saved session keeps its own copy of the cage beside it, and opens to the same cage.
  const std::string session = folder + "/ball.cagelab";
  REQUIRE(save_session(s, session));
  CHECK(s.document.cage_path == folder + "/ball-generated-cage.obj");
  CHECK_FALSE(is_generated_cage_path(s, s.document.cage_path));
  AppState t;
  t.ui.auto_bind = false;
  REQUIRE(open_session(t, session));
  REQUIRE(t.has_cage());
  CHECK(t.document.cage->F == cage->F);
  CHECK((t.document.cage->V - cage->V).cwiseAbs().maxCoeff() == 0.0);
  // A second generated cage saved under the same session name does not overwrite the first copy.
  REQUIRE(start_generate_cage(s));
  wait_for_generate_cage(s);
  REQUIRE(s.document.cage != cage);
  REQUIRE(save_session(s, session));
  CHECK(s.document.cage_path == folder + "/ball-generated-cage-2.obj");
  wait_for_weights(s);
  fs::remove_all(folder);
}

TEST_CASE("Generate cage: Cancel, no character and a changed character leave the document as it was",
          "[app][cage_gen]") {
  const std::string folder = cagelab_test::temp_folder("cage_gen_cancel");
  AppState s;
  std::shared_ptr<const Mesh> ball;
  open_ball(s, folder, ball);
  REQUIRE(start_generate_cage(s));
  cancel_generate_cage(s);
  wait_for_generate_cage(s);
  CHECK_FALSE(s.has_cage());
  CHECK_FALSE(s.dirty);
  CHECK(s.undo_stack.empty());
  CHECK(said(s, MessageLevel::Info, "cancelled"));
  const bool nothing_written = !fs::exists(generated_cage_folder(s)) || fs::is_empty(generated_cage_folder(s));
  CHECK(nothing_written);

  // The character replaced while the cage was made: the cage is dropped.
  REQUIRE(start_generate_cage(s));
  auto other = std::make_shared<Mesh>(cagelab_test::icosphere(2));
  REQUIRE(apply(s, ReplaceCharacter{other, folder + "/other.obj"}));
  wait_for_generate_cage(s);
  CHECK_FALSE(s.has_cage());
  CHECK(said(s, MessageLevel::Info, "the character changed"));

  // Bad settings: a clear message, nothing changes.
  s.ui.cage_gen.vertices = 2;
  s.ui.messages.clear();
  REQUIRE(start_generate_cage(s));
  wait_for_generate_cage(s);
  CHECK_FALSE(s.has_cage());
  CHECK(said(s, MessageLevel::Error, "generate a cage:"));

  AppState empty;
  CHECK_FALSE(start_generate_cage(empty));
  CHECK(said(empty, MessageLevel::Error, "open a character first"));
  fs::remove_all(folder);
}
