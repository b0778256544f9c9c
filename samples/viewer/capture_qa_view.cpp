// The Solver QA view's drawing (capture_qa_view.h): OpenGL 3.3 core calls on the caller's context.
#include "capture_qa_view.h"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "oris/render/camera.h"
#include "oris/render/gl_program.h"

using namespace oris::importer;

namespace oris::viewer {

namespace {

constexpr double kPi = 3.14159265358979323846;

// Rig-space mesh, flat shaded from screen-space derivatives of the position (no normals needed),
// lit by a headlight at the camera centre.
const char* kMeshVertex = R"(#version 330 core
layout(location = 0) in vec3 position;  // rig units
uniform mat4 clip_from_rig;
out vec3 rig_position;
void main() {
  rig_position = position;
  gl_Position = clip_from_rig * vec4(position, 1.0);
}
)";

const char* kMeshFragment = R"(#version 330 core
in vec3 rig_position;
uniform vec3 eye;  // the camera centre, rig units
uniform vec3 color;
uniform float ambient;
uniform float headlight;
out vec4 frag_color;
void main() {
  vec3 to_eye = normalize(eye - rig_position);
  vec3 n = cross(dFdx(rig_position), dFdy(rig_position));
  float len = length(n);
  float facing = len > 0.0 ? abs(dot(n / len, to_eye)) : 1.0;
  frag_color = vec4(color * (ambient + headlight * facing), 1.0);
}
)";

// 2D overlays in camera-image pixels (y down) with a colour per vertex.
const char* kOverlayVertex = R"(#version 330 core
layout(location = 0) in vec2 pixel;
layout(location = 1) in vec4 rgba;
uniform vec2 image_size;  // pixels
out vec4 vertex_color;
void main() {
  vertex_color = rgba;
  gl_Position = vec4(2.0 * pixel.x / image_size.x - 1.0, 1.0 - 2.0 * pixel.y / image_size.y, 0.0, 1.0);
}
)";

const char* kOverlayFragment = R"(#version 330 core
in vec4 vertex_color;
out vec4 frag_color;
void main() { frag_color = vertex_color; }
)";

// The footage: a textured rectangle over the whole camera image.
const char* kBackdropVertex = R"(#version 330 core
layout(location = 0) in vec2 corner;  // 0..1, image x right and y down
out vec2 uv;
void main() {
  uv = corner;
  gl_Position = vec4(2.0 * corner.x - 1.0, 1.0 - 2.0 * corner.y, 0.0, 1.0);
}
)";

const char* kBackdropFragment = R"(#version 330 core
in vec2 uv;
uniform sampler2D footage;
out vec4 frag_color;
void main() { frag_color = vec4(texture(footage, uv).rgb, 1.0); }
)";

void check_gl(const char* step) { render::check_gl_error("Solver QA view", step); }

GLuint link_program(const char* vertex, const char* fragment, const char* name) {
  return render::link_gl_program(vertex, fragment, nullptr, "Solver QA view", name);
}

// Triangles of the overlays: x y (pixels) r g b a per vertex.
struct OverlayMesh {
  std::vector<float> data;
  size_t vertex_count() const { return data.size() / 6; }

  void vertex(const Eigen::Vector2d& p, const std::array<float, 4>& c) {
    data.insert(data.end(), {static_cast<float>(p.x()), static_cast<float>(p.y()), c[0], c[1], c[2], c[3]});
  }
  void triangle(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                const std::array<float, 4>& color) {
    vertex(a, color);
    vertex(b, color);
    vertex(c, color);
  }
  // A filled disc, `radius` pixels.
  void disc(const Eigen::Vector2d& centre, double radius, const std::array<float, 4>& color) {
    const int n = std::clamp(static_cast<int>(std::ceil(radius * 4.0)), 8, 48);
    for (int i = 0; i < n; ++i) {
      const double a0 = 2.0 * kPi * i / n, a1 = 2.0 * kPi * (i + 1) / n;
      triangle(centre, centre + radius * Eigen::Vector2d(std::cos(a0), std::sin(a0)),
               centre + radius * Eigen::Vector2d(std::cos(a1), std::sin(a1)), color);
    }
  }
  // A segment `width` pixels thick, its ends extended by `cap` pixels (square caps; 0: none).
  void segment(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double width, const std::array<float, 4>& color,
               double cap = 0.0) {
    const Eigen::Vector2d d = b - a;
    const double len = d.norm();
    if (!(len > 0.0)) return;
    const Eigen::Vector2d along = d * (cap / len);
    const Eigen::Vector2d n = Eigen::Vector2d(-d.y(), d.x()) * (0.5 * width / len);
    const Eigen::Vector2d a0 = a - along, b0 = b + along;
    triangle(a0 - n, b0 - n, b0 + n, color);
    triangle(a0 - n, b0 + n, a0 + n, color);
  }
  // A polyline: segments with square caps of half its width, round joins where it is wide enough for
  // the caps' corners to show.
  void polyline(const std::vector<Eigen::Vector2d>& points, double width, const std::array<float, 4>& color) {
    for (size_t i = 0; i + 1 < points.size(); ++i) segment(points[i], points[i + 1], width, color, 0.5 * width);
    if (width > 2.5)
      for (const Eigen::Vector2d& p : points) disc(p, 0.5 * width, color);
  }
  // A "+" of arms `half` pixels long each way, `width` thick.
  void cross(const Eigen::Vector2d& c, double half, double width, const std::array<float, 4>& color) {
    segment(c - Eigen::Vector2d(half, 0.0), c + Eigen::Vector2d(half, 0.0), width, color);
    segment(c - Eigen::Vector2d(0.0, half), c + Eigen::Vector2d(0.0, half), width, color);
  }
};

// `k`: camera-image pixels per style pixel.
OverlayMesh overlay_mesh(const CaptureQaFrame& frame, const CaptureQaStyle& style, double k) {
  OverlayMesh m;
  for (const QaCurve& c : frame.curves) m.polyline(c.points, style.curve_width_px * k, style.curve_color);
  for (const QaMarker& q : frame.markers)
    if (q.compared()) m.segment(q.tracked_px, q.solved_px, style.error_line_width_px * k, style.error_line_color);
  for (const QaMarker& q : frame.markers)
    if (q.solved_in_front && (q.tracked || style.draw_untracked_solved))
      m.cross(q.solved_px, style.solved_cross_half_px * k, style.solved_cross_width_px * k, style.solved_color);
  for (const QaMarker& q : frame.markers)
    if (q.tracked) m.disc(q.tracked_px, style.tracked_radius_px * k, style.tracked_color);
  return m;
}

// Near and far depths bracketing the vertices in front of the camera (rig units); false when none is.
bool depth_range(const Projection& P, const float* positions, int vertex_count, double* near_depth,
                 double* far_depth) {
  double lo = std::numeric_limits<double>::infinity(), hi = 0.0;
  bool behind = false;
  for (int i = 0; i < vertex_count; ++i) {
    const float* p = positions + static_cast<size_t>(i) * 3;
    const double d = render::camera_depth(P, Eigen::Vector3d(p[0], p[1], p[2]));
    if (!std::isfinite(d)) continue;
    if (d <= 0.0) {
      behind = true;
      continue;
    }
    lo = std::min(lo, d);
    hi = std::max(hi, d);
  }
  if (!(hi > 0.0)) return false;
  // A little slack either side; vertices behind the camera are clipped at a near plane close to it.
  *near_depth = behind ? hi * 1e-3 : std::max(lo * 0.9, hi * 1e-3);
  *far_depth = hi * 1.1;
  if (!(*far_depth > *near_depth)) *far_depth = *near_depth * 2.0;
  return true;
}

}  // namespace

struct CaptureQaView::State {
  GLuint mesh_program = 0, overlay_program = 0, backdrop_program = 0;
  GLuint mesh_vao = 0, overlay_vao = 0, backdrop_vao = 0;
  GLuint mesh_positions = 0, mesh_indices = 0, overlay_vertices = 0, backdrop_corners = 0, backdrop_texture = 0;
  GLint clip_from_rig = -1, eye = -1, color = -1, ambient = -1, headlight = -1, image_size = -1;
};

CaptureQaView::CaptureQaView() : state_(std::make_unique<State>()) {
  State& s = *state_;
  s.mesh_program = link_program(kMeshVertex, kMeshFragment, "mesh");
  try {
    s.overlay_program = link_program(kOverlayVertex, kOverlayFragment, "overlay");
    s.backdrop_program = link_program(kBackdropVertex, kBackdropFragment, "footage backdrop");
  } catch (...) {
    glDeleteProgram(s.mesh_program);
    if (s.overlay_program) glDeleteProgram(s.overlay_program);
    throw;
  }
  s.clip_from_rig = glGetUniformLocation(s.mesh_program, "clip_from_rig");
  s.eye = glGetUniformLocation(s.mesh_program, "eye");
  s.color = glGetUniformLocation(s.mesh_program, "color");
  s.ambient = glGetUniformLocation(s.mesh_program, "ambient");
  s.headlight = glGetUniformLocation(s.mesh_program, "headlight");
  s.image_size = glGetUniformLocation(s.overlay_program, "image_size");

  glGenVertexArrays(1, &s.mesh_vao);
  glGenVertexArrays(1, &s.overlay_vao);
  glGenBuffers(1, &s.mesh_positions);
  glGenBuffers(1, &s.mesh_indices);
  glGenBuffers(1, &s.overlay_vertices);

  glBindVertexArray(s.mesh_vao);
  glBindBuffer(GL_ARRAY_BUFFER, s.mesh_positions);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(float), nullptr);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, s.mesh_indices);  // recorded in the vertex array

  glBindVertexArray(s.overlay_vao);
  glBindBuffer(GL_ARRAY_BUFFER, s.overlay_vertices);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, 6 * sizeof(float), reinterpret_cast<const void*>(2 * sizeof(float)));

  glGenVertexArrays(1, &s.backdrop_vao);
  glGenBuffers(1, &s.backdrop_corners);
  glBindVertexArray(s.backdrop_vao);
  glBindBuffer(GL_ARRAY_BUFFER, s.backdrop_corners);
  const float corners[12] = {0, 0, 1, 0, 1, 1, 0, 0, 1, 1, 0, 1};
  glBufferData(GL_ARRAY_BUFFER, sizeof corners, corners, GL_STATIC_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 2 * sizeof(float), nullptr);
  glGenTextures(1, &s.backdrop_texture);
  glBindTexture(GL_TEXTURE_2D, s.backdrop_texture);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glBindTexture(GL_TEXTURE_2D, 0);

  glBindVertexArray(0);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  check_gl("setup");
}

CaptureQaView::~CaptureQaView() {
  if (!state_) return;
  State& s = *state_;
  const GLuint buffers[] = {s.mesh_positions, s.mesh_indices, s.overlay_vertices, s.backdrop_corners};
  glDeleteBuffers(4, buffers);
  const GLuint arrays[] = {s.mesh_vao, s.overlay_vao, s.backdrop_vao};
  glDeleteVertexArrays(3, arrays);
  glDeleteTextures(1, &s.backdrop_texture);
  glDeleteProgram(s.mesh_program);
  glDeleteProgram(s.overlay_program);
  glDeleteProgram(s.backdrop_program);
}

void CaptureQaView::draw(const float* positions, int vertex_count, const std::uint32_t* triangles, int triangle_count,
                         const CaptureQaFrame& frame, const QaViewport& viewport, const CaptureQaStyle& style,
                         const QaBackdrop* backdrop) {
  if (vertex_count < 0 || triangle_count < 0 || (vertex_count > 0 && !positions) || (triangle_count > 0 && !triangles))
    throw std::invalid_argument("Solver QA view: expected the mesh's positions and triangles");
  for (size_t i = 0; i < static_cast<size_t>(triangle_count) * 3; ++i)
    if (triangles[i] >= static_cast<std::uint32_t>(vertex_count))
      throw std::invalid_argument("Solver QA view: triangle " + std::to_string(i / 3) + " names vertex " +
                                  std::to_string(triangles[i]) + ", outside the mesh's " +
                                  std::to_string(vertex_count) + " vertices");
  if (backdrop && (backdrop->width != frame.camera.width || backdrop->height != frame.camera.height || !backdrop->rgb))
    throw std::invalid_argument("Solver QA view: the footage of " + frame.camera.name + " is " + std::to_string(backdrop->width) +
                                "x" + std::to_string(backdrop->height) + ", expected the camera's " +
                                std::to_string(frame.camera.width) + "x" + std::to_string(frame.camera.height));
  const QaViewport fit = fit_camera_image(frame.camera, viewport);
  if (fit.width <= 0 || fit.height <= 0) return;
  State& s = *state_;

  glViewport(fit.x, fit.y, fit.width, fit.height);
  glEnable(GL_SCISSOR_TEST);
  glScissor(fit.x, fit.y, fit.width, fit.height);
  glClearColor(style.background[0], style.background[1], style.background[2], style.background[3]);
  glClearDepth(1.0);
  glDepthMask(GL_TRUE);
  glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glDisable(GL_CULL_FACE);
  glDisable(GL_BLEND);

  if (backdrop) {
    glDisable(GL_DEPTH_TEST);  // behind everything: it writes no depth
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, s.backdrop_texture);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, backdrop->width, backdrop->height, 0, GL_RGB, GL_UNSIGNED_BYTE, backdrop->rgb);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    glUseProgram(s.backdrop_program);
    glUniform1i(glGetUniformLocation(s.backdrop_program, "footage"), 0);
    glBindVertexArray(s.backdrop_vao);
    glDrawArrays(GL_TRIANGLES, 0, 6);
    glBindTexture(GL_TEXTURE_2D, 0);
    check_gl("the footage draw");
  }

  double near_depth = 0.0, far_depth = 0.0;
  if (style.draw_mesh && (!backdrop || style.draw_mesh_over_footage) && triangle_count > 0 &&
      depth_range(frame.camera.projection, positions, vertex_count, &near_depth, &far_depth)) {
    render::PinholeCamera camera;
    camera.projection = frame.camera.projection;
    camera.width = frame.camera.width;
    camera.height = frame.camera.height;
    camera.near_depth = near_depth;
    camera.far_depth = far_depth;
    // Column-major floats for glUniformMatrix4fv; window_order: upright in a y-up framebuffer.
    const Eigen::Matrix4f clip_from_rig = render::gl_projection(camera, render::GlRows::window_order).cast<float>();
    const Eigen::Vector3f eye = render::camera_centre(camera.projection).cast<float>();

    glBindVertexArray(s.mesh_vao);
    glBindBuffer(GL_ARRAY_BUFFER, s.mesh_positions);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(static_cast<size_t>(vertex_count) * 3 * sizeof(float)),
                 positions, GL_STREAM_DRAW);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER,
                 static_cast<GLsizeiptr>(static_cast<size_t>(triangle_count) * 3 * sizeof(std::uint32_t)), triangles,
                 GL_STREAM_DRAW);
    glUseProgram(s.mesh_program);
    glUniformMatrix4fv(s.clip_from_rig, 1, GL_FALSE, clip_from_rig.data());
    glUniform3f(s.eye, eye.x(), eye.y(), eye.z());
    glUniform3f(s.color, style.mesh_color[0], style.mesh_color[1], style.mesh_color[2]);
    glUniform1f(s.ambient, style.ambient);
    glUniform1f(s.headlight, style.headlight);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDrawElements(GL_TRIANGLES, triangle_count * 3, GL_UNSIGNED_INT, nullptr);
    glDisable(GL_DEPTH_TEST);
    check_gl("the mesh draw");
  }

  // Overlay sizes: screen pixels, shrunk with a picture smaller than the camera's (down to
  // overlay_min_scale), converted to camera-image pixels.
  const double screen_px_per_image_px = static_cast<double>(fit.width) / frame.camera.width;
  const double shrink = std::clamp(screen_px_per_image_px, std::min(1.0, double{style.overlay_min_scale}), 1.0);
  const OverlayMesh overlay = overlay_mesh(frame, style, shrink / screen_px_per_image_px);
  if (overlay.vertex_count() > 0) {
    glBindVertexArray(s.overlay_vao);
    glBindBuffer(GL_ARRAY_BUFFER, s.overlay_vertices);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(overlay.data.size() * sizeof(float)), overlay.data.data(),
                 GL_STREAM_DRAW);
    glUseProgram(s.overlay_program);
    glUniform2f(s.image_size, static_cast<float>(frame.camera.width), static_cast<float>(frame.camera.height));
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(overlay.vertex_count()));
    glDisable(GL_BLEND);
    check_gl("the overlay draw");
  }

  glUseProgram(0);
  glBindVertexArray(0);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  glDisable(GL_SCISSOR_TEST);
  glViewport(viewport.x, viewport.y, viewport.width, viewport.height);
}

}  // namespace oris::viewer
