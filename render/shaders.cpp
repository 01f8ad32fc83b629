#include "render/shaders.h"

namespace cagelab::render::shaders {

// The jet map (blue 0 -> cyan -> green -> yellow -> red 1) is the same function as colormap.h's jet().
#define CAGELAB_GLSL_LIGHTING                                      \
  "vec3 light(vec3 base, vec3 n, vec3 p) {\n"                      \
  "  vec3 v = normalize(-p);\n"                                    \
  "  if (dot(n, v) < 0.0) n = -n;\n"                               \
  "  vec3 l = normalize(v + vec3(-0.25, 0.35, 0.0));\n"            \
  "  float diffuse = max(dot(n, l), 0.0);\n"                       \
  "  vec3 h = normalize(l + v);\n"                                 \
  "  float spec = pow(max(dot(n, h), 0.0), 48.0);\n"               \
  "  return base * (0.28 + 0.72 * diffuse) + vec3(0.12 * spec);\n" \
  "}\n"

std::string with_values(const char* source) {
  std::string s(source);
  const size_t eol = s.find('\n');
  return s.insert(eol + 1, "#define SHOW_VALUES 1\n");
}

const char* const mesh_vertex = R"(#version 330 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in float a_value;
uniform mat4 u_view;
uniform mat4 u_projection;
out vec3 v_position;
out vec3 v_normal;
#ifdef SHOW_VALUES
out float v_value;
#endif
void main() {
  vec4 p = u_view * vec4(a_position, 1.0);
  v_position = p.xyz;
  v_normal = mat3(u_view) * a_normal;
#ifdef SHOW_VALUES
  v_value = a_value;
#endif
  gl_Position = u_projection * p;
}
)";

const char* const mesh_fragment =
    "#version 330 core\n"
    "in vec3 v_position;\n"
    "in vec3 v_normal;\n"
    "#ifdef SHOW_VALUES\n"
    "in float v_value;  // colour by v_value on the jet map\n"
    "#endif\n"
    "uniform int u_shading;        // 0 none, 1 flat, 2 smooth\n"
    "uniform int u_show_negative;  // 1: negative values in u_negative_colour\n"
    "uniform float u_value_scale;  // values are multiplied by this before the map\n"
    "uniform vec3 u_colour;\n"
    "uniform vec3 u_negative_colour;\n"
    "out vec4 frag_colour;\n"
    "vec3 jet(float t) {\n"
    "  t = clamp(t, 0.0, 1.0);\n"
    "  return clamp(vec3(1.5 - abs(4.0 * t - 3.0), 1.5 - abs(4.0 * t - 2.0), 1.5 - abs(4.0 * t - 1.0)), 0.0, 1.0);\n"
    "}\n" CAGELAB_GLSL_LIGHTING
    "void main() {\n"
    "  vec3 base = u_colour;\n"
    "#ifdef SHOW_VALUES\n"
    "  float t = v_value * u_value_scale;\n"
    "  if (u_show_negative == 1 && v_value < -1e-4)\n"
    "    base = mix(vec3(0.85), u_negative_colour, clamp(0.35 + 0.65 * (-t) * 4.0, 0.0, 1.0));\n"
    "  else\n"
    "    base = jet(t);\n"
    "#endif\n"
    "  vec3 c = base;\n"
    "  if (u_shading == 1) {\n"
    "    vec3 n = normalize(cross(dFdx(v_position), dFdy(v_position)));\n"
    "    c = light(base, n, v_position);\n"
    "  } else if (u_shading == 2) {\n"
    "    c = light(base, normalize(v_normal), v_position);\n"
    "  }\n"
    "  frag_colour = vec4(c, 1.0);\n"
    "}\n";

const char* const line_vertex = R"(#version 330 core
layout(location = 0) in vec3 a_position;
uniform mat4 u_view;
uniform mat4 u_projection;
uniform float u_depth_bias;  // pulls lines towards the eye, in clip-space w units
void main() {
  vec4 p = u_projection * (u_view * vec4(a_position, 1.0));
  p.z -= u_depth_bias * p.w;
  gl_Position = p;
}
)";

const char* const line_fragment = R"(#version 330 core
uniform vec4 u_colour;
out vec4 frag_colour;
void main() { frag_colour = u_colour; }
)";

const char* const sphere_vertex = R"(#version 330 core
layout(location = 0) in vec3 a_position;   // unit sphere: also its normal
layout(location = 1) in vec3 a_centre;     // per instance
layout(location = 2) in float a_selected;  // per instance
uniform mat4 u_view;
uniform mat4 u_projection;
uniform float u_radius;
out vec3 v_position;
out vec3 v_normal;
flat out float v_selected;
void main() {
  vec4 p = u_view * vec4(a_centre + u_radius * a_position, 1.0);
  v_position = p.xyz;
  v_normal = mat3(u_view) * a_position;
  v_selected = a_selected;
  gl_Position = u_projection * p;
}
)";

const char* const sphere_fragment =
    "#version 330 core\n"
    "in vec3 v_position;\n"
    "in vec3 v_normal;\n"
    "flat in float v_selected;\n"
    "uniform vec3 u_selected_colour;\n"
    "uniform vec3 u_colour;\n"
    "out vec4 frag_colour;\n" CAGELAB_GLSL_LIGHTING
    "void main() {\n"
    "  vec3 base = v_selected > 0.5 ? u_selected_colour : u_colour;\n"
    "  frag_colour = vec4(light(base, normalize(v_normal), v_position), 1.0);\n"
    "}\n";

#undef CAGELAB_GLSL_LIGHTING

}  // namespace cagelab::render::shaders
