// The footage program (importer/render/offscreen/include/oris/render/footage_renderer.h). The albedo is
// value noise from one 64^3 texture read at several scales of the neutral position (mm), so that it is
// painted in the surface; per-triangle data (material, up to six paint spots) is read by gl_PrimitiveID.
// Shading model and numbers: docs/synth.md, "Footage".
#include "oris/render/footage_renderer.h"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "oris/render/gl_buffers.h"
#include "oris/render/gl_program.h"
#include "oris/render/mesh_normals.h"

namespace oris::render {

namespace {

constexpr int kSpotsPerTriangle = 6;
constexpr int kNoiseSize = 64;
constexpr int kMaxLights = 4;

const char* kVertexShader = R"(#version 330
layout(location = 0) in vec3 position;  // relative to the frame's origin
layout(location = 1) in vec3 normal;
layout(location = 2) in vec3 neutral;   // the material coordinates, rig units
uniform mat4 clip_from_local;
out vec3 v_position;
out vec3 v_normal;
out vec3 v_neutral;
void main() {
  v_position = position;
  v_normal = normal;
  v_neutral = neutral;
  gl_Position = clip_from_local * vec4(position, 1.0);
}
)";

const char* kFragmentShader = R"(#version 330
in vec3 v_position;
in vec3 v_normal;
in vec3 v_neutral;
uniform isamplerBuffer triangle_table;  // per triangle: (material, spot, spot, spot), (spot, spot, spot, -1)
uniform samplerBuffer spot_table;       // per spot: (centre, radius), (opacity, softness, 0, 0)
uniform sampler3D noise;                // 64^3 uniform values, repeating
uniform float unit_per_mm;
uniform vec3 camera_centre;             // relative to the frame's origin
uniform int light_count;
uniform vec3 light_position[4];
uniform float light_scale[4];           // intensity x reference^2
uniform int eye_count;
uniform vec4 eye_sphere[2];             // neutral centre, radius
uniform vec3 eye_gaze[2];
layout(location = 0) out vec4 radiance;

float noise_at(vec3 mm, float cell_mm) { return texture(noise, mm / (64.0 * cell_mm)).r; }

void main() {
  ivec4 t0 = texelFetch(triangle_table, 2 * gl_PrimitiveID);
  ivec4 t1 = texelFetch(triangle_table, 2 * gl_PrimitiveID + 1);
  int material = t0.x;
  vec3 mm = v_neutral / unit_per_mm;
  vec3 n = normalize(v_normal);
  vec3 to_camera = normalize(camera_centre - v_position);
  if (dot(n, to_camera) < 0.0) n = -n;
  vec3 albedo;
  float gloss, shininess, occlusion = 1.0;
  if (material <= 1) {  // skin, lip
    float tone = 0.55 * noise_at(mm, 9.0) + 0.3 * noise_at(mm + 31.7, 3.0) + 0.15 * noise_at(mm + 5.3, 1.1);
    albedo = mix(vec3(0.56, 0.40, 0.33), vec3(0.74, 0.56, 0.47), tone);
    float pore = noise_at(mm + 11.1, 0.22);
    albedo *= 0.88 + 0.2 * smoothstep(0.2, 0.5, pore);
    float blemish = noise_at(mm + 71.3, 1.6);
    albedo = mix(albedo, albedo * vec3(0.8, 0.6, 0.55), smoothstep(0.8, 0.92, blemish));
    gloss = 0.08 + 0.1 * pore;
    shininess = 24.0;
    if (material == 1) {
      albedo *= vec3(0.97, 0.88, 0.88);  // the label's lip reaches past the vermilion: only a faint tint
      gloss = 0.12;
      shininess = 35.0;
    }
    float paint = 0.0;
    for (int k = 0; k < 6; ++k) {
      int s = k < 3 ? t0[k + 1] : t1[k - 3];
      if (s < 0) break;
      vec4 c = texelFetch(spot_table, 2 * s);
      vec4 p = texelFetch(spot_table, 2 * s + 1);
      float r = length(v_neutral - c.xyz);
      float edge = max(0.75 * fwidth(r), p.y * c.w);
      paint = max(paint, p.x * (1.0 - smoothstep(c.w - edge, c.w + edge, r)));
    }
    albedo = mix(albedo, vec3(0.035, 0.035, 0.04), paint);
    gloss *= 1.0 - 0.6 * paint;
  } else if (material == 2) {  // eyeball: sclera, iris, pupil; the cornea's gloss
    int e = 0;
    if (eye_count > 1 && distance(v_neutral, eye_sphere[1].xyz) < distance(v_neutral, eye_sphere[0].xyz)) e = 1;
    vec3 d = normalize(v_neutral - eye_sphere[e].xyz);
    float off_axis = acos(clamp(dot(d, eye_gaze[e]), -1.0, 1.0));  // radians
    float aa = fwidth(off_axis) + 1e-4;
    vec3 sclera = vec3(0.80, 0.77, 0.72) * (0.9 + 0.1 * noise_at(mm, 0.8));
    vec3 iris = vec3(0.32, 0.23, 0.15) * (0.55 + 0.8 * noise_at(mm + 17.0, 0.18));
    float in_iris = 1.0 - smoothstep(0.5 - aa, 0.53 + aa, off_axis);
    iris *= 1.0 - 0.55 * smoothstep(0.4, 0.5, off_axis);  // the limbal ring
    float in_pupil = 1.0 - smoothstep(0.18 - aa, 0.19 + aa, off_axis);
    albedo = mix(mix(sclera, iris, in_iris), vec3(0.015), in_pupil);
    gloss = 0.9;
    shininess = 400.0;
  } else if (material == 3) {  // mouth interior: gums, tongue, the throat, mostly in shadow
    albedo = vec3(0.30, 0.10, 0.10);
    gloss = 0.05;
    shininess = 20.0;
    occlusion = 0.3;
  } else {  // teeth
    albedo = vec3(0.82, 0.80, 0.72);
    gloss = 0.25;
    shininess = 60.0;
    occlusion = 0.55;
  }
  vec3 light = 0.1 * albedo;  // what the room adds
  for (int i = 0; i < light_count; ++i) {
    vec3 l = light_position[i] - v_position;
    float dist2 = dot(l, l);
    l *= inversesqrt(dist2);
    float falloff = light_scale[i] / dist2;
    float diffuse = max(dot(n, l), 0.0);
    vec3 h = normalize(l + to_camera);
    float specular = diffuse > 0.0 ? gloss * pow(max(dot(n, h), 0.0), shininess) : 0.0;
    light += falloff * occlusion * (albedo * diffuse + vec3(specular));
  }
  radiance = vec4(light, 1.0);
}
)";

void check_gl(const char* step) { check_gl_error("footage render", step); }

// Per triangle the spots that can touch it, nearest first (at most kSpotsPerTriangle).
std::vector<std::array<int, kSpotsPerTriangle>> spots_of_triangles(const FootageSurface& s) {
  std::vector<std::array<int, kSpotsPerTriangle>> out(size_t(s.triangles.rows()));
  for (Eigen::Index t = 0; t < s.triangles.rows(); ++t) {
    out[size_t(t)].fill(-1);
    const auto m = s.materials[size_t(t)];
    if (m != FootageMaterial::skin && m != FootageMaterial::lip) continue;
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (int c = 0; c < 3; ++c) centroid += s.neutral.row(s.triangles(t, c)).transpose() / 3.0;
    double reach = 0.0;
    for (int c = 0; c < 3; ++c) reach = std::max(reach, (s.neutral.row(s.triangles(t, c)).transpose() - centroid).norm());
    std::vector<std::pair<double, int>> near;
    for (size_t k = 0; k < s.spots.size(); ++k) {
      const PaintSpot& p = s.spots[k];
      const double d = (p.centre - centroid).norm();
      if (d < reach + p.radius * (1.25 + p.softness)) near.emplace_back(d, int(k));  // the edge antialiasing too
    }
    std::sort(near.begin(), near.end());
    for (size_t k = 0; k < near.size() && k < kSpotsPerTriangle; ++k) out[size_t(t)][k] = near[k].second;
  }
  return out;
}

// kNoiseSize^3 uniform bytes from `seed` (splitmix64).
std::vector<std::uint8_t> noise_volume(std::uint32_t seed) {
  std::vector<std::uint8_t> v(size_t(kNoiseSize) * kNoiseSize * kNoiseSize);
  std::uint64_t x = 0x9E3779B97F4A7C15ull * (seed + 1ull);
  for (std::uint8_t& b : v) {
    x += 0x9E3779B97F4A7C15ull;
    std::uint64_t z = x;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    b = std::uint8_t((z ^ (z >> 31)) >> 56);
  }
  return v;
}

}  // namespace

struct FootageRenderer::State {
  OffscreenContext* gl = nullptr;
  GLuint program = 0, vao = 0;
  GLuint position_buffer = 0, normal_buffer = 0, neutral_buffer = 0, index_buffer = 0;
  GLuint triangle_buffer = 0, triangle_texture = 0, spot_buffer = 0, spot_texture = 0, noise_texture = 0;
  Triangles triangles;
  Eigen::Index vertex_count = 0;
  int eye_count = 0;
  std::array<float, 8> eye_sphere{};
  std::array<float, 6> eye_gaze{};
  float unit_per_mm = 1.0f;
  std::vector<float> positions;  // #V x 3 scratch, relative to the frame's origin
};

FootageRenderer::FootageRenderer(OffscreenContext& gl, const FootageSurface& surface) : state_(std::make_unique<State>()) {
  const Eigen::Index nv = surface.neutral.rows(), nt = surface.triangles.rows();
  if (Eigen::Index(surface.materials.size()) != nt)
    throw std::invalid_argument("FootageRenderer: expected one material per triangle (" + std::to_string(nt) + "), got " +
                                std::to_string(surface.materials.size()));
  if (nt > 0 && (surface.triangles.minCoeff() < 0 || surface.triangles.maxCoeff() >= nv))
    throw std::invalid_argument("FootageRenderer: a triangle indexes outside the " + std::to_string(nv) + " neutral vertices");
  if (surface.eyes.size() > 2) throw std::invalid_argument("FootageRenderer: at most two eyes");
  if (!(surface.unit_per_mm > 0.0)) throw std::invalid_argument("FootageRenderer: expected unit_per_mm > 0");
  for (const PaintSpot& p : surface.spots)
    if (!(p.radius > 0.0) || !p.centre.allFinite())
      throw std::invalid_argument("FootageRenderer: expected paint spots with a finite centre and a radius > 0");
  State& s = *state_;
  s.gl = &gl;
  s.triangles = surface.triangles;
  s.vertex_count = nv;
  s.unit_per_mm = float(surface.unit_per_mm);
  s.eye_count = int(surface.eyes.size());
  for (int e = 0; e < s.eye_count; ++e) {
    const FootageEye& eye = surface.eyes[size_t(e)];
    for (int c = 0; c < 3; ++c) {
      s.eye_sphere[size_t(4 * e + c)] = float(eye.centre[c]);
      s.eye_gaze[size_t(3 * e + c)] = float(eye.gaze.normalized()[c]);
    }
    s.eye_sphere[size_t(4 * e + 3)] = float(eye.radius);
  }

  std::vector<std::int32_t> table(size_t(nt) * 8);
  const auto spots = spots_of_triangles(surface);
  for (Eigen::Index t = 0; t < nt; ++t) {
    std::int32_t* row = table.data() + size_t(t) * 8;
    row[0] = std::int32_t(surface.materials[size_t(t)]);
    for (int k = 0; k < kSpotsPerTriangle; ++k) row[k + 1] = spots[size_t(t)][size_t(k)];
    row[7] = -1;
  }
  std::vector<float> spot_table;
  for (const PaintSpot& p : surface.spots) {
    const float texels[8] = {float(p.centre.x()), float(p.centre.y()), float(p.centre.z()), float(p.radius),
                             float(p.opacity),    float(p.softness),   0.0f,                0.0f};
    spot_table.insert(spot_table.end(), texels, texels + 8);
  }
  std::vector<float> neutral(size_t(nv) * 3);
  for (Eigen::Index v = 0; v < nv; ++v)
    for (int c = 0; c < 3; ++c) neutral[size_t(v) * 3 + size_t(c)] = float(surface.neutral(v, c));

  gl.make_current();
  s.program = link_gl_program(kVertexShader, kFragmentShader, nullptr, "footage render", "footage");
  glGenVertexArrays(1, &s.vao);
  glBindVertexArray(s.vao);
  s.position_buffer = make_gl_buffer(GL_ARRAY_BUFFER, size_t(nv) * 12, nullptr, GL_STREAM_DRAW);
  glBindBuffer(GL_ARRAY_BUFFER, s.position_buffer);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 12, nullptr);
  s.normal_buffer = make_gl_buffer(GL_ARRAY_BUFFER, size_t(nv) * 12, nullptr, GL_STREAM_DRAW);
  glBindBuffer(GL_ARRAY_BUFFER, s.normal_buffer);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 12, nullptr);
  s.neutral_buffer = make_gl_buffer(GL_ARRAY_BUFFER, neutral.size() * 4, neutral.data(), GL_STATIC_DRAW);
  glBindBuffer(GL_ARRAY_BUFFER, s.neutral_buffer);
  glEnableVertexAttribArray(2);
  glVertexAttribPointer(2, 3, GL_FLOAT, GL_FALSE, 12, nullptr);
  const Eigen::Matrix<std::uint32_t, Eigen::Dynamic, 3, Eigen::RowMajor> indices = surface.triangles.cast<std::uint32_t>();
  s.index_buffer = make_gl_buffer(GL_ELEMENT_ARRAY_BUFFER, size_t(nt) * 12, indices.data(), GL_STATIC_DRAW);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, s.index_buffer);  // recorded in the vertex array
  glBindVertexArray(0);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, 0);
  s.triangle_buffer = make_gl_buffer(GL_TEXTURE_BUFFER, table.size() * 4, table.data(), GL_STATIC_DRAW);
  s.triangle_texture = make_gl_buffer_texture(s.triangle_buffer, GL_RGBA32I);
  s.spot_buffer = make_gl_buffer(GL_TEXTURE_BUFFER, spot_table.size() * 4, spot_table.data(), GL_STATIC_DRAW);
  s.spot_texture = make_gl_buffer_texture(s.spot_buffer, GL_RGBA32F);
  const std::vector<std::uint8_t> volume = noise_volume(surface.seed);
  glGenTextures(1, &s.noise_texture);
  glBindTexture(GL_TEXTURE_3D, s.noise_texture);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage3D(GL_TEXTURE_3D, 0, GL_R8, kNoiseSize, kNoiseSize, kNoiseSize, 0, GL_RED, GL_UNSIGNED_BYTE, volume.data());
  glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  for (GLenum wrap : {GL_TEXTURE_WRAP_S, GL_TEXTURE_WRAP_T, GL_TEXTURE_WRAP_R}) glTexParameteri(GL_TEXTURE_3D, wrap, GL_REPEAT);
  glBindTexture(GL_TEXTURE_3D, 0);
  check_gl("upload");
}

FootageRenderer::~FootageRenderer() {
  State& s = *state_;
  try {
    s.gl->make_current();
  } catch (...) {
    return;  // the context is gone: its objects with it
  }
  glDeleteProgram(s.program);
  glDeleteVertexArrays(1, &s.vao);
  const GLuint buffers[6] = {s.position_buffer, s.normal_buffer, s.neutral_buffer, s.index_buffer, s.triangle_buffer, s.spot_buffer};
  glDeleteBuffers(6, buffers);
  const GLuint textures[3] = {s.triangle_texture, s.spot_texture, s.noise_texture};
  glDeleteTextures(3, textures);
}

RgbaImage FootageRenderer::render(const Vertices& vertices, const PinholeCamera& camera, const std::vector<FootageLight>& lights,
                                  double background) {
  State& s = *state_;
  if (vertices.rows() != s.vertex_count)
    throw std::invalid_argument("FootageRenderer::render: expected " + std::to_string(s.vertex_count) + " vertices, got " +
                                std::to_string(vertices.rows()));
  if (!vertices.allFinite()) throw std::invalid_argument("FootageRenderer::render: expected finite vertex positions");
  if (lights.size() > size_t(kMaxLights)) throw std::invalid_argument("FootageRenderer::render: at most 4 lights");
  const Eigen::Vector3d origin =
      vertices.rows() ? Eigen::Vector3d(0.5 * (vertices.colwise().minCoeff() + vertices.colwise().maxCoeff()).transpose())
                      : Eigen::Vector3d::Zero();
  s.positions.resize(size_t(vertices.rows()) * 3);
  for (Eigen::Index v = 0; v < vertices.rows(); ++v)
    for (int c = 0; c < 3; ++c) s.positions[size_t(v) * 3 + size_t(c)] = float(vertices(v, c) - origin[c]);
  const auto normals = vertex_normals(vertices, s.triangles);

  s.gl->bind_framebuffer(camera.width, camera.height);
  const float b = float(background);
  glClearColor(b, b, b, 0.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  Eigen::Matrix4d translate = Eigen::Matrix4d::Identity();
  translate.block<3, 1>(0, 3) = origin;
  const Eigen::Matrix4f clip_from_local = (gl_projection(camera, GlRows::image_order) * translate).cast<float>();
  const Eigen::Vector3f eye = (camera_centre(camera.projection) - origin).cast<float>();
  std::array<float, 3 * kMaxLights> light_position{};
  std::array<float, kMaxLights> light_scale{};
  for (size_t i = 0; i < lights.size(); ++i) {
    for (int c = 0; c < 3; ++c) light_position[3 * i + size_t(c)] = float(lights[i].position[c] - origin[c]);
    light_scale[i] = float(lights[i].intensity * lights[i].reference * lights[i].reference);
  }

  const GLuint p = s.program;
  glUseProgram(p);
  glUniformMatrix4fv(glGetUniformLocation(p, "clip_from_local"), 1, GL_FALSE, clip_from_local.data());
  glUniform3fv(glGetUniformLocation(p, "camera_centre"), 1, eye.data());
  glUniform1f(glGetUniformLocation(p, "unit_per_mm"), s.unit_per_mm);
  glUniform1i(glGetUniformLocation(p, "light_count"), GLint(lights.size()));
  glUniform3fv(glGetUniformLocation(p, "light_position"), kMaxLights, light_position.data());
  glUniform1fv(glGetUniformLocation(p, "light_scale"), kMaxLights, light_scale.data());
  glUniform1i(glGetUniformLocation(p, "eye_count"), s.eye_count);
  glUniform4fv(glGetUniformLocation(p, "eye_sphere"), 2, s.eye_sphere.data());
  glUniform3fv(glGetUniformLocation(p, "eye_gaze"), 2, s.eye_gaze.data());
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_BUFFER, s.triangle_texture);
  glUniform1i(glGetUniformLocation(p, "triangle_table"), 0);
  glActiveTexture(GL_TEXTURE1);
  glBindTexture(GL_TEXTURE_BUFFER, s.spot_texture);
  glUniform1i(glGetUniformLocation(p, "spot_table"), 1);
  glActiveTexture(GL_TEXTURE2);
  glBindTexture(GL_TEXTURE_3D, s.noise_texture);
  glUniform1i(glGetUniformLocation(p, "noise"), 2);
  check_gl("uniforms");

  glBindBuffer(GL_ARRAY_BUFFER, s.position_buffer);
  glBufferSubData(GL_ARRAY_BUFFER, 0, GLsizeiptr(s.positions.size() * 4), s.positions.data());
  glBindBuffer(GL_ARRAY_BUFFER, s.normal_buffer);
  glBufferSubData(GL_ARRAY_BUFFER, 0, GLsizeiptr(normals.size() * 4), normals.data());
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  glBindVertexArray(s.vao);
  glDrawElements(GL_TRIANGLES, GLsizei(s.triangles.size()), GL_UNSIGNED_INT, nullptr);
  glBindVertexArray(0);
  glUseProgram(0);
  for (int unit = 2; unit >= 0; --unit) {
    glActiveTexture(GLenum(GL_TEXTURE0 + unit));
    glBindTexture(unit == 2 ? GL_TEXTURE_3D : GL_TEXTURE_BUFFER, 0);
  }
  check_gl("draw");

  RgbaImage image;
  image.width = camera.width;
  image.height = camera.height;
  image.pixels.resize(size_t(camera.width) * size_t(camera.height) * 4);
  glReadPixels(0, 0, camera.width, camera.height, GL_RGBA, GL_UNSIGNED_BYTE, image.pixels.data());
  check_gl("read-back");
  return image;
}

}  // namespace oris::render
