// The viewer's 3D view (samples/viewer/viewer_scene.h).
#include "viewer_scene.h"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>

#include <algorithm>
#include <cmath>

#include "oris/render/gpu_morph_pipeline.h"
#include "oris/render/shaded_style.h"
#include "oris/render/render_error.h"
#include "oris/runtime/gpu_morph_frame.h"

namespace oris::viewer {

namespace {

constexpr double kFovYDeg = 25.0;
constexpr double kPi = 3.14159265358979323846;

// The neutral's bounding box: centre and half diagonal, metres.
void neutral_bounds(const runtime::ClipNode& node, Eigen::Vector3d* centre, double* radius) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = Eigen::Vector3d::Constant(-1e300);
  const std::vector<float>& p = node.positions();
  for (size_t v = 0; v < node.vertex_count(); ++v)
    for (int c = 0; c < 3; ++c) {
      lo[c] = std::min(lo[c], double(p[v * 3 + size_t(c)]));
      hi[c] = std::max(hi[c], double(p[v * 3 + size_t(c)]));
    }
  *centre = 0.5 * (lo + hi);
  *radius = std::max(1e-6, 0.5 * (hi - lo).norm());
}

}  // namespace

render::PinholeCamera orbit_camera(const ViewerState& state, size_t node, int width, int height) {
  Eigen::Vector3d centre;
  double radius = 0;
  neutral_bounds(state.clip().node(node), &centre, &radius);
  const ViewSettings& v = state.view();
  const double yaw = v.yaw_deg * kPi / 180.0, pitch = v.pitch_deg * kPi / 180.0;
  // +Y up, +Z out of the face: yaw 0, pitch 0 looks at the face from the front.
  const Eigen::Vector3d dir(std::sin(yaw) * std::cos(pitch), std::sin(pitch), std::cos(yaw) * std::cos(pitch));
  const double half_fov = 0.5 * kFovYDeg * kPi / 180.0;
  const double distance = 1.1 * radius / std::sin(half_fov) / v.zoom;
  const Eigen::Vector3d up_hint(0, 1, 0);
  const Eigen::Vector3d right = up_hint.cross(dir).normalized(), up = dir.cross(right).normalized();
  const Eigen::Vector3d target = centre - v.pan_x * radius * right + v.pan_y * radius * up;
  const Eigen::Vector3d eye = target + distance * dir;
  const double near_depth = std::max(1e-3 * distance, distance - 2.0 * radius);
  return render::make_look_at_camera(render::intrinsics_from_fov(width, height, kFovYDeg), width, height, eye, target,
                                     up, near_depth, distance + 2.0 * radius);
}

struct ViewerScene::Node {
  size_t index = 0;
  runtime::GpuMorphFrame frame;
  render::GpuMorphPipeline pipeline;
  unsigned revision = 0;
  Node(const ViewerState& state, size_t i) : index(i), frame(state.clip_ptr(), i), pipeline(state.clip().node(i)) {}
};

ViewerScene::ViewerScene(const ViewerState& state) {
  for (size_t i = 0; i < state.clip().node_count(); ++i) nodes_.push_back(std::make_unique<Node>(state, i));
}

ViewerScene::~ViewerScene() = default;

void ViewerScene::update(const ViewerState& state, Node& n) {
  if (n.revision != state.revision()) {
    std::string error;
    if (!n.frame.set_overrides(state.overrides(), &error)) n.frame.clear_overrides();  // checked on edit
    n.frame.set_correctives_enabled(state.view().correctives);
    n.revision = state.revision();
  }
  const runtime::Clip& clip = state.clip();
  const double time_s = (double(state.current_frame()) - clip.time_origin_frame()) / clip.fps();
  if (!n.frame.evaluate(time_s)) throw render::RenderError("the runtime cannot evaluate frame " + std::to_string(state.current_frame()));
  n.pipeline.morph(n.frame.active_targets(), n.frame.corrective());
}

void ViewerScene::draw(const ViewerState& state, const GlRect& area) {
  std::vector<size_t> shown;
  const int creature = state.clip().find_node("creature");
  switch (state.view().nodes) {
    case NodeView::kActor: shown = {0}; break;
    case NodeView::kCreature: shown = {creature >= 0 ? size_t(creature) : 0}; break;
    case NodeView::kSideBySide:
      shown = {0};
      if (creature >= 0) shown.push_back(size_t(creature));
      break;
  }
  // The shown nodes, and node 0 always: the Solver QA view reads its positions.
  for (size_t i = 0; i < nodes_.size(); ++i)
    if (i == 0 || std::find(shown.begin(), shown.end(), i) != shown.end()) update(state, *nodes_[i]);

  glEnable(GL_SCISSOR_TEST);
  glScissor(area.x, area.y, area.width, area.height);
  glClearColor(34 / 255.0f, 38 / 255.0f, 46 / 255.0f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glDisable(GL_SCISSOR_TEST);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDisable(GL_BLEND);
  glDisable(GL_CULL_FACE);
  glFrontFace(GL_CCW);  // window row order: outward faces wind counter-clockwise (the shader lights by facing)
  render::ShadedStyle style;
  style.wireframe = state.view().wireframe;
  style.wireframe_width_px = 1.0f;
  const int columns = int(shown.size());
  for (int c = 0; c < columns; ++c) {
    const int x0 = area.x + area.width * c / columns, x1 = area.x + area.width * (c + 1) / columns;
    const GlRect r{x0, area.y, x1 - x0, area.height};
    if (r.width < 1 || r.height < 1) continue;
    glViewport(r.x, r.y, r.width, r.height);
    Node& n = *nodes_[shown[size_t(c)]];
    n.pipeline.draw(orbit_camera(state, n.index, r.width, r.height), render::GlRows::window_order, style);
  }
  glDisable(GL_DEPTH_TEST);
}

const std::vector<float>& ViewerScene::actor_positions() {
  nodes_.front()->pipeline.read_back(&actor_positions_, nullptr);
  return actor_positions_;
}

}  // namespace oris::viewer
