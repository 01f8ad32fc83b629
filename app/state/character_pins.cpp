// Pins on the character: adding and removing them (SetPins), and the pin drag that solves the cage
// pose for them (FitPoseSolver, fit_pose.h) and applies it with the new targets (PoseByPins).
#include <algorithm>
#include <memory>
#include <utility>

#include "app/state/commands.h"
#include "cagelab/binding.h"
#include "cagelab/fit_pose.h"

namespace cagelab::app {

/// The solver of the last pin drag and what it was set up for: reused while the binding, the pinned
/// vertices, the held cage vertices and the prior stay the same (each drag step then back-substitutes).
struct PinSolverCache {
  std::weak_ptr<const Binding> binding;
  std::vector<long> vertices;
  std::vector<int> holds;
  bool arap = true;
  double stiffness = 0.0;
  FitPoseSolver solver;
};

namespace {

std::vector<long> pin_vertices(const std::vector<PosePin>& pins) {
  std::vector<long> v;
  v.reserve(pins.size());
  for (const PosePin& p : pins) v.push_back(p.vertex);
  return v;
}

/// The set-up solver for the document's pins and the current holds, or null with the reason reported.
FitPoseSolver* pin_solver(AppState& s) {
  const std::shared_ptr<const Binding>& b = s.scene.binding;
  const std::vector<long> vertices = pin_vertices(s.document.pins);
  const std::vector<int> holds = pin_holds(s);
  const PinSettings& ps = s.ui.pins;
  std::shared_ptr<PinSolverCache>& c = s.ui.pins.cache;
  if (c && c->binding.lock() == b && c->vertices == vertices && c->holds == holds && c->arap == ps.arap &&
      c->stiffness == ps.stiffness && c->solver.ready())
    return &c->solver;
  auto fresh = std::make_shared<PinSolverCache>();
  fresh->binding = b;
  fresh->vertices = vertices;
  fresh->holds = holds;
  fresh->arap = ps.arap;
  fresh->stiffness = ps.stiffness;
  FitPoseOptions o;
  o.prior = ps.arap ? PosePrior::Arap : PosePrior::Laplacian;
  o.stiffness = ps.stiffness;
  const Status st = fresh->solver.setup(*b, vertices, holds, o);
  if (!st) {
    report(s, MessageLevel::Warning, "posing by the pins: " + st.message);
    return nullptr;
  }
  c = std::move(fresh);
  return &c->solver;
}

}  // namespace

int add_pin(AppState& s, long vertex, std::uint64_t gesture) {
  if (!s.has_character() || vertex < 0 || vertex >= s.document.character->vertex_count()) return -1;
  const std::vector<PosePin>& pins = s.document.pins;
  for (size_t k = 0; k < pins.size(); ++k)
    if (pins[k].vertex == vertex) return static_cast<int>(k);
  SetPins cmd{pins};
  cmd.pins.push_back({vertex, character_vertices(s).row(vertex)});
  if (!apply(s, cmd, gesture)) return -1;
  return static_cast<int>(s.document.pins.size()) - 1;
}

bool remove_pin(AppState& s, int pin) {
  if (pin < 0 || pin >= static_cast<int>(s.document.pins.size())) return false;
  SetPins cmd{s.document.pins};
  cmd.pins.erase(cmd.pins.begin() + pin);
  return apply(s, cmd);
}

bool clear_pins(AppState& s) {
  if (s.document.pins.empty()) return false;
  return apply(s, SetPins{});
}

Eigen::MatrixXd pinned_vertex_positions(const AppState& s) {
  const std::vector<PosePin>& pins = s.document.pins;
  Eigen::MatrixXd P(static_cast<long>(pins.size()), 3);
  if (pins.empty()) return P;
  const Eigen::MatrixXd& V = character_vertices(s);
  for (size_t k = 0; k < pins.size(); ++k)
    P.row(static_cast<long>(k)) =
        pins[k].vertex < V.rows() ? Eigen::RowVector3d(V.row(pins[k].vertex)) : pins[k].target;
  return P;
}

std::vector<int> pin_holds(const AppState& s) {
  if (!s.ui.pins.hold_selection) return {};
  return selected_handles(s);
}

bool move_pin(AppState& s, int pin, const Eigen::RowVector3d& target, bool final, std::uint64_t gesture) {
  if (pin < 0 || pin >= static_cast<int>(s.document.pins.size()) || !target.allFinite()) return false;
  if (s.ui.cage_locked) {
    report(s, MessageLevel::Info, "the cage is locked (unlock it in Tools to pose by the pins)");
    return false;
  }
  if (!s.scene.binding) {
    report(s, MessageLevel::Info,
           s.document.coords == CoordKind::None ? "choose coordinates to pose by the pins"
                                                : "the character is not bound yet: pins pose it once it is");
    return false;
  }
  FitPoseSolver* solver = pin_solver(s);
  if (!solver) return false;
  const FitPoseOptions stop = final ? FitPoseOptions{} : FitPoseOptions::drag();
  solver->set_stopping(stop.iterations, stop.tolerance);
  std::vector<PosePin> pins = s.document.pins;
  pins[static_cast<size_t>(pin)].target = target;
  Eigen::MatrixXd T(static_cast<long>(pins.size()), 3);
  for (size_t k = 0; k < pins.size(); ++k) T.row(static_cast<long>(k)) = pins[k].target;
  Eigen::MatrixXd P;
  const Status st = solver->solve(T, s.document.cage_pose, P);
  if (!st) {
    report(s, MessageLevel::Warning, "posing by the pins: " + st.message);
    return false;
  }
  return apply(s, PoseByPins{std::move(pins), std::move(P)}, gesture);
}

}  // namespace cagelab::app
