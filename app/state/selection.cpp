// The handle selection: one flag per cage vertex, not undone.
#include <algorithm>

#include "app/state/commands.h"

namespace cagelab::app {

void fit_selection(AppState& s) {
  const size_t n = static_cast<size_t>(s.cage_vertex_count());
  if (s.ui.selected.size() != n) {
    s.ui.selected.assign(n, 0);
    ++s.revisions.selection;
    ++s.revisions.weight_field;
  }
}

void select_handles(AppState& s, const std::vector<int>& handles, SelectOp op) {
  fit_selection(s);
  auto& sel = s.ui.selected;
  if (op == SelectOp::Replace) std::fill(sel.begin(), sel.end(), 0);
  for (int k : handles) {
    if (k < 0 || k >= static_cast<int>(sel.size())) continue;
    auto& f = sel[static_cast<size_t>(k)];
    switch (op) {
      case SelectOp::Remove:
        f = 0;
        break;
      case SelectOp::Toggle:
        f = f ? 0 : 1;
        break;
      default:
        f = 1;
        break;
    }
  }
  ++s.revisions.selection;
  ++s.revisions.weight_field;
}

void select_handle(AppState& s, int k, SelectOp op) { select_handles(s, {k}, op); }

void select_all(AppState& s) {
  fit_selection(s);
  std::fill(s.ui.selected.begin(), s.ui.selected.end(), 1);
  ++s.revisions.selection;
  ++s.revisions.weight_field;
}

void deselect_all(AppState& s) {
  fit_selection(s);
  std::fill(s.ui.selected.begin(), s.ui.selected.end(), 0);
  ++s.revisions.selection;
  ++s.revisions.weight_field;
}

std::vector<int> selected_handles(const AppState& s) {
  std::vector<int> out;
  const size_t n = std::min(s.ui.selected.size(), static_cast<size_t>(s.document.cage_pose.rows()));
  for (size_t i = 0; i < n; ++i)
    if (s.ui.selected[i]) out.push_back(static_cast<int>(i));
  return out;
}

Eigen::RowVector3d selection_centroid(const AppState& s) {
  const std::vector<int> sel = selected_handles(s);
  Eigen::RowVector3d c = Eigen::RowVector3d::Zero();
  for (int k : sel) c += s.document.cage_pose.row(k);
  if (!sel.empty()) c /= static_cast<double>(sel.size());
  return c;
}

}  // namespace cagelab::app
