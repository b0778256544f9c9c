// GpuMorphRenderer: the runtime's GPU path (oris/runtime/gpu_morph_layout.h, gpu_morph_shaders.h)
// driven on an OffscreenContext (OSMesa, llvmpipe): a clip node's buffers uploaded once, then per frame
// pass 1 (morphed positions) and pass 2 (normals) by transform feedback, and a shaded draw of the result
// through a PinholeCamera, lit like OffscreenContext::render_shaded. Units: metres, pixels. Threads: one
// thread at a time, like the context (which must outlive the renderer; the renderer owns its GL objects).
// Errors: RenderError (no GLSL 3.30, buffer textures too small, a shader that does not compile),
// std::invalid_argument on wrong sizes.
#pragma once

#include <memory>
#include <vector>

#include "oris/render/offscreen_context.h"
#include "oris/runtime/clip.h"
#include "oris/runtime/gpu_morph_frame.h"
#include "oris/runtime/gpu_morph_layout.h"
#include "oris/runtime/span.h"

namespace oris::render {

//   oris::render::OffscreenContext gl(256, 256);
//   oris::render::GpuMorphRenderer gpu(gl, clip->node(0));
//   oris::runtime::GpuMorphFrame frame(clip, 0);
//   frame.evaluate(t);
//   gpu.morph(frame);
//   RgbaImage picture = gpu.draw(camera, style);
class GpuMorphRenderer {
 public:
  // Builds the node's layout, uploads it and compiles the shaders. Throws RenderError when the context
  // lacks GLSL 3.30 or buffer textures big enough for the deltas (3 #T #V texels), or a shader fails
  // to compile (the message holds the compiler's log).
  GpuMorphRenderer(OffscreenContext& gl, const runtime::ClipNode& node);
  ~GpuMorphRenderer();
  GpuMorphRenderer(const GpuMorphRenderer&) = delete;
  GpuMorphRenderer& operator=(const GpuMorphRenderer&) = delete;

  const runtime::GpuMorphLayout& layout() const;

  // Passes 1 and 2 for one frame: `active` (at most #T entries) and `corrective` (#C x 3 metres, or
  // empty: none). Throws std::invalid_argument on wrong sizes.
  void morph(runtime::Span<const runtime::GpuActiveTarget> active, runtime::Span<const float> corrective);
  void morph(const runtime::GpuMorphFrame& frame) { morph(frame.active_targets(), frame.corrective()); }

  // The last morph's transform-feedback buffers, read back: #V x 3 positions (metres) and unit normals.
  void read_back(std::vector<float>* positions, std::vector<float>* normals);

  // The last morph, camera.width x camera.height RGBA, shaded as ShadedStyle says (style.vertex_colors
  // is not supported: the surface has style.color).
  RgbaImage draw(const PinholeCamera& camera, const ShadedStyle& style = {});

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace oris::render
