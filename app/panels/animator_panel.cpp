// Animator panel: the keyframe list, playback and the timeline, animation files, and the exports
// (meshes at every keyframe / frame; a PNG sequence or an MP4 of the playback).
#include <GLFW/glfw3.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

#include "app/animation_state.h"
#include "app/commands.h"
#include "app/panels/panels.h"
#include "app/video_export.h"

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
  const auto& keys = a.track.keyframes();
  if (keys.empty()) {
    ImGui::TextDisabled("No keyframes: pose the cage, then Add keyframe");
    return;
  }
  const float h = ImGui::GetTextLineHeightWithSpacing() * static_cast<float>(std::min<size_t>(keys.size(), 6) + 1);
  if (!ImGui::BeginTable("keys", 3, ImGuiTableFlags_RowBg | ImGuiTableFlags_ScrollY | ImGuiTableFlags_BordersInnerV,
                         ImVec2(0, h)))
    return;
  ImGui::TableSetupColumn("#", ImGuiTableColumnFlags_WidthFixed);
  ImGui::TableSetupColumn("time (s)");
  ImGui::TableSetupColumn("", ImGuiTableColumnFlags_WidthFixed);
  ImGui::TableSetupScrollFreeze(0, 1);
  ImGui::TableHeadersRow();
  long jump = -1, remove = -1, retime = -1;
  double new_time = 0;
  for (size_t i = 0; i < keys.size(); ++i) {
    ImGui::PushID(static_cast<int>(i));
    ImGui::TableNextRow();
    ImGui::TableSetColumnIndex(0);
    char label[32];
    std::snprintf(label, sizeof label, "%zu", i);
    if (ImGui::Selectable(label, a.selected == static_cast<long>(i), ImGuiSelectableFlags_SpanAllColumns |
                                                                          ImGuiSelectableFlags_AllowItemOverlap))
      jump = static_cast<long>(i);
    ImGui::TableSetColumnIndex(1);
    ImGui::SetNextItemWidth(-1);
    double t = keys[i].time;
    ImGui::InputDouble("##t", &t, 0, 0, "%.3f");
    if (ImGui::IsItemDeactivatedAfterEdit()) retime = static_cast<long>(i), new_time = t;
    ImGui::TableSetColumnIndex(2);
    if (ImGui::SmallButton("x")) remove = static_cast<long>(i);
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("Delete this keyframe");
    ImGui::PopID();
  }
  ImGui::EndTable();
  if (jump >= 0) jump_to_keyframe(s, static_cast<size_t>(jump));
  if (retime >= 0) set_keyframe_time(s, static_cast<size_t>(retime), new_time);
  if (remove >= 0) remove_keyframe(s, static_cast<size_t>(remove));
}

void draw_playback(AppState& s) {
  AnimationState& a = s.animation;
  ImGui::BeginDisabled(a.track.empty());
  if (ImGui::ArrowButton("prev", ImGuiDir_Left)) previous_keyframe(s);
  if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled)) ImGui::SetTooltip("Previous keyframe");
  ImGui::SameLine();
  if (ImGui::Button(a.playing ? "Pause" : "Play")) toggle_playback(s);
  if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled)) ImGui::SetTooltip("Play / pause (Return)");
  ImGui::SameLine();
  if (ImGui::ArrowButton("next", ImGuiDir_Right)) next_keyframe(s);
  if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled)) ImGui::SetTooltip("Next keyframe");
  ImGui::SameLine();
  ImGui::Checkbox("Loop", &a.loop);
  float speed = static_cast<float>(a.speed);
  ImGui::SetNextItemWidth(-1);
  if (ImGui::SliderFloat("##speed", &speed, 0.1f, 4.0f, "speed %.2fx")) a.speed = speed;
  float t = static_cast<float>(a.time);
  ImGui::SetNextItemWidth(-1);
  const float d = static_cast<float>(a.track.duration());
  const bool scrubbed = ImGui::SliderFloat("##time", &t, 0.0f, d > 0 ? d : 1.0f, "%.3f s");
  if (ImGui::IsItemActivated()) a.gesture = begin_gesture(s);  // one undo step per scrub
  if (scrubbed) {
    a.playing = false;
    seek_animation(s, t, a.gesture);
  }
  int interp = a.track.interpolation() == Interpolation::Smooth ? 1 : 0;
  ImGui::TextUnformatted("Interpolation");
  ImGui::SameLine();
  const bool changed = ImGui::RadioButton("Linear", &interp, 0);
  ImGui::SameLine();
  if (ImGui::RadioButton("Smooth", &interp, 1) || changed) {
    a.track.set_interpolation(interp ? Interpolation::Smooth : Interpolation::Linear);
    mark_animation_changed(s);
    seek_animation(s, a.time);
  }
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
    ImGui::BeginDisabled(a.track.empty() || (!o.character && !o.cage));
    if (ImGui::Button("Export", ImVec2(-1, 0))) start_export_frames(s);
    ImGui::EndDisabled();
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
    ImGui::TextDisabled("%ld frames at %dx%d (the canvas)", a.track.frame_count(a.record_fps), s.ui.canvas_width,
                        s.ui.canvas_height);
    ImGui::BeginDisabled(a.track.empty());
    if (ImGui::Button("Record", ImVec2(-1, 0))) start_recording(s);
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
    if (!ImGui::GetIO().WantCaptureKeyboard && ImGui::IsKeyPressed(GLFW_KEY_ENTER, false)) toggle_playback(s);
    advance_playback(s, ImGui::GetIO().DeltaTime);
  }

  if (!ImGui::CollapsingHeader("Animator")) return;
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
  if (a.new_key_time < 0) a.new_key_time = default_keyframe_time(s);
  ImGui::SetNextItemWidth(100);
  ImGui::InputDouble("s##newkey", &a.new_key_time, 0.5, 1.0, "%.3f");
  ImGui::SameLine();
  if (ImGui::Button("Add keyframe") && add_keyframe(s, a.new_key_time)) a.new_key_time = default_keyframe_time(s);
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("The current cage pose as a keyframe at this time");
  ImGui::BeginDisabled(a.selected < 0 || a.selected >= static_cast<long>(a.track.size()));
  ImGui::SameLine();
  if (ImGui::Button("Update")) update_keyframe_pose(s, static_cast<size_t>(a.selected));
  if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled))
    ImGui::SetTooltip("Replace the selected keyframe's pose by the current cage pose");
  ImGui::EndDisabled();
  draw_keyframe_list(s);
  ImGui::BeginDisabled(a.track.empty());
  if (ImGui::Button("Clear all")) {
    a.track.clear();
    mark_animation_changed(s);
    a.selected = -1;
    a.time = 0;
    a.playing = false;
    a.new_key_time = -1;
  }
  ImGui::EndDisabled();
  draw_playback(s);

  ImGui::Separator();
  input_path("File##anim", a.path);
  if (ImGui::Button("Load animation") && load_animation(s, a.path)) a.new_key_time = -1;
  ImGui::SameLine();
  ImGui::BeginDisabled(a.track.empty());
  if (ImGui::Button("Save animation")) save_animation(s, a.path);
  ImGui::EndDisabled();
  ImGui::EndDisabled();

  ImGui::Separator();
  draw_exports(s);
  ImGui::PopID();
}

}  // namespace cagelab::app
