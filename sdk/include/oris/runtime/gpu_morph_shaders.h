// The reference GLSL 3.30 shaders of the GPU path, for the buffers of gpu_morph_layout.h; an engine can
// use them as they are or paste their loops into its own shaders. Pass 1 morphs the positions and pass 2
// recomputes the normals (EvaluateNormalsJob's), both by transform feedback into #V x 3 float buffers
// (rasterizer discard, glDrawArrays(GL_POINTS, 0, #V)); the draw shaders light the result with two
// directional lights and ambient, or one flat colour (`lit` 0). Units: metres. Each shader's attributes
// and uniforms are listed above it; samplers are buffer textures, set by the application. C++17,
// standard library only (plain string constants). The passes: docs/render.md, "The shaders".
#pragma once

namespace oris::runtime {

// Pass 1. Attributes: 0 `neutral` (vec3, metres), 1 `corrective_slot` (int, glVertexAttribIPointer).
// Uniforms: `deltas` (samplerBuffer R32F, 3 #T #V), `active_targets` (usamplerBuffer RG32UI: target,
// floatBitsToUint(weight)), `active_count`, `vertex_count` (#V), `corrective` (samplerBuffer R32F,
// 3 #C), `corrective_enabled` (0 or 1).
inline constexpr const char* kGpuMorphPositionsVertexShader = R"(#version 330
layout(location = 0) in vec3 neutral;
layout(location = 1) in int corrective_slot;
uniform samplerBuffer deltas;
uniform usamplerBuffer active_targets;
uniform int active_count;
uniform int vertex_count;
uniform samplerBuffer corrective;
uniform int corrective_enabled;
out vec3 morphed_position;

vec3 fetch_vec3(samplerBuffer b, int element) {
  int t = 3 * element;
  return vec3(texelFetch(b, t).r, texelFetch(b, t + 1).r, texelFetch(b, t + 2).r);
}

void main() {
  vec3 p = neutral;
  for (int i = 0; i < active_count; ++i) {
    uvec2 a = texelFetch(active_targets, i).xy;
    p += uintBitsToFloat(a.y) * fetch_vec3(deltas, int(a.x) * vertex_count + gl_VertexID);
  }
  if (corrective_enabled != 0 && corrective_slot >= 0) p += fetch_vec3(corrective, corrective_slot);
  morphed_position = p;
}
)";

// Pass 2. Attribute: 0 `ring` (ivec2: first, count into ring_triangles; glVertexAttribIPointer).
// Uniforms: `positions` (samplerBuffer R32F over pass 1's output), `triangles` (usamplerBuffer R32UI,
// 3 #F), `ring_triangles` (isamplerBuffer R32I).
inline constexpr const char* kGpuMorphNormalsVertexShader = R"(#version 330
layout(location = 0) in ivec2 ring;
uniform samplerBuffer positions;
uniform usamplerBuffer triangles;
uniform isamplerBuffer ring_triangles;
out vec3 morphed_normal;

vec3 position(uint v) {
  int t = 3 * int(v);
  return vec3(texelFetch(positions, t).r, texelFetch(positions, t + 1).r, texelFetch(positions, t + 2).r);
}

void main() {
  vec3 n = vec3(0.0);
  for (int i = 0; i < ring.y; ++i) {
    int f = 3 * texelFetch(ring_triangles, ring.x + i).r;
    vec3 p0 = position(texelFetch(triangles, f).r);
    vec3 p1 = position(texelFetch(triangles, f + 1).r);
    vec3 p2 = position(texelFetch(triangles, f + 2).r);
    n += cross(p1 - p0, p2 - p0);
  }
  float length2 = dot(n, n);
  morphed_normal = length2 > 0.0 ? n * inversesqrt(length2) : vec3(0.0, 0.0, 1.0);
}
)";

// Draw. Attributes: 0 `position`, 1 `normal` (the two passes' buffers). Uniforms: `clip_from_local`
// (mat4: the projection times a translation by `origin`), `origin` (vec3, subtracted first so float
// rounding stays small).
inline constexpr const char* kGpuMorphDrawVertexShader = R"(#version 330
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
uniform mat4 clip_from_local;
uniform vec3 origin;
out vec3 shading_normal;

void main() {
  shading_normal = normal;
  gl_Position = clip_from_local * vec4(position - origin, 1.0);
}
)";

// Uniforms: `lit` (0: `color` flat), `color` (linear RGB), `to_head`, `to_key` (unit vectors towards
// the lights, rig space), `headlight`, `key_light`, `ambient` (intensities). Back faces are lit with
// the flipped normal.
inline constexpr const char* kGpuMorphDrawFragmentShader = R"(#version 330
in vec3 shading_normal;
uniform int lit;
uniform vec3 color;
uniform vec3 to_head;
uniform vec3 to_key;
uniform float headlight;
uniform float key_light;
uniform float ambient;
out vec4 frag_color;

void main() {
  if (lit == 0) {
    frag_color = vec4(color, 1.0);
    return;
  }
  vec3 n = normalize(shading_normal);
  if (!gl_FrontFacing) n = -n;
  float light = ambient + headlight * max(dot(n, to_head), 0.0) + key_light * max(dot(n, to_key), 0.0);
  frag_color = vec4(min(color * light, vec3(1.0)), 1.0);
}
)";

}  // namespace oris::runtime
