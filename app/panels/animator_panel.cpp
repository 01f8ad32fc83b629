// Animator panel: the keyframe list, playback and the timeline, animation files, and the exports
// (meshes at every keyframe / frame; a PNG sequence or an MP4 of the playback).
#include <GLFW/glfw3.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>

#include "app/state/animation_state.h"
#include "app/state/commands.h"
#include "app/panels/panels.h"
#include "app/io/video_export.h"

namespace cagelab::app {
namespace {

/// A text field editing a std::string (ImGui keeps its own buffer while the field is active).
bool input_path(const char* label, std::string& value) {
  char buf[1024];
  std::snprintf(buf, sizeof buf, "%s", value.c_str());
  if (!ImGui::InputText(label, buf, sizeof buf)) return false;
  value = buf;
  return true;
}

void draw_keyframe_list(AppState& s) {
  AnimationState& a = s.animation;
  const auto& keys = animation_track(s).keyframes();
  if (keys.empty()) {
    ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled));
    ImGui::TextWrapped("No keyframes: pose the cage, then Add keyframe");
    ImGui::PopStyleColor();
    return;
  }
  // Rows hold a time field, so they are a frame high; up to 6 show before the list scrolls.
  const float row = ImGui::GetFrameHeight() + ImGui::GetStyle().CellPadding.y * 2.0f;
  const float h = row * static_cast<float>(std::min<size_t>(keys.size(), 6) + 1) + 2.0f;
  if (!ImGui::BeginTable("keys", 3, ImGuiTableFlags_RowBg | ImGuiTableFlags_ScrollY | ImGuiTableFlags_BordersInnerV,
                         ImVec2(0, h)))
    return;
  ImGui::TableSetupColumn("#", ImGuiTableColumnFlags_WidthFixed, ImGui::CalcTextSize("000").x);
  ImGui::TableSetupColumn("time (s)");
  ImGui::TableSetupColumn("", ImGuiTableColumnFlags_WidthFixed, ImGui::GetFrameHeight());
  ImGui::TableSetupScrollFreeze(0, 1);
  ImGui::TableHeadersRow();
  long jump = -1, remove = -1, retime = -1;
  double new_time = 0;
  ImGui::PushStyleVar(ImGuiStyleVar_SelectableTextAlign, ImVec2(0.0f, 0.5f));
  for (size_t i = 0; i < keys.size(); ++i) {
    ImGui::PushID(static_cast<int>(i));
    ImGui::TableNextRow();
    ImGui::TableSetColumnIndex(0);
    char label[32];
    std::snprintf(label, sizeof label, "%zu", i);
    if (ImGui::Selectable(label, a.selected == static_cast<long>(i),
                          ImGuiSelectableFlags_SpanAllColumns | ImGuiSelectableFlags_AllowItemOverlap,
                          ImVec2(0, ImGui::GetFrameHeight())))
      jump = static_cast<long>(i);
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("Go to keyframe %zu", i);
    ImGui::TableSetColumnIndex(1);
    ImGui::SetNextItemWidth(-1);
    double t = keys[i].time;
    ImGui::InputDouble("##t", &t, 0, 0, "%.3f");
    if (ImGui::IsItemDeactivatedAfterEdit()) retime = static_cast<long>(i), new_time = t;
    ImGui::TableSetColumnIndex(2);
    if (ImGui::Button("x", ImVec2(ImGui::GetFrameHeight(), 0))) remove = static_cast<long>(i);
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("Delete this keyframe");
    ImGui::PopID();
  }
  ImGui::PopStyleVar();
  ImGui::EndTable();
  if (jump >= 0) jump_to_keyframe(s, static_cast<size_t>(jump));
  if (retime >= 0) set_keyframe_time(s, static_cast<size_t>(retime), new_time);
  if (remove >= 0) remove_keyframe(s, static_cast<size_t>(remove));
}

/// Seconds between labelled ticks so that a timeline of `duration` gets at most about 8.
double tick_step(double duration) {
  for (double step : {0.1, 0.25, 0.5, 1.0, 2.0, 5.0, 10.0, 30.0, 60.0})
    if (duration / step <= 8.0) return step;
  return 60.0 * std::ceil(duration / 480.0);
}

/// The timeline: ticks in seconds, a diamond per keyframe (the selected one highlighted) and the
/// playhead. Click or drag to scrub (one undo step per drag); click a diamond to go to its keyframe.
void draw_timeline(AppState& s) {
  AnimationState& a = s.animation;
  const std::shared_ptr<const KeyframeTrack> held = s.document.track;
  const KeyframeTrack& track = *held;
  const float fs = ImGui::GetFontSize();
  const ImVec2 p0 = ImGui::GetCursorScreenPos();
  const float w = std::max(ImGui::GetContentRegionAvail().x, fs * 4.0f);
  const float h = fs * 2.6f;
  ImGui::InvisibleButton("timeline", ImVec2(w, h));
  const bool enabled = !track.empty();
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImVec2 p1(p0.x + w, p0.y + h);
  dl->AddRectFilled(p0, p1, ImGui::GetColorU32(ImGuiCol_FrameBg), ImGui::GetStyle().FrameRounding);
  const double d = track.duration() > 0 ? track.duration() : 1.0;
  const float x0 = p0.x + fs * 0.7f, x1 = p1.x - fs * 0.7f;
  const float line_y = p0.y + fs * 0.9f;
  auto x_of = [&](double t) { return x0 + (x1 - x0) * static_cast<float>(std::clamp(t / d, 0.0, 1.0)); };
  auto t_of = [&](float x) { return std::clamp(double(x - x0) / double(std::max(x1 - x0, 1.0f)), 0.0, 1.0) * d; };
  const ImU32 faint = ImGui::GetColorU32(ImGuiCol_TextDisabled);
  dl->AddLine(ImVec2(x0, line_y), ImVec2(x1, line_y), faint, 1.0f);
  if (!enabled) {
    const char* text = "the timeline of the keyframes";
    dl->AddText(ImVec2(x0, line_y + fs * 0.45f), faint, text);
    return;
  }
  const double step = tick_step(d);
  char label[32];
  for (int k = 0; k * step <= d + 1e-9; ++k) {
    const float x = x_of(k * step);
    dl->AddLine(ImVec2(x, line_y), ImVec2(x, line_y + fs * 0.35f), faint);
    std::snprintf(label, sizeof label, step < 1.0 ? "%.2g" : "%.0f", k * step);
    const float tw = ImGui::CalcTextSize(label).x;
    dl->AddText(ImVec2(std::clamp(x - tw * 0.5f, p0.x + 2.0f, p1.x - tw - 2.0f), line_y + fs * 0.45f), faint, label);
  }
  // Keyframes.
  const float r = fs * 0.38f;
  long hovered_key = -1;
  const ImVec2 mouse = ImGui::GetIO().MousePos;
  for (size_t i = 0; i < track.size(); ++i) {
    const float x = x_of(track.keyframe(i).time);
    const bool selected = a.selected == static_cast<long>(i);
    const bool near =
        ImGui::IsItemHovered() && std::abs(mouse.x - x) <= r + 2.0f && std::abs(mouse.y - line_y) <= r + 4.0f;
    if (near) hovered_key = static_cast<long>(i);
    const ImU32 fill = selected ? IM_COL32(255, 170, 60, 255)
                       : near   ? IM_COL32(240, 240, 240, 255)
                                : IM_COL32(190, 200, 215, 255);
    const ImVec2 q[4] = {{x, line_y - r}, {x + r, line_y}, {x, line_y + r}, {x - r, line_y}};
    dl->AddConvexPolyFilled(q, 4, fill);
    dl->AddPolyline(q, 4, IM_COL32(20, 20, 20, 200), ImDrawFlags_Closed, 1.0f);
  }
  // Playhead.
  {
    const float x = x_of(a.time);
    const ImU32 c = IM_COL32(255, 90, 80, 255);
    dl->AddLine(ImVec2(x, p0.y + 2.0f), ImVec2(x, p1.y - 2.0f), c, 2.0f);
    dl->AddTriangleFilled(ImVec2(x - r * 0.8f, p0.y + 1.0f), ImVec2(x + r * 0.8f, p0.y + 1.0f), ImVec2(x, p0.y + r), c);
  }
  if (ImGui::IsItemHovered()) {
    if (hovered_key >= 0)
      ImGui::SetTooltip("Keyframe %ld at %.3f s (click to go to it)", hovered_key,
                        track.keyframe(static_cast<size_t>(hovered_key)).time);
    else
      ImGui::SetTooltip("%.3f s (click or drag to scrub)", t_of(mouse.x));
  }
  if (ImGui::IsItemActivated()) {
    a.playing = false;
    a.gesture = begin_gesture(s);  // one undo step per scrub
    if (hovered_key >= 0) {
      jump_to_keyframe(s, static_cast<size_t>(hovered_key));
      return;
    }
  }
  if (ImGui::IsItemActive() && (ImGui::IsItemActivated() || ImGui::IsMouseDragging(ImGuiMouseButton_Left, 0.0f))) {
    a.playing = false;
    seek_animation(s, t_of(mouse.x), a.gesture);
  }
}

void draw_playback(AppState& s) {
  AnimationState& a = s.animation;
  const std::shared_ptr<const KeyframeTrack> held = s.document.track;
  const KeyframeTrack& track = *held;
  draw_timeline(s);
  ImGui::BeginDisabled(track.empty());
  if (ImGui::ArrowButton("prev", ImGuiDir_Left)) previous_keyframe(s);
  if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled)) ImGui::SetTooltip("Previous keyframe");
  ImGui::SameLine();
  ImGui::BeginDisabled(track.size() < 2);
  if (ImGui::Button(a.playing ? "Pause" : "Play",
                    ImVec2(ImGui::CalcTextSize("Pause").x + ImGui::GetStyle().FramePadding.x * 2, 0)))
    toggle_playback(s);
  ImGui::EndDisabled();
  if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled))
    ImGui::SetTooltip(track.size() < 2 ? "Add two keyframes to play" : "Play / pause (Return)");
  ImGui::SameLine();
  if (ImGui::ArrowButton("next", ImGuiDir_Right)) next_keyframe(s);
  if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled)) ImGui::SetTooltip("Next keyframe");
  ImGui::SameLine();
  ImGui::AlignTextToFramePadding();
  ImGui::Text("%.3f / %.3f s", a.time, track.duration());
  ImGui::SameLine();
  ImGui::Checkbox("Loop", &a.loop);

  const float half = (ImGui::GetContentRegionAvail().x - ImGui::GetStyle().ItemSpacing.x) * 0.5f;
  float speed = static_cast<float>(a.speed);
  ImGui::SetNextItemWidth(half);
  if (ImGui::SliderFloat("##speed", &speed, 0.1f, 4.0f, "speed %.2fx")) a.speed = speed;
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Playback speed (Ctrl+click to type)");
  ImGui::SameLine();
  int interp = track.interpolation() == Interpolation::Smooth ? 1 : 0;
  ImGui::SetNextItemWidth(half);
  if (ImGui::Combo("##interpolation", &interp, "Linear\0Smooth\0"))
    set_animation_interpolation(s, interp ? Interpolation::Smooth : Interpolation::Linear);
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip(
        "In-betweens. Linear: straight blends of the two neighbouring keyframes (as the original "
        "CageLab)\nSmooth: a spline through every keyframe");
  ImGui::EndDisabled();
}

void draw_exports(AppState& s) {
  AnimationState& a = s.animation;
  if (animation_job_running(s)) {
    std::string label;
    const double f = animation_job_progress(s, &label);
    ImGui::ProgressBar(static_cast<float>(f), ImVec2(-1, 0), label.c_str());
    if (ImGui::Button("Cancel", ImVec2(-1, 0))) cancel_animation_job(s);
    return;
  }
  if (ImGui::TreeNode("Export frames")) {
    FrameExportOptions& o = a.export_options;
    int every = o.keyframes_only ? 0 : 1;
    ImGui::RadioButton("Every keyframe", &every, 0);
    ImGui::SameLine();
    ImGui::RadioButton("Every frame", &every, 1);
    o.keyframes_only = every == 0;
    if (!o.keyframes_only) {
      ImGui::SetNextItemWidth(100);
      ImGui::InputDouble("fps##export", &o.fps, 1, 5, "%.2f");
      if (!(o.fps > 0)) o.fps = 1;
    }
    int fmt = o.format == ExportFormat::Ply ? 1 : 0;
    ImGui::RadioButton("OBJ", &fmt, 0);
    ImGui::SameLine();
    ImGui::RadioButton("PLY", &fmt, 1);
    o.format = fmt ? ExportFormat::Ply : ExportFormat::Obj;
    ImGui::Checkbox("Character", &o.character);
    ImGui::SameLine();
    ImGui::Checkbox("Cage", &o.cage);
    input_path("Folder##export", o.directory);
    input_path("Prefix##export", o.prefix);
    ImGui::BeginDisabled(animation_track(s).empty() || (!o.character && !o.cage));
    if (ImGui::Button("Export", ImVec2(-1, 0))) start_export_frames(s);
    ImGui::EndDisabled();
    ImGui::TreePop();
  }
  if (ImGui::TreeNode("Export glTF")) {
    // Morph targets with an animation of their weights: plays in Blender, three.js, any glTF viewer.
    int every = a.gltf_every_frame ? 1 : 0;
    ImGui::RadioButton("Keyframes##gltf", &every, 0);
    ImGui::SameLine();
    ImGui::RadioButton("Every frame##gltf", &every, 1);
    a.gltf_every_frame = every == 1;
    if (a.gltf_every_frame) {
      ImGui::SetNextItemWidth(100);
      ImGui::InputDouble("fps##gltf", &a.gltf_fps, 1, 5, "%.2f");
      if (!(a.gltf_fps > 0)) a.gltf_fps = 1;
    }
    ImGui::Checkbox("With the cage##gltf", &a.gltf_with_cage);
    input_path("File (.glb, .gltf)##gltf", a.gltf_path);
    ImGui::BeginDisabled(animation_track(s).empty() || !s.scene.binding);
    if (ImGui::Button("Export glTF", ImVec2(-1, 0))) start_export_gltf(s);
    ImGui::EndDisabled();
    if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled))
      ImGui::SetTooltip("The character (and cage) as morph targets sampled at the keyframes or at every frame");
    ImGui::TreePop();
  }
  if (ImGui::TreeNode("Record video")) {
    int kind = a.record_video ? 1 : 0;
    ImGui::RadioButton("PNG sequence", &kind, 0);
    ImGui::SameLine();
    const bool has_ffmpeg = ffmpeg_available();
    ImGui::BeginDisabled(!has_ffmpeg);
    ImGui::RadioButton("MP4", &kind, 1);
    ImGui::EndDisabled();
    if (!has_ffmpeg && ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled))
      ImGui::SetTooltip("ffmpeg is not on PATH");
    a.record_video = kind == 1 && has_ffmpeg;
    ImGui::SetNextItemWidth(100);
    ImGui::InputDouble("fps##record", &a.record_fps, 1, 5, "%.2f");
    if (!(a.record_fps > 0)) a.record_fps = 1;
    if (a.record_video)
      input_path("File##record", a.record_video_path);
    else
      input_path("Folder##record", a.record_folder);
    ImGui::TextDisabled("%ld frames at %dx%d (the canvas)", animation_track(s).frame_count(a.record_fps),
                        s.ui.canvas_width, s.ui.canvas_height);
    ImGui::BeginDisabled(animation_track(s).empty());
    if (ImGui::Button("Record", ImVec2(-1, 0))) a.record_requested = true;  // started by the viewer, which owns GL
    ImGui::EndDisabled();
    ImGui::TreePop();
  }
}

}  // namespace

void draw_animator_panel(AppState& s) {
  AnimationState& a = s.animation;
  // Playback, recording and the Return key work whether or not the panel is open.
  step_animation_job(s);
  if (!animation_job_running(s)) {
    if (!ImGui::GetIO().WantCaptureKeyboard && key_pressed(s.ui, GLFW_KEY_ENTER)) toggle_playback(s);
    advance_playback(s, ImGui::GetIO().DeltaTime);
  }

  if (!ImGui::CollapsingHeader("Animator", ImGuiTreeNodeFlags_DefaultOpen)) return;
  ImGui::PushID("animator");
  if (!s.has_cage()) {
    ImGui::TextDisabled("Load a cage to animate it");
    ImGui::PopID();
    return;
  }
  ImGui::BeginDisabled(animation_job_running(s));
  ImGui::BeginDisabled(s.ui.cage_locked);
  if (ImGui::Button("Rest pose")) apply(s, ResetPose{});
  ImGui::SameLine();
  if (ImGui::Button("Load pose...")) open_file_dialog(s, FileAction::LoadPose);
  if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled))
    ImGui::SetTooltip("A mesh with the cage's vertex count whose positions become the pose");
  ImGui::EndDisabled();

  ImGui::Separator();
  const std::shared_ptr<const KeyframeTrack> held = s.document.track;  // edits below replace the document's
  const KeyframeTrack& track = *held;
  ImGui::AlignTextToFramePadding();
  ImGui::Text("Keyframes (%zu)", track.size());
  ImGui::SameLine();
  if (a.new_key_time < 0) a.new_key_time = default_keyframe_time(s);
  ImGui::SetNextItemWidth(ImGui::GetFontSize() * 5.0f);
  ImGui::InputDouble("##newkey", &a.new_key_time, 0, 0, "%.3f s");
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Time of the next keyframe (seconds)");
  ImGui::SameLine();
  if (ImGui::Button("Add keyframe")) add_keyframe(s, a.new_key_time);
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("The current cage pose as a keyframe at this time");
  draw_keyframe_list(s);
  ImGui::BeginDisabled(a.selected < 0 || a.selected >= static_cast<long>(track.size()));
  if (ImGui::Button("Update pose")) update_keyframe_pose(s, static_cast<size_t>(a.selected));
  if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled))
    ImGui::SetTooltip("Replace the selected keyframe's pose by the current cage pose");
  ImGui::EndDisabled();
  ImGui::SameLine();
  ImGui::BeginDisabled(track.empty());
  if (ImGui::Button("Clear all")) clear_keyframes(s);
  ImGui::EndDisabled();
  draw_playback(s);

  ImGui::Separator();
  if (ImGui::Button("Load animation...")) open_file_dialog(s, FileAction::LoadAnimation);
  ImGui::SameLine();
  ImGui::BeginDisabled(track.empty());
  if (ImGui::Button("Save animation...")) open_file_dialog(s, FileAction::SaveAnimation);
  ImGui::EndDisabled();
  if (!a.path.empty()) {
    ImGui::TextDisabled("%s", std::filesystem::path(a.path).filename().string().c_str());
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", a.path.c_str());
  }
  ImGui::EndDisabled();

  ImGui::Separator();
  draw_exports(s);
  ImGui::PopID();
}

}  // namespace cagelab::app
