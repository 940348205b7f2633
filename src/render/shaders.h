#pragma once
/// @file
/// The renderer's GLSL sources (renderer.cc compiles them once per mode, each with its
/// MODE_ define).

namespace formica::render {

// Lighting is per vertex (a fixed light from above, 35% ambient): the scene is flat
// faces and boxes, so this matches per-pixel lighting there and keeps the fragment
// work (the bulk of a frame under llvmpipe) to one multiply, or one texture fetch.
inline constexpr const char* kVertexShader = R"(
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec2 a_uv;
layout(location = 3) in vec4 a_m0;
layout(location = 4) in vec4 a_m1;
layout(location = 5) in vec4 a_m2;
layout(location = 6) in vec4 a_m3;
layout(location = 7) in int a_layer;
uniform mat4 u_view_proj;
uniform vec3 u_light;
out float v_light;
out vec2 v_uv;
flat out int v_layer;
flat out float v_top;
void main() {
  mat4 m = mat4(a_m0, a_m1, a_m2, a_m3);
  vec4 p = m * vec4(a_pos, 1.0);
  gl_Position = u_view_proj * p;
  vec3 n = normalize(mat3(m) * a_normal);
  v_light = 0.35 + 0.65 * max(dot(n, u_light), 0.0);
#if defined(MODE_FLOOR_TEXTURE)
  v_uv = p.xy;
#else
  v_uv = a_uv;
#endif
  v_layer = a_layer;
  v_top = a_normal.z;
}
)";

// One program per mode: plain colour, tag (its image on the +z face), textured part,
// textured floor (the texture tiled in world x, y).
inline constexpr const char* kFragmentShader = R"(
in float v_light;
in vec2 v_uv;
flat in int v_layer;
flat in float v_top;
uniform vec4 u_colour;
uniform sampler2DArray u_tags;
uniform sampler2D u_texture;
uniform float u_tile;
out vec4 o_colour;
void main() {
  vec3 base = u_colour.rgb;
#if defined(MODE_TAG)
  if (v_top > 0.5) base = vec3(texture(u_tags, vec3(v_uv, float(v_layer))).r);
#elif defined(MODE_TEXTURE)
  base *= texture(u_texture, v_uv).rgb;
#elif defined(MODE_FLOOR_TEXTURE)
  base *= texture(u_texture, v_uv / u_tile).rgb;
#endif
  o_colour = vec4(base * v_light, 1.0);
}
)";

}  // namespace formica::render
