#pragma once
// What the canvas draws and how: the view options the Character and Cage panels edit.
#include <array>

namespace cagelab::render {

enum class Shading { None, Flat, Smooth };

struct RenderOptions {
  // Character
  bool draw_character = true;
  Shading shading = Shading::Smooth;
  std::array<float, 3> character_colour{0.80f, 0.74f, 0.66f};
  bool wireframe = false;  ///< edges of the deformed mesh over the surface
  /// Skip the back faces of a closed, consistently oriented character: they are hidden from outside,
  /// and skipping them halves the triangles a software rasteriser fills. Off draws both sides, which
  /// shows the inside from within the mesh and folded (inverted) parts of a deformed character.
  /// Open or inconsistently oriented characters are always drawn two-sided.
  bool cull_back_faces = true;
  std::array<float, 3> wireframe_colour{0.12f, 0.12f, 0.14f};
  // Weight view: the per-vertex values given to Canvas::set_character_values on the jet map.
  bool show_weights = false;
  bool show_negative = true;  ///< negative values in negative_colour instead of the map's blue
  float weight_scale = 1.0f;  ///< values are multiplied by this before the map (1 / max to normalise)
  std::array<float, 3> negative_colour{0.85f, 0.10f, 0.85f};
  // Cage
  bool draw_cage = true;
  std::array<float, 4> cage_colour{0.95f, 0.78f, 0.25f, 1.0f};
  bool draw_handles = true;
  double handle_radius = 0.0;  ///< world units; 0 hides the spheres
  std::array<float, 3> handle_colour{0.20f, 0.38f, 0.95f};
  std::array<float, 3> selected_handle_colour{0.92f, 0.12f, 0.10f};
  // Background
  std::array<float, 3> background{0.23f, 0.24f, 0.27f};
  bool transparent_background = false;  ///< snapshots: alpha 0 where nothing is drawn
};

}  // namespace cagelab::render
