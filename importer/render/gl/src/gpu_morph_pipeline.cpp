// The GL half of the runtime's GPU path (importer/render/gl/include/oris/render/gpu_morph_pipeline.h): GL calls
// only, on the current context; no GL library linked here.
#include "oris/render/gpu_morph_pipeline.h"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>

#include <algorithm>
#include <iterator>
#include <utility>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "oris/render/camera.h"
#include "oris/render/gl_buffers.h"
#include "oris/render/gl_program.h"
#include "oris/render/shaded_style.h"
#include "oris/render/render_error.h"
#include "oris/runtime/gpu_morph_shaders.h"

namespace oris::render {

namespace {

void check_gl(const char* step) { render::check_gl_error("GPU morph", step); }

// A program of a vertex shader (and a fragment shader, or nullptr with one transform-feedback varying).
GLuint link_program(const char* vertex, const char* fragment, const char* feedback_varying, const char* name) {
  return link_gl_program(vertex, fragment, feedback_varying, "GPU morph", name);
}

void bind_texture_unit(GLuint program, const char* sampler, int unit, GLuint texture) {
  glActiveTexture(GLenum(GL_TEXTURE0 + unit));
  glBindTexture(GL_TEXTURE_BUFFER, texture);
  glUniform1i(glGetUniformLocation(program, sampler), unit);
}

}  // namespace

struct GpuMorphPipeline::State {
  runtime::GpuMorphLayout layout;
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  // the neutral's bounding box centre, metres
  GLuint morph_program = 0, normals_program = 0, draw_program = 0;
  // Static buffers.
  GLuint neutral = 0, slots = 0, deltas = 0, ring_ranges = 0, ring_triangles = 0, triangles = 0;
  // Per frame.
  GLuint active = 0, corrective = 0, positions = 0, normals = 0;
  GLuint deltas_tex = 0, ring_triangles_tex = 0, triangles_tex = 0, active_tex = 0, corrective_tex = 0,
         positions_tex = 0;
  GLuint morph_vao = 0, normals_vao = 0, draw_vao = 0;
  bool morphed = false;

  void release() {
    const GLuint textures[] = {deltas_tex, ring_triangles_tex, triangles_tex, active_tex, corrective_tex, positions_tex};
    glDeleteTextures(GLsizei(std::size(textures)), textures);
    const GLuint buffers[] = {neutral, slots, deltas, ring_ranges, ring_triangles, triangles, active, corrective,
                              positions, normals};
    glDeleteBuffers(GLsizei(std::size(buffers)), buffers);
    const GLuint vaos[] = {morph_vao, normals_vao, draw_vao};
    glDeleteVertexArrays(GLsizei(std::size(vaos)), vaos);
    for (GLuint p : {morph_program, normals_program, draw_program})
      if (p) glDeleteProgram(p);
  }

  // Back to the state the OffscreenContext's fixed-function renders expect.
  static void unbind_all() {
    glBindVertexArray(0);
    glBindBuffer(GL_ARRAY_BUFFER, 0);
    glBindBuffer(GL_TRANSFORM_FEEDBACK_BUFFER, 0);
    for (int unit = 0; unit < 6; ++unit) {
      glActiveTexture(GLenum(GL_TEXTURE0 + unit));
      glBindTexture(GL_TEXTURE_BUFFER, 0);
    }
    glActiveTexture(GL_TEXTURE0);
    glUseProgram(0);
    glDisable(GL_RASTERIZER_DISCARD);
  }
};

GpuMorphPipeline::GpuMorphPipeline(const runtime::ClipNode& node) : state_(std::make_unique<State>()) {
  State& s = *state_;
  s.layout = runtime::build_gpu_morph_layout(node);
  const runtime::GpuMorphLayout& l = s.layout;
  const size_t nv = l.vertex_count;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = Eigen::Vector3d::Constant(-1e300);
  for (size_t v = 0; v < nv; ++v)
    for (int c = 0; c < 3; ++c) {
      lo[c] = std::min(lo[c], double(l.neutral[v * 3 + size_t(c)]));
      hi[c] = std::max(hi[c], double(l.neutral[v * 3 + size_t(c)]));
    }
  s.origin = nv ? Eigen::Vector3d(0.5 * (lo + hi)) : Eigen::Vector3d::Zero();

  const char* glsl = reinterpret_cast<const char*>(glGetString(GL_SHADING_LANGUAGE_VERSION));
  int major = 0, minor = 0;
  if (!glsl || std::sscanf(glsl, "%d.%d", &major, &minor) != 2 || major * 100 + minor < 330)
    throw RenderError(std::string("GPU morph: the context has GLSL ") + (glsl ? glsl : "(none)") +
                      ", the shaders need 3.30 (use Mesa's llvmpipe driver)");
  GLint max_texels = 0;
  glGetIntegerv(GL_MAX_TEXTURE_BUFFER_SIZE, &max_texels);
  const size_t biggest = std::max({l.deltas.size(), l.ring_triangles.size(), l.triangles.size(), 3 * nv});
  if (size_t(max_texels) < biggest)
    throw RenderError("GPU morph: node " + node.name() + " needs buffer textures of " + std::to_string(biggest) +
                      " texels (3 x " + std::to_string(l.target_count) + " targets x " + std::to_string(nv) +
                      " vertices), the context allows " + std::to_string(max_texels));

  try {
    s.morph_program = link_program(runtime::kGpuMorphPositionsVertexShader, nullptr, "morphed_position", "positions");
    s.normals_program = link_program(runtime::kGpuMorphNormalsVertexShader, nullptr, "morphed_normal", "normals");
    s.draw_program = link_program(runtime::kGpuMorphDrawVertexShader, runtime::kGpuMorphDrawFragmentShader, nullptr,
                                  "draw");

    s.neutral = make_gl_buffer(GL_ARRAY_BUFFER, l.neutral.size() * 4, l.neutral.data(), GL_STATIC_DRAW);
    s.slots = make_gl_buffer(GL_ARRAY_BUFFER, l.corrective_slots.size() * 4, l.corrective_slots.data(), GL_STATIC_DRAW);
    s.deltas = make_gl_buffer(GL_TEXTURE_BUFFER, l.deltas.size() * 4, l.deltas.data(), GL_STATIC_DRAW);
    s.ring_ranges = make_gl_buffer(GL_ARRAY_BUFFER, l.ring_ranges.size() * 4, l.ring_ranges.data(), GL_STATIC_DRAW);
    s.ring_triangles =
        make_gl_buffer(GL_TEXTURE_BUFFER, l.ring_triangles.size() * 4, l.ring_triangles.data(), GL_STATIC_DRAW);
    s.triangles = make_gl_buffer(GL_TEXTURE_BUFFER, l.triangles.size() * 4, l.triangles.data(), GL_STATIC_DRAW);
    s.active = make_gl_buffer(GL_TEXTURE_BUFFER, l.target_count * sizeof(runtime::GpuActiveTarget), nullptr,
                           GL_STREAM_DRAW);
    s.corrective = make_gl_buffer(GL_TEXTURE_BUFFER, l.corrective_vertex_count * 12, nullptr, GL_STREAM_DRAW);
    s.positions = make_gl_buffer(GL_ARRAY_BUFFER, nv * 12, nullptr, GL_DYNAMIC_COPY);
    s.normals = make_gl_buffer(GL_ARRAY_BUFFER, nv * 12, nullptr, GL_DYNAMIC_COPY);
    s.deltas_tex = make_gl_buffer_texture(s.deltas, GL_R32F);
    s.ring_triangles_tex = make_gl_buffer_texture(s.ring_triangles, GL_R32I);
    s.triangles_tex = make_gl_buffer_texture(s.triangles, GL_R32UI);
    s.active_tex = make_gl_buffer_texture(s.active, GL_RG32UI);
    s.corrective_tex = make_gl_buffer_texture(s.corrective, GL_R32F);
    s.positions_tex = make_gl_buffer_texture(s.positions, GL_R32F);

    glGenVertexArrays(1, &s.morph_vao);
    glBindVertexArray(s.morph_vao);
    glBindBuffer(GL_ARRAY_BUFFER, s.neutral);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 12, nullptr);
    glBindBuffer(GL_ARRAY_BUFFER, s.slots);
    glEnableVertexAttribArray(1);
    glVertexAttribIPointer(1, 1, GL_INT, 4, nullptr);

    glGenVertexArrays(1, &s.normals_vao);
    glBindVertexArray(s.normals_vao);
    glBindBuffer(GL_ARRAY_BUFFER, s.ring_ranges);
    glEnableVertexAttribArray(0);
    glVertexAttribIPointer(0, 2, GL_INT, 8, nullptr);

    glGenVertexArrays(1, &s.draw_vao);
    glBindVertexArray(s.draw_vao);
    glBindBuffer(GL_ARRAY_BUFFER, s.positions);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 12, nullptr);
    glBindBuffer(GL_ARRAY_BUFFER, s.normals);
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 12, nullptr);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, s.triangles);  // the element buffer is VAO state
    State::unbind_all();
    check_gl("setup");
  } catch (...) {
    State::unbind_all();
    s.release();
    throw;
  }
}

GpuMorphPipeline::~GpuMorphPipeline() {
  State::unbind_all();
  state_->release();
}

const runtime::GpuMorphLayout& GpuMorphPipeline::layout() const { return state_->layout; }
const Eigen::Vector3d& GpuMorphPipeline::origin() const { return state_->origin; }
bool GpuMorphPipeline::morphed() const { return state_->morphed; }

void GpuMorphPipeline::morph(runtime::Span<const runtime::GpuActiveTarget> active, runtime::Span<const float> corrective) {
  State& s = *state_;
  const runtime::GpuMorphLayout& l = s.layout;
  if (active.size() > l.target_count)
    throw std::invalid_argument("GpuMorphPipeline::morph: " + std::to_string(active.size()) +
                                " active targets, the node has " + std::to_string(l.target_count));
  for (const runtime::GpuActiveTarget& a : active)
    if (a.target >= l.target_count)
      throw std::invalid_argument("GpuMorphPipeline::morph: active target " + std::to_string(a.target) +
                                  " >= target count " + std::to_string(l.target_count));
  if (!corrective.empty() && corrective.size() != 3 * l.corrective_vertex_count)
    throw std::invalid_argument("GpuMorphPipeline::morph: a corrective of " + std::to_string(corrective.size()) +
                                " floats, expected 3 x " + std::to_string(l.corrective_vertex_count));
  const GLsizei nv = GLsizei(l.vertex_count);
  if (!active.empty()) {
    glBindBuffer(GL_TEXTURE_BUFFER, s.active);
    glBufferSubData(GL_TEXTURE_BUFFER, 0, GLsizeiptr(active.size() * sizeof(runtime::GpuActiveTarget)), active.data());
  }
  if (!corrective.empty()) {
    glBindBuffer(GL_TEXTURE_BUFFER, s.corrective);
    glBufferSubData(GL_TEXTURE_BUFFER, 0, GLsizeiptr(corrective.size() * sizeof(float)), corrective.data());
  }
  glBindBuffer(GL_TEXTURE_BUFFER, 0);
  glEnable(GL_RASTERIZER_DISCARD);

  // Pass 1: positions.
  glUseProgram(s.morph_program);
  bind_texture_unit(s.morph_program, "deltas", 0, s.deltas_tex);
  bind_texture_unit(s.morph_program, "active_targets", 1, s.active_tex);
  bind_texture_unit(s.morph_program, "corrective", 2, s.corrective_tex);
  glUniform1i(glGetUniformLocation(s.morph_program, "active_count"), GLint(active.size()));
  glUniform1i(glGetUniformLocation(s.morph_program, "vertex_count"), nv);
  glUniform1i(glGetUniformLocation(s.morph_program, "corrective_enabled"), corrective.empty() ? 0 : 1);
  glBindVertexArray(s.morph_vao);
  glBindBufferBase(GL_TRANSFORM_FEEDBACK_BUFFER, 0, s.positions);
  glBeginTransformFeedback(GL_POINTS);
  glDrawArrays(GL_POINTS, 0, nv);
  glEndTransformFeedback();
  glBindBufferBase(GL_TRANSFORM_FEEDBACK_BUFFER, 0, 0);

  // Pass 2: normals from pass 1's positions.
  glUseProgram(s.normals_program);
  bind_texture_unit(s.normals_program, "positions", 0, s.positions_tex);
  bind_texture_unit(s.normals_program, "triangles", 1, s.triangles_tex);
  bind_texture_unit(s.normals_program, "ring_triangles", 2, s.ring_triangles_tex);
  glBindVertexArray(s.normals_vao);
  glBindBufferBase(GL_TRANSFORM_FEEDBACK_BUFFER, 0, s.normals);
  glBeginTransformFeedback(GL_POINTS);
  glDrawArrays(GL_POINTS, 0, nv);
  glEndTransformFeedback();
  glBindBufferBase(GL_TRANSFORM_FEEDBACK_BUFFER, 0, 0);
  State::unbind_all();
  check_gl("passes");
  s.morphed = true;
}

void GpuMorphPipeline::read_back(std::vector<float>* positions, std::vector<float>* normals) {
  State& s = *state_;
  if (!s.morphed) throw std::logic_error("GpuMorphPipeline::read_back: no morph() yet");
  const size_t floats = 3 * s.layout.vertex_count;
  for (auto [out, buffer] : {std::pair{positions, s.positions}, std::pair{normals, s.normals}}) {
    if (!out) continue;
    out->resize(floats);
    glBindBuffer(GL_ARRAY_BUFFER, buffer);
    glGetBufferSubData(GL_ARRAY_BUFFER, 0, GLsizeiptr(floats * sizeof(float)), out->data());
  }
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  check_gl("read-back");
}

void GpuMorphPipeline::draw(const PinholeCamera& camera, GlRows rows, const ShadedStyle& style, float line_scale) {
  State& s = *state_;
  if (!s.morphed) throw std::logic_error("GpuMorphPipeline::draw: no morph() yet");
  Eigen::Matrix4d translate = Eigen::Matrix4d::Identity();
  translate.block<3, 1>(0, 3) = s.origin;
  const Eigen::Matrix4f clip_from_local = (gl_projection(camera, rows) * translate).cast<float>();
  const Eigen::Vector3d forward = optical_axis(camera.projection), down = image_down_axis(camera.projection),
                        right = image_right_axis(camera.projection);
  const Eigen::Vector3f to_head = (-forward).cast<float>(),
                        to_key = (-forward - 0.7 * down - 0.5 * right).normalized().cast<float>();

  const GLuint p = s.draw_program;
  glUseProgram(p);
  glUniformMatrix4fv(glGetUniformLocation(p, "clip_from_local"), 1, GL_FALSE, clip_from_local.data());
  glUniform3f(glGetUniformLocation(p, "origin"), float(s.origin.x()), float(s.origin.y()), float(s.origin.z()));
  glUniform3fv(glGetUniformLocation(p, "to_head"), 1, to_head.data());
  glUniform3fv(glGetUniformLocation(p, "to_key"), 1, to_key.data());
  glUniform1f(glGetUniformLocation(p, "headlight"), style.headlight);
  glUniform1f(glGetUniformLocation(p, "key_light"), style.key_light);
  glUniform1f(glGetUniformLocation(p, "ambient"), style.ambient);
  glUniform1i(glGetUniformLocation(p, "lit"), 1);
  glUniform3f(glGetUniformLocation(p, "color"), style.color.x(), style.color.y(), style.color.z());
  glBindVertexArray(s.draw_vao);
  if (style.wireframe) {
    glEnable(GL_POLYGON_OFFSET_FILL);  // the surface slightly behind its own edges
    glPolygonOffset(1.0f, 1.0f);
  }
  const GLsizei index_count = GLsizei(s.layout.triangles.size());
  glDrawElements(GL_TRIANGLES, index_count, GL_UNSIGNED_INT, nullptr);
  if (style.wireframe) {
    glDisable(GL_POLYGON_OFFSET_FILL);
    glUniform1i(glGetUniformLocation(p, "lit"), 0);
    glUniform3f(glGetUniformLocation(p, "color"), style.wireframe_color.x(), style.wireframe_color.y(),
                style.wireframe_color.z());
    glPolygonMode(GL_FRONT_AND_BACK, GL_LINE);
    glLineWidth(std::max(1.0f, style.wireframe_width_px * line_scale));
    glDepthFunc(GL_LEQUAL);
    glDrawElements(GL_TRIANGLES, index_count, GL_UNSIGNED_INT, nullptr);
    glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
    glDepthFunc(GL_LESS);
  }
  State::unbind_all();
  check_gl("draw");
}

}  // namespace oris::render
