// The Metrics window: for the current character and cage, one row per bound coordinate type with the
// numbers of `cagelab compare` (cagelab/metrics.h), computed in the background, and the current pose's
// difference from the document's coordinates.
#include <cstdio>
#include <string>

#include "app/state/commands.h"
#include "app/panels/panels.h"

namespace cagelab::app {

namespace {

std::string bytes_text(long long b) {
  char t[32];
  if (b >= (1ll << 30))
    std::snprintf(t, sizeof t, "%.2f GB", double(b) / double(1ll << 30));
  else
    std::snprintf(t, sizeof t, "%.1f MB", double(b) / double(1 << 20));
  return t;
}

void cell(const char* format, double v) {
  ImGui::TableNextColumn();
  ImGui::Text(format, v);
}

}  // namespace

void draw_metrics_window(AppState& s) {
  CompareState& c = s.compare;
  if (!c.show_metrics) return;
  const float fs = ImGui::GetFontSize();
  const ImGuiViewport* vp = ImGui::GetMainViewport();
  // Bottom-left of the canvas, above the hint line; as large as the table.
  ImGui::SetNextWindowPos(ImVec2(vp->WorkPos.x + s.ui.left_width + fs, vp->WorkPos.y + vp->WorkSize.y - fs * 3.5f),
                          ImGuiCond_FirstUseEver, ImVec2(0.0f, 1.0f));
  if (!ImGui::Begin("Metrics", &c.show_metrics, ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::End();
    return;
  }
  if (!s.has_character() || !s.has_cage()) {
    ImGui::TextDisabled("Open a character and a cage");
    ImGui::End();
    return;
  }
  const bool busy = s.ui.worker.busy();
  bool missing = false;
  for (CoordKind k : compare_kinds()) missing |= cached_binding(s, k) == nullptr;
  ImGui::BeginDisabled(busy || !missing);
  if (ImGui::Button("Compute")) request_compare_bindings(s, true);
  ImGui::EndDisabled();
  if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled))
    ImGui::SetTooltip("Binds the coordinate types not computed yet, in the background");
  if (busy) {
    ImGui::SameLine();
    char overlay[64];
    std::snprintf(overlay, sizeof overlay, "%s %.0f%%", coord_kind_label(s.ui.worker.current_kind()),
                  100.0 * s.ui.worker.progress());
    ImGui::ProgressBar(static_cast<float>(s.ui.worker.progress()), ImVec2(fs * 14.0f, 0), overlay);
    ImGui::SameLine();
    if (ImGui::Button("Cancel")) cancel_compute_weights(s);
  }
  if (metrics_pending(s)) {
    ImGui::SameLine();
    ImGui::TextDisabled("computing metrics...");
  }

  const ImGuiTableFlags flags = ImGuiTableFlags_Borders | ImGuiTableFlags_RowBg | ImGuiTableFlags_SizingFixedFit;
  const char* headers[] = {"coordinates", "min weight", "negative", "locality", "falloff", "smoothness",
                           "rest error",  "bind",       "memory",   "pose max", "pose RMS"};
  const char* tips[] = {"",
                        "smallest weight",
                        "share of negative weights",
                        "mean share of vertices with weight > 0.01 per handle (smaller is more local)",
                        "mean distance at which a handle's weight falls to 10% of its peak (bbox diagonals)",
                        "mean Dirichlet energy of the weight fields on the surface (smaller is smoother)",
                        "largest distance from the rest shape at the rest pose (bbox diagonals)",
                        "time to bind",
                        "weight matrices in double precision",
                        "largest vertex distance from the document's coordinates, current pose (bbox diagonals)",
                        "root mean square of those distances (bbox diagonals)"};
  constexpr int columns = static_cast<int>(sizeof headers / sizeof headers[0]);
  if (ImGui::BeginTable("metrics", columns, flags)) {
    for (const char* h : headers) ImGui::TableSetupColumn(h);
    ImGui::TableNextRow(ImGuiTableRowFlags_Headers);
    for (int i = 0; i < columns; ++i) {
      ImGui::TableSetColumnIndex(i);
      ImGui::TableHeader(headers[i]);
      if (tips[i][0] && ImGui::IsItemHovered()) ImGui::SetTooltip("%s", tips[i]);
    }
    for (CoordKind k : compare_kinds()) {
      if (!cached_binding(s, k)) continue;
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      ImGui::Text("%s%s", coord_kind_label(k), k == s.document.coords ? " (shown)" : "");
      const MetricsRow* r = metrics_row(s, k);
      if (r) {
        const WeightMetrics& m = r->metrics;
        cell("%.4g", m.min_weight);
        cell("%.4g", m.negative_share);
        cell("%.4g", m.locality_support_share);
        cell("%.4g", m.locality_falloff_radius);
        cell("%.4g", m.smoothness_dirichlet);
        cell("%.3g", r->rest_error);
        ImGui::TableNextColumn();
        if (r->bind_seconds > 0)
          ImGui::Text("%.2f s", r->bind_seconds);
        else
          ImGui::TextDisabled("from file");
        ImGui::TableNextColumn();
        ImGui::TextUnformatted(bytes_text(r->weight_bytes).c_str());
      } else {
        for (int i = 1; i < columns - 2; ++i) {
          ImGui::TableNextColumn();
          ImGui::TextDisabled("...");
        }
      }
      const PoseDifferenceRow* d = nullptr;
      for (const PoseDifferenceRow& p : c.pose_differences)
        if (p.kind == k) d = &p;
      if (d) {
        cell("%.3g", d->difference.max);
        cell("%.3g", d->difference.rms);
      } else {
        ImGui::TableNextColumn();
        ImGui::TextDisabled("-");
        ImGui::TableNextColumn();
        ImGui::TextDisabled("-");
      }
    }
    ImGui::EndTable();
  }
  if (missing && !busy) ImGui::TextDisabled("Types not bound yet have no row: Compute binds them.");
  ImGui::End();
}

}  // namespace cagelab::app
