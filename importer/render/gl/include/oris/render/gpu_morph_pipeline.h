// GpuMorphPipeline: the GL half of the runtime's GPU path (oris/runtime/gpu_morph_layout.h,
// gpu_morph_shaders.h) on whatever OpenGL 3.3 context is current: a clip node's buffers uploaded once,
// then per frame pass 1 (morphed positions) and pass 2 (normals) by transform feedback, and the shaded
// draw into the bound framebuffer. It links no GL library (oris_render_gl): GpuMorphRenderer runs it on
// the OSMesa context, the viewer (samples/viewer) on a GLFW window's or on OSMesa.
//
// Every call needs the context it was made on current on the calling thread (the destructor too).
#pragma once

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "oris/render/camera.h"
#include "oris/render/mesh_types.h"
#include "oris/runtime/clip.h"
#include "oris/runtime/gpu_morph_layout.h"
#include "oris/runtime/span.h"

namespace oris::render {

struct ShadedStyle;

class GpuMorphPipeline {
 public:
  // Builds the node's layout, uploads it and compiles the shaders. Throws RenderError when the context
  // lacks GLSL 3.30 or buffer textures big enough for the deltas, or a shader fails to compile.
  explicit GpuMorphPipeline(const runtime::ClipNode& node);
  ~GpuMorphPipeline();
  GpuMorphPipeline(const GpuMorphPipeline&) = delete;
  GpuMorphPipeline& operator=(const GpuMorphPipeline&) = delete;

  const runtime::GpuMorphLayout& layout() const;
  // The neutral's bounding box centre (metres): the draw's local origin.
  const Eigen::Vector3d& origin() const;
  bool morphed() const;

  // Passes 1 and 2 (see GpuMorphRenderer::morph). Throws std::invalid_argument on wrong sizes.
  void morph(runtime::Span<const runtime::GpuActiveTarget> active, runtime::Span<const float> corrective);
  void read_back(std::vector<float>* positions, std::vector<float>* normals);

  // Draws the last morph into the bound framebuffer and viewport (depth test as the caller set it):
  // `camera`'s projection through gl_projection(camera, rows), lit by a headlight and a key light as
  // ShadedStyle says; `line_scale` multiplies the wireframe width (supersampling). Clears nothing.
  void draw(const PinholeCamera& camera, GlRows rows, const ShadedStyle& style, float line_scale = 1.0f);

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace oris::render
