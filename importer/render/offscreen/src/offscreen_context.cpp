#include "oris/render/offscreen_context.h"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/osmesa.h>
#include <GL/gl.h>
#include <GL/glext.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "oris/render/mesh_normals.h"
#include "oris/render/render_error.h"

using namespace oris::importer;

namespace oris::render {

namespace {

constexpr int kDefaultBufferSize = 16;  // OSMesa's own buffer: unused, every render goes to the FBO

const char* gl_error_name(GLenum e) {
  switch (e) {
    case GL_INVALID_ENUM: return "GL_INVALID_ENUM";
    case GL_INVALID_VALUE: return "GL_INVALID_VALUE";
    case GL_INVALID_OPERATION: return "GL_INVALID_OPERATION";
    case GL_STACK_OVERFLOW: return "GL_STACK_OVERFLOW";
    case GL_STACK_UNDERFLOW: return "GL_STACK_UNDERFLOW";
    case GL_OUT_OF_MEMORY: return "GL_OUT_OF_MEMORY";
    case GL_INVALID_FRAMEBUFFER_OPERATION: return "GL_INVALID_FRAMEBUFFER_OPERATION";
    default: return "unknown GL error";
  }
}

// Throws RenderError naming every pending GL error and the step that raised it.
void check_gl(const char* step) {
  GLenum e = glGetError();
  if (e == GL_NO_ERROR) return;
  std::string message = std::string("OpenGL error during ") + step + ":";
  for (int guard = 0; e != GL_NO_ERROR && guard < 8; e = glGetError(), ++guard) {
    char code[16];
    std::snprintf(code, sizeof code, "0x%04x", e);
    message += std::string(" ") + gl_error_name(e) + " (" + code + ")";
  }
  throw RenderError(message);
}

void validate_mesh(const Vertices& vertices, const Triangles& triangles) {
  const Eigen::Index n = vertices.rows();
  if (!vertices.allFinite()) throw std::invalid_argument("render: expected finite vertex positions");
  if (triangles.size() > 0 && (triangles.minCoeff() < 0 || triangles.maxCoeff() >= n))
    throw std::invalid_argument("render: expected triangle indices in [0, " + std::to_string(n) + ")");
}

void validate_supersample(int k) {
  if (k < 1 || k > 4) throw std::invalid_argument("render: expected a supersample factor in 1..4, got " + std::to_string(k));
}

// Vertex positions relative to `origin`, as float for GL (the offset keeps float rounding small).
void float_positions(const Vertices& vertices, const Eigen::Vector3d& origin, std::vector<float>& out) {
  out.resize(static_cast<size_t>(vertices.rows()) * 3);
  for (Eigen::Index v = 0; v < vertices.rows(); ++v)
    for (int c = 0; c < 3; ++c) out[static_cast<size_t>(v) * 3 + c] = static_cast<float>(vertices(v, c) - origin[c]);
}

Eigen::Vector3d bounding_box_centre(const Vertices& vertices) {
  if (vertices.rows() == 0) return Eigen::Vector3d::Zero();
  return 0.5 * (vertices.colwise().minCoeff() + vertices.colwise().maxCoeff()).transpose();
}

// gl_projection(camera) applied to points given relative to `origin`. Image row order: GL row r is
// image row r, so read-back needs no flip.
Eigen::Matrix4d projection_with_origin(const PinholeCamera& camera, const Eigen::Vector3d& origin) {
  Eigen::Matrix4d translate = Eigen::Matrix4d::Identity();
  translate.block<3, 1>(0, 3) = origin;
  return gl_projection(camera, GlRows::image_order) * translate;
}

}  // namespace

struct OffscreenContext::State {
  OSMesaContext context = nullptr;
  std::vector<unsigned char> default_buffer;  // kDefaultBufferSize^2 RGBA, required by OSMesaMakeCurrent
  GLuint framebuffer = 0, color_buffer = 0, depth_buffer = 0;
  int width = 0, height = 0;  // the FBO's current size
  GLint max_size = 0;
  // Scratch reused across frames (re-allocating big buffers every frame costs page faults).
  std::vector<float> positions;       // #V x 3 or 3 #F x 3, relative to the mesh's box centre
  std::vector<std::uint8_t> colors;   // 3 #F x 4 label colours

  void make_current() {
    if (!OSMesaMakeCurrent(context, default_buffer.data(), GL_UNSIGNED_BYTE, kDefaultBufferSize, kDefaultBufferSize))
      throw RenderError("OSMesaMakeCurrent failed: cannot bind the offscreen context to this thread");
  }

  // Makes the context current and the FBO width x height (reallocated only when the size changes).
  void bind(int w, int h) {
    if (w <= 0 || h <= 0 || w > max_size || h > max_size)
      throw RenderError("render: image size " + std::to_string(w) + "x" + std::to_string(h) +
                        " is outside what the rasterizer supports (1.." + std::to_string(max_size) + " per side)");
    make_current();
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer);
    if (w != width || h != height) {
      glBindRenderbuffer(GL_RENDERBUFFER, color_buffer);
      glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w, h);
      glBindRenderbuffer(GL_RENDERBUFFER, depth_buffer);
      glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT32F, w, h);
      glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color_buffer);
      glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_buffer);
      check_gl("framebuffer allocation");
      const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
      if (status != GL_FRAMEBUFFER_COMPLETE)
        throw RenderError("render: the " + std::to_string(w) + "x" + std::to_string(h) +
                          " framebuffer is incomplete (status " + std::to_string(status) + ")");
      width = w;
      height = h;
    }
    glViewport(0, 0, w, h);
    glDrawBuffer(GL_COLOR_ATTACHMENT0);
    glReadBuffer(GL_COLOR_ATTACHMENT0);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glDisable(GL_BLEND);
    glDisable(GL_DITHER);
    glDisable(GL_CULL_FACE);
    glFrontFace(GL_CW);  // image row order flips the picture in GL's y: outward faces wind clockwise
    glDisable(GL_LIGHTING);
    glDisable(GL_MULTISAMPLE);
    glDisable(GL_POLYGON_OFFSET_FILL);
    glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDepthMask(GL_TRUE);
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    glClearDepth(1.0);
    // A render that threw may have left arrays enabled that point at freed memory.
    glDisableClientState(GL_VERTEX_ARRAY);
    glDisableClientState(GL_NORMAL_ARRAY);
    glDisableClientState(GL_COLOR_ARRAY);
    check_gl("render state setup");
  }

  void load_camera(const PinholeCamera& camera, const Eigen::Vector3d& origin) {
    const Eigen::Matrix4d m = projection_with_origin(camera, origin);  // column-major, as GL wants
    glMatrixMode(GL_PROJECTION);
    glLoadMatrixd(m.data());
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
  }

  // Linearized depth of the bound FBO (rows already top first).
  void read_depth(const PinholeCamera& camera, DepthImage& out) {
    out.width = camera.width;
    out.height = camera.height;
    out.depth.resize(static_cast<size_t>(camera.width) * camera.height);
    glReadPixels(0, 0, camera.width, camera.height, GL_DEPTH_COMPONENT, GL_FLOAT, out.depth.data());
    check_gl("depth read-back");
    for (float& d : out.depth)
      d = static_cast<float>(linearize_window_depth(d, camera.near_depth, camera.far_depth));
  }

  ~State() {
    if (!context) return;
    if (OSMesaMakeCurrent(context, default_buffer.data(), GL_UNSIGNED_BYTE, kDefaultBufferSize, kDefaultBufferSize)) {
      glBindFramebuffer(GL_FRAMEBUFFER, 0);
      if (framebuffer) glDeleteFramebuffers(1, &framebuffer);
      const GLuint buffers[2] = {color_buffer, depth_buffer};
      glDeleteRenderbuffers(2, buffers);
    }
    OSMesaDestroyContext(context);
  }
};

OffscreenContext::OffscreenContext(int width, int height) : state_(std::make_unique<State>()) {
  // Mesa 22's OSMesa crashes instead of failing when GALLIUM_DRIVER names a driver it cannot start.
  if (const char* driver = std::getenv("GALLIUM_DRIVER");
      driver && *driver && std::strcmp(driver, "llvmpipe") != 0 && std::strcmp(driver, "softpipe") != 0)
    throw RenderError(std::string("OSMesa context not created: GALLIUM_DRIVER=") + driver +
                      ", but oris renders headless through Mesa's llvmpipe (or softpipe) software driver; unset "
                      "GALLIUM_DRIVER or set it to llvmpipe");
  const int attributes[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24, OSMESA_STENCIL_BITS, 0,
                            OSMESA_ACCUM_BITS, 0, OSMESA_PROFILE, OSMESA_COMPAT_PROFILE,
                            OSMESA_CONTEXT_MAJOR_VERSION, 2, OSMESA_CONTEXT_MINOR_VERSION, 1, 0};
  state_->context = OSMesaCreateContextAttribs(attributes, nullptr);
  if (!state_->context) state_->context = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
  if (!state_->context)
    throw RenderError(
        "OSMesaCreateContextAttribs failed: OSMesa could not create a software OpenGL context. oris renders "
        "headless through Mesa's llvmpipe (or softpipe) driver: install libosmesa6 and libgl1-mesa-dri, and leave "
        "GALLIUM_DRIVER unset or set it to llvmpipe");
  state_->default_buffer.assign(static_cast<size_t>(kDefaultBufferSize) * kDefaultBufferSize * 4, 0);
  state_->make_current();
  const char* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  int major = 0;
  if (!version || std::sscanf(version, "%d", &major) != 1 || major < 3)
    throw RenderError(std::string("OSMesa gave OpenGL ") + (version ? version : "(unknown)") +
                      "; oris needs OpenGL 3.0 or newer (framebuffer objects): use Mesa's llvmpipe driver");
  glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &state_->max_size);
  glGenFramebuffers(1, &state_->framebuffer);
  glGenRenderbuffers(1, &state_->color_buffer);
  glGenRenderbuffers(1, &state_->depth_buffer);
  check_gl("context creation");
  state_->bind(width, height);
}

OffscreenContext::~OffscreenContext() = default;
OffscreenContext::OffscreenContext(OffscreenContext&&) noexcept = default;
OffscreenContext& OffscreenContext::operator=(OffscreenContext&&) noexcept = default;

std::string OffscreenContext::gl_version() const {
  state_->make_current();
  return reinterpret_cast<const char*>(glGetString(GL_VERSION));
}

std::string OffscreenContext::gl_renderer() const {
  state_->make_current();
  return reinterpret_cast<const char*>(glGetString(GL_RENDERER));
}

RgbaImage OffscreenContext::render_shaded(const Vertices& vertices, const Triangles& triangles,
                                          const PinholeCamera& camera, const ShadedStyle& style) {
  validate_mesh(vertices, triangles);
  validate_supersample(style.supersample);
  if (style.vertex_colors.rows() != 0 && style.vertex_colors.rows() != vertices.rows())
    throw std::invalid_argument("render_shaded: expected vertex_colors with one row per vertex (" +
                                std::to_string(vertices.rows()) + "), got " + std::to_string(style.vertex_colors.rows()));
  const int k = style.supersample;
  const PinholeCamera big = scaled_camera(camera, k);
  State& s = *state_;
  s.bind(big.width, big.height);

  const Eigen::Vector3d origin = bounding_box_centre(vertices);
  float_positions(vertices, origin, s.positions);
  const auto normals = vertex_normals(vertices, triangles);

  glClearColor(style.background.r / 255.0f, style.background.g / 255.0f, style.background.b / 255.0f,
               style.background.a / 255.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  s.load_camera(big, origin);

  // Lights are directional, given in rig space (the modelview is the identity): a headlight from the
  // camera and a key light from above-left of it. Diffuse only, both faces lit.
  const Eigen::Vector3d forward = optical_axis(camera.projection), down = image_down_axis(camera.projection),
                        right = image_right_axis(camera.projection);
  const Eigen::Vector3d to_head = -forward, to_key = (-forward - 0.7 * down - 0.5 * right).normalized();
  const GLfloat head_position[4] = {float(to_head.x()), float(to_head.y()), float(to_head.z()), 0.0f};
  const GLfloat key_position[4] = {float(to_key.x()), float(to_key.y()), float(to_key.z()), 0.0f};
  const GLfloat head_diffuse[4] = {style.headlight, style.headlight, style.headlight, 1.0f};
  const GLfloat key_diffuse[4] = {style.key_light, style.key_light, style.key_light, 1.0f};
  const GLfloat black[4] = {0.0f, 0.0f, 0.0f, 1.0f};
  const GLfloat ambient[4] = {style.ambient, style.ambient, style.ambient, 1.0f};
  glEnable(GL_LIGHTING);
  glLightModelfv(GL_LIGHT_MODEL_AMBIENT, ambient);
  glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_TRUE);
  glEnable(GL_LIGHT0);
  glLightfv(GL_LIGHT0, GL_POSITION, head_position);
  glLightfv(GL_LIGHT0, GL_DIFFUSE, head_diffuse);
  glLightfv(GL_LIGHT0, GL_SPECULAR, black);
  glLightfv(GL_LIGHT0, GL_AMBIENT, black);
  glEnable(GL_LIGHT1);
  glLightfv(GL_LIGHT1, GL_POSITION, key_position);
  glLightfv(GL_LIGHT1, GL_DIFFUSE, key_diffuse);
  glLightfv(GL_LIGHT1, GL_SPECULAR, black);
  glLightfv(GL_LIGHT1, GL_AMBIENT, black);
  glMaterialfv(GL_FRONT_AND_BACK, GL_SPECULAR, black);
  glEnable(GL_COLOR_MATERIAL);
  glColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE);
  glShadeModel(GL_SMOOTH);
  check_gl("lighting setup");

  glEnableClientState(GL_VERTEX_ARRAY);
  glEnableClientState(GL_NORMAL_ARRAY);
  glVertexPointer(3, GL_FLOAT, 0, s.positions.data());
  glNormalPointer(GL_FLOAT, 0, normals.data());
  if (style.vertex_colors.rows() > 0) {
    glEnableClientState(GL_COLOR_ARRAY);
    glColorPointer(3, GL_FLOAT, 0, style.vertex_colors.data());
  } else {
    glColor3f(style.color.x(), style.color.y(), style.color.z());
  }
  if (style.wireframe) {
    glEnable(GL_POLYGON_OFFSET_FILL);  // the surface slightly behind its own edges
    glPolygonOffset(1.0f, 1.0f);
  }
  const GLsizei index_count = static_cast<GLsizei>(triangles.size());
  glDrawElements(GL_TRIANGLES, index_count, GL_UNSIGNED_INT, triangles.data());
  glDisableClientState(GL_COLOR_ARRAY);
  glDisableClientState(GL_NORMAL_ARRAY);
  check_gl("shaded mesh draw");

  if (style.wireframe) {
    glDisable(GL_POLYGON_OFFSET_FILL);
    glDisable(GL_LIGHTING);
    glColor3f(style.wireframe_color.x(), style.wireframe_color.y(), style.wireframe_color.z());
    glPolygonMode(GL_FRONT_AND_BACK, GL_LINE);
    glLineWidth(std::max(1.0f, style.wireframe_width_px * static_cast<float>(k)));
    glDepthFunc(GL_LEQUAL);
    glDrawElements(GL_TRIANGLES, index_count, GL_UNSIGNED_INT, triangles.data());
    glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
    check_gl("wireframe draw");
  }
  glDisableClientState(GL_VERTEX_ARRAY);
  glDisable(GL_LIGHTING);
  glDisable(GL_COLOR_MATERIAL);

  RgbaImage image;
  image.width = big.width;
  image.height = big.height;
  image.pixels.resize(static_cast<size_t>(big.width) * big.height * 4);
  glReadPixels(0, 0, big.width, big.height, GL_RGBA, GL_UNSIGNED_BYTE, image.pixels.data());
  check_gl("colour read-back");
  return k == 1 ? image : downsample_box(image, k);
}

LabelRender OffscreenContext::render_labels(const Vertices& vertices, const Triangles& triangles,
                                            const TriangleLabels& labels, const PinholeCamera& camera,
                                            int supersample) {
  LabelRender out;
  render_labels(vertices, triangles, labels, camera, supersample, out);
  return out;
}

void OffscreenContext::render_labels(const Vertices& vertices, const Triangles& triangles,
                                     const TriangleLabels& labels, const PinholeCamera& camera, int supersample,
                                     LabelRender& out) {
  validate_mesh(vertices, triangles);
  validate_supersample(supersample);
  if (labels.size() != triangles.rows())
    throw std::invalid_argument("render_labels: expected one label per triangle (" + std::to_string(triangles.rows()) +
                                "), got " + std::to_string(labels.size()));
  out.camera = scaled_camera(camera, supersample);
  out.supersample = supersample;
  const PinholeCamera& big = out.camera;
  State& s = *state_;
  s.bind(big.width, big.height);

  // Flat colour per triangle needs unshared corners: 3 positions and 3 colours per triangle.
  const Eigen::Vector3d origin = bounding_box_centre(vertices);
  const Eigen::Index face_count = triangles.rows();
  s.positions.resize(static_cast<size_t>(face_count) * 9);
  s.colors.resize(static_cast<size_t>(face_count) * 12);
  for (Eigen::Index f = 0; f < face_count; ++f) {
    for (int c = 0; c < 3; ++c) {
      const int v = triangles(f, c);
      float* p = s.positions.data() + (static_cast<size_t>(f) * 3 + c) * 3;
      for (int i = 0; i < 3; ++i) p[i] = static_cast<float>(vertices(v, i) - origin[i]);
      std::uint8_t* q = s.colors.data() + (static_cast<size_t>(f) * 3 + c) * 4;
      q[0] = labels[f];
      q[1] = q[2] = 0;
      q[3] = 255;
    }
  }

  glClearColor(0.0f, 0.0f, 0.0f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  s.load_camera(big, origin);
  glShadeModel(GL_FLAT);
  glEnableClientState(GL_VERTEX_ARRAY);
  glEnableClientState(GL_COLOR_ARRAY);
  glVertexPointer(3, GL_FLOAT, 0, s.positions.data());
  glColorPointer(4, GL_UNSIGNED_BYTE, 0, s.colors.data());
  glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(face_count * 3));
  glDisableClientState(GL_COLOR_ARRAY);
  glDisableClientState(GL_VERTEX_ARRAY);
  glShadeModel(GL_SMOOTH);
  check_gl("label mesh draw");

  out.labels.width = big.width;
  out.labels.height = big.height;
  out.labels.labels.resize(static_cast<size_t>(big.width) * big.height);
  glReadPixels(0, 0, big.width, big.height, GL_RED, GL_UNSIGNED_BYTE, out.labels.labels.data());
  check_gl("label read-back");
  s.read_depth(big, out.depth);
}

DepthImage OffscreenContext::render_depth(const Vertices& vertices, const Triangles& triangles,
                                          const PinholeCamera& camera) {
  DepthImage out;
  render_depth(vertices, triangles, camera, out);
  return out;
}

void OffscreenContext::render_depth(const Vertices& vertices, const Triangles& triangles,
                                    const PinholeCamera& camera, DepthImage& out) {
  validate_mesh(vertices, triangles);
  State& s = *state_;
  s.bind(camera.width, camera.height);
  const Eigen::Vector3d origin = bounding_box_centre(vertices);
  float_positions(vertices, origin, s.positions);
  glClear(GL_DEPTH_BUFFER_BIT);
  s.load_camera(camera, origin);
  glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
  glEnableClientState(GL_VERTEX_ARRAY);
  glVertexPointer(3, GL_FLOAT, 0, s.positions.data());
  glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(triangles.size()), GL_UNSIGNED_INT, triangles.data());
  glDisableClientState(GL_VERTEX_ARRAY);
  glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  check_gl("depth mesh draw");
  s.read_depth(camera, out);
}

void OffscreenContext::bind_framebuffer(int width, int height) { state_->bind(width, height); }

void OffscreenContext::make_current() { state_->make_current(); }

}  // namespace oris::render
