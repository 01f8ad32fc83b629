#pragma once
// GLSL 330 core sources of the canvas's programs.

#include <string>

namespace cagelab::render::shaders {

/// `source` with SHOW_VALUES defined: the mesh program that colours by the per-vertex value. The
/// plain one carries no value (one interpolant less for every triangle).
std::string with_values(const char* source);

/// The character: positions, normals and, with SHOW_VALUES, one scalar (the weight view) per vertex. Shading none /
/// flat (screen-space derivatives of the view position) / smooth (vertex normals), lit by a headlight.
extern const char* const mesh_vertex;
extern const char* const mesh_fragment;

/// Plain coloured lines (character wireframe, cage edges).
extern const char* const line_vertex;
extern const char* const line_fragment;

/// Instanced spheres for the handles: a unit sphere scaled by u_radius, one instance per handle with
/// its centre and a selected flag.
extern const char* const sphere_vertex;
extern const char* const sphere_fragment;

}  // namespace cagelab::render::shaders
