#include "app/state/cage_gen_state.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <new>

#include "app/state/app_state.h"
#include "app/state/commands.h"
#include "cagelab/cage_gen/generate_cage.h"
#include "cagelab/io/write_mesh.h"

namespace cagelab::app {

namespace fs = std::filesystem;

std::string generated_cage_folder(const AppState& s) {
  if (!s.session.state_folder.empty()) return (fs::path(s.session.state_folder) / "generated").string();
  std::error_code ec;
  const fs::path tmp = fs::temp_directory_path(ec);
  return ((ec ? fs::path("/tmp") : tmp) / "cagelab-generated").string();
}

bool is_generated_cage_path(const AppState& s, const std::string& path) {
  if (path.empty()) return false;
  return fs::path(path).parent_path().lexically_normal() == fs::path(generated_cage_folder(s)).lexically_normal();
}

bool start_generate_cage(AppState& s) {
  CageGenUi& g = s.ui.cage_gen;
  if (!s.has_character()) {
    report_error(s, "generate a cage: open a character first");
    return false;
  }
  if (g.task.busy()) return false;
  poll_generate_cage(s);  // an ended job not yet taken
  g.character = s.document.character;
  g.character_path = s.document.character_path;
  g.cage.reset();
  g.stats = {};
  g.status = Status::success();
  CageGenOptions opt;
  opt.vertices = g.vertices;
  opt.offset = g.offset_percent / 100.0;
  opt.resolution = g.resolution;
  return g.task.start([&g, opt](const Progress& progress) {
    const auto t0 = std::chrono::steady_clock::now();
    auto cage = std::make_shared<Mesh>();
    try {
      g.status = cagelab::generate_cage(*g.character, opt, *cage, &g.stats, progress);
    } catch (const std::bad_alloc&) {
      g.status = Status::error("out of memory (lower the resolution)");
    }
    g.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (g.status) g.cage = std::move(cage);
  });
}

void cancel_generate_cage(AppState& s) { s.ui.cage_gen.task.cancel(); }

namespace {

/// A file name in the generated folder that no earlier cage uses: undo may bring that one back.
std::string fresh_generated_path(const AppState& s, const std::string& character_path, long vertices) {
  std::string stem = fs::path(character_path).stem().string();
  if (stem.empty()) stem = "character";
  const fs::path folder = generated_cage_folder(s);
  for (int k = 1;; ++k) {
    const fs::path p = folder / (stem + "-cage-" + std::to_string(vertices) + "v-" + std::to_string(k) + ".obj");
    std::error_code ec;
    if (!fs::exists(p, ec)) return p.string();
  }
}

}  // namespace

bool poll_generate_cage(AppState& s) {
  CageGenUi& g = s.ui.cage_gen;
  if (!g.task.take_finished()) return false;
  std::shared_ptr<const Mesh> cage = std::move(g.cage);
  const std::shared_ptr<const Mesh> character = std::move(g.character);
  g.cage.reset();
  if (!g.status) {
    if (g.status.message == "cancelled")
      report(s, MessageLevel::Info, "cage generation cancelled");
    else
      report_error(s, "generate a cage: " + g.status.message);
    return false;
  }
  if (!cage || character != s.document.character) {
    report(s, MessageLevel::Info, "the generated cage was dropped: the character changed meanwhile");
    return false;
  }
  // Kept in a file first, so that a session or the autosave can refer to it.
  std::error_code ec;
  fs::create_directories(generated_cage_folder(s), ec);
  const std::string path = fresh_generated_path(s, g.character_path, cage->vertex_count());
  const Status w = write_mesh(path, *cage);
  if (!w) {
    report_error(s, "generate a cage: " + w.message);
    return false;
  }
  if (!apply(s, ReplaceCage{cage, path})) return false;
  for (const std::string& warning : g.status.warnings) report(s, MessageLevel::Warning, warning);
  const CageValidity& v = g.stats.validity;
  char line[256];
  std::snprintf(line, sizeof line,
                "generated a cage of %ld vertices and %ld faces in %.1f s (clearance %.2f%%, mean distance %.2f%% of "
                "the diagonal)",
                cage->vertex_count(), cage->face_count(), g.seconds, 100.0 * v.clearance / v.diagonal,
                100.0 * v.mean_distance / v.diagonal);
  report(s, MessageLevel::Info, line);
  if (s.document.coords != CoordKind::None) {  // what was being bound was for the old cage
    if (s.ui.worker.busy()) cancel_compute_weights(s);
    s.ui.worker.wait();
    poll_weights(s);
    start_compute_weights(s, {s.document.coords});
  }
  return true;
}

void wait_for_generate_cage(AppState& s) {
  s.ui.cage_gen.task.wait();
  poll_generate_cage(s);
}

}  // namespace cagelab::app
