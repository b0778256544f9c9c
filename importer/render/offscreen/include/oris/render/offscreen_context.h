// OffscreenContext: a headless OpenGL context (OSMesa, llvmpipe; no window, no display) that renders
// triangle meshes seen through a PinholeCamera into images: shaded RGBA pictures, per-pixel label images
// and camera-space depth (rig units). Threads: create one per thread and reuse it across frames (the
// framebuffer is reallocated only when a render asks for another size); a context is current only inside
// its calls, so it may move between threads, but two threads must not use it at once. Errors: RenderError
// saying which step failed.
//   oris::render::OffscreenContext gl(1920, 1080);  // then per frame:
//   LabelRender r = gl.render_labels(vertices, triangles, labels, camera);
#pragma once

#include <memory>
#include <string>

#include "oris/render/camera.h"
#include "oris/render/image.h"
#include "oris/render/mesh_types.h"
#include "oris/render/shaded_style.h"

namespace oris::render {

// A label render: the label of the front-most triangle and its depth at every pixel centre, at
// `supersample` x the camera's resolution (full resolution, for sub-pixel outline tracing). `camera`
// is the (scaled) camera of these images.
struct LabelRender {
  LabelImage labels;
  DepthImage depth;
  PinholeCamera camera;
  int supersample = 1;
};

class OffscreenContext {
 public:
  // Creates the OSMesa context (24-bit depth, compatibility profile) and a width x height framebuffer.
  // Throws RenderError when OSMesa cannot create a context (no llvmpipe/softpipe driver) or lacks
  // framebuffer objects.
  OffscreenContext(int width, int height);
  ~OffscreenContext();
  OffscreenContext(const OffscreenContext&) = delete;
  OffscreenContext& operator=(const OffscreenContext&) = delete;
  OffscreenContext(OffscreenContext&&) noexcept;
  OffscreenContext& operator=(OffscreenContext&&) noexcept;

  // glGetString(GL_VERSION) and glGetString(GL_RENDERER), e.g. "4.5 (Compatibility Profile) Mesa 22.3.6"
  // and "llvmpipe (LLVM 15.0.6, 256 bits)".
  std::string gl_version() const;
  std::string gl_renderer() const;

  // The lit mesh, camera.width x camera.height RGBA, smooth normals from the mesh, both faces lit.
  RgbaImage render_shaded(const importer::Vertices& vertices, const importer::Triangles& triangles, const PinholeCamera& camera,
                          const ShadedStyle& style = {});

  // Each pixel centre's front-most triangle label (labels: #F; 0 where empty) and depth, no lighting,
  // no antialiasing: exactly what the rasterizer covered. supersample 1..4.
  LabelRender render_labels(const importer::Vertices& vertices, const importer::Triangles& triangles,
                            const TriangleLabels& labels, const PinholeCamera& camera, int supersample = 1);
  // The same into `out`, reusing its memory (for frame loops).
  void render_labels(const importer::Vertices& vertices, const importer::Triangles& triangles, const TriangleLabels& labels,
                     const PinholeCamera& camera, int supersample, LabelRender& out);

  // Depth only: camera.width x camera.height, rig units along the optical axis, +inf where empty.
  DepthImage render_depth(const importer::Vertices& vertices, const importer::Triangles& triangles, const PinholeCamera& camera);
  void render_depth(const importer::Vertices& vertices, const importer::Triangles& triangles, const PinholeCamera& camera,
                    DepthImage& out);

  // For renderers that make their own GL calls on this context (gpu_morph_renderer.h): makes it current
  // on this thread with its width x height framebuffer bound (reallocated only when the size changes)
  // and the default render state the renders above start from. Throws RenderError as they do.
  void bind_framebuffer(int width, int height);
  // Makes the context current on this thread, leaving the framebuffer and state as they are.
  void make_current();

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace oris::render
