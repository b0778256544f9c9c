// The viewer's 3D view (samples/viewer): each shown node played on the runtime's GPU path
// (runtime::GpuMorphFrame for the weights, overrides and corrective; render::GpuMorphPipeline for the
// transform-feedback passes and the lit draw) on the GL context current at construction, drawn through
// an orbit camera into a rectangle of the bound framebuffer. GL calls only, no GL library linked.
#pragma once

#include <memory>
#include <vector>

#include "oris/render/camera.h"
#include "viewer_state.h"

namespace oris::viewer {

// GL window rectangle (y up), pixels.
struct GlRect {
  int x = 0, y = 0, width = 0, height = 0;
};

// The orbit camera of `state`'s view on node `node` for a width x height picture (rig space metres).
render::PinholeCamera orbit_camera(const ViewerState& state, size_t node, int width, int height);

class ViewerScene {
 public:
  explicit ViewerScene(const ViewerState& state);  // the GL context current; throws RenderError
  ~ViewerScene();                                  // the same context current
  ViewerScene(const ViewerScene&) = delete;
  ViewerScene& operator=(const ViewerScene&) = delete;

  // Clears `area` and draws the node(s) state.view() shows at state's current frame.
  void draw(const ViewerState& state, const GlRect& area);

  // Node 0's morphed positions at the last draw (#V x 3 metres), read back from the GPU on request.
  const std::vector<float>& actor_positions();

 private:
  struct Node;
  void update(const ViewerState& state, Node& n);
  std::vector<std::unique_ptr<Node>> nodes_;
  std::vector<float> actor_positions_;
};

}  // namespace oris::viewer
