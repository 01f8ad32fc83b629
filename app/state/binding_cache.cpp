// The binding cache: bindings computed in the background or read from weights files, each valid for
// one character and rest cage, and the background jobs that fill it.
#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>

#include "app/state/commands.h"
#include "app/state/memory_policy.h"
#include "cagelab/binding.h"

namespace cagelab::app {

namespace {

constexpr size_t kMaxCachedBindings = 6;

/// The newest cache entry of `kind` for the current character and `cage`, or null.
const CachedBinding* find_cached(const AppState& s, CoordKind kind, const std::shared_ptr<const Mesh>& cage) {
  for (auto it = s.bindings.rbegin(); it != s.bindings.rend(); ++it)
    if (it->kind == kind && it->character == s.document.character && it->cage == cage) return &*it;
  return nullptr;
}

}  // namespace

std::shared_ptr<const Binding> cached_binding(const AppState& s, CoordKind kind,
                                              const std::shared_ptr<const Mesh>& cage) {
  const CachedBinding* e = find_cached(s, kind, cage);
  return e ? e->binding : nullptr;
}

std::shared_ptr<const Binding> cached_binding(const AppState& s, CoordKind kind) {
  return cached_binding(s, kind, s.document.cage);
}

std::string binding_origin(const AppState& s, CoordKind kind) {
  const CachedBinding* e = find_cached(s, kind, s.document.cage);
  return e ? e->origin : "";
}

void replace_cached_binding(AppState& s, std::shared_ptr<const Binding> b, const std::string& origin) {
  const CoordKind kind = b->kind();
  auto& cache = s.bindings;
  cache.erase(std::remove_if(cache.begin(), cache.end(),
                             [&](const CachedBinding& e) {
                               return e.character == s.document.character && e.cage == s.document.cage &&
                                      e.kind == kind;
                             }),
              cache.end());
  cache.push_back({s.document.character, s.document.cage, kind, std::move(b), origin});
}

bool start_compute_weights(AppState& s, std::vector<CoordKind> kinds) {
  if (!s.has_character() || !s.has_cage()) {
    report_error(s, "load a character and a cage before computing weights");
    return false;
  }
  if (s.ui.worker.busy()) return false;
  poll_weights(s);
  kinds.erase(std::remove_if(kinds.begin(), kinds.end(),
                             [&](CoordKind k) { return k == CoordKind::None || cached_binding(s, k) != nullptr; }),
              kinds.end());
  if (kinds.empty()) return false;
  for (CoordKind k : kinds) {  // the posed character keeps two float copies beside the binding
    const std::string too_big = binding_memory_problem(
        k, s.document.character->vertex_count(), s.document.cage->vertex_count(), s.document.cage->face_count(), 2.0);
    if (!too_big.empty()) {
      report_error(s, too_big);
      return false;
    }
  }
  BindJob job;
  job.character = s.document.character;
  job.cage = s.document.cage;
  job.kinds = kinds;
  job.params = s.ui.coord_params;
  if (!s.ui.worker.start(std::move(job))) return false;
  s.ui.worker_kinds = kinds;
  return true;
}

void set_coord_param(AppState& s, CoordParamId id, double value) {
  const CoordParam& p = coord_param(id);
  value = std::clamp(p.integer ? std::round(value) : value, p.min, p.max);
  if (value == s.ui.coord_params[id] || (s.ui.worker.busy() && !p.at_deform)) return;
  s.ui.coord_params[id] = value;
  const auto takes = [id](CoordKind k) {
    const CoordType* t = find_coord_type(k);
    return t && t->takes(id);
  };
  if (p.at_deform) {  // the bindings stay; their deformations change
    for (CachedBinding& b : s.bindings)
      if (takes(b.kind)) std::const_pointer_cast<Binding>(b.binding)->set_params(s.ui.coord_params);
    if (s.scene.posed && takes(s.document.coords)) s.scene.posed->set_params(s.ui.coord_params);
    for (ComparePose& p : s.compare.poses)  // the comparison views' own posed characters
      if (p.posed && takes(p.kind)) {
        p.posed->set_params(s.ui.coord_params);
        p.revision = ++s.compare.next_revision;
      }
    ++s.revisions.character_pose;
    return;
  }
  s.bindings.erase(
      std::remove_if(s.bindings.begin(), s.bindings.end(), [&](const CachedBinding& b) { return takes(b.kind); }),
      s.bindings.end());
  if (takes(s.document.coords)) start_compute_weights(s, {s.document.coords});
}

void cancel_compute_weights(AppState& s) {
  s.ui.worker.cancel();
  s.compare.bind_requested = false;  // and the comparison view does not start the next one
}

bool poll_weights(AppState& s) {
  bool changed = false;
  for (BindResult& r : s.ui.worker.take_results()) {
    if (!r.binding) {
      if (r.status.message == "cancelled")
        report(s, MessageLevel::Info, "weight computation cancelled");
      else
        report_error(s, std::string(coord_kind_label(r.kind)) + " coordinates: " + r.status.message);
      continue;
    }
    for (const auto& w : r.status.warnings) report(s, MessageLevel::Warning, w);
    std::ostringstream origin;
    origin.precision(2);
    origin << std::fixed << "computed in " << r.seconds << " s";
    auto& cache = s.bindings;
    cache.push_back({r.character, r.cage, r.kind, r.binding, origin.str(), r.seconds});
    // Keep the cache small, but never drop what the document uses now.
    while (cache.size() > kMaxCachedBindings) {
      auto victim = std::find_if(cache.begin(), cache.end(), [&](const CachedBinding& e) {
        return !(e.character == s.document.character && e.cage == s.document.cage);
      });
      if (victim == cache.end()) victim = cache.begin();
      cache.erase(victim);
    }
    report(s, MessageLevel::Info, std::string(coord_kind_label(r.kind)) + " coordinates " + origin.str());
    if (r.character == s.document.character && r.cage == s.document.cage && r.kind == s.document.coords) {
      rebuild_pose(s);
      changed = true;
    }
  }
  if (!s.ui.worker.busy()) s.ui.worker_kinds.clear();
  if (!s.ui.worker.busy() && !s.scene.binding && s.scene.posed) {  // a stand-in whose job failed or was cancelled
    rebuild_pose(s);
    changed = true;
  }
  return changed;
}

void wait_for_weights(AppState& s) {
  s.ui.worker.wait();
  poll_weights(s);
}

void maybe_auto_bind(AppState& s) {
  if (!s.ui.auto_bind || !s.has_character() || !s.has_cage() || s.document.coords == CoordKind::None) return;
  if (cached_binding(s, s.document.coords)) return;
  const std::vector<CoordKind>& running = s.ui.worker_kinds;
  if (s.ui.worker.busy() && std::find(running.begin(), running.end(), s.document.coords) != running.end())
    return;  // already on its way (Compute Several)
  if (s.ui.worker.busy()) cancel_compute_weights(s);
  s.ui.worker.wait();
  poll_weights(s);
  start_compute_weights(s, {s.document.coords});
}

}  // namespace cagelab::app
