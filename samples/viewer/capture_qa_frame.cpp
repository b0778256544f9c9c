// The Solver QA view's data (capture_qa_view.h): one frame and camera of a capture against a solved
// mesh, and its reprojection summary. No GL here.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <stdexcept>

#include "capture_qa_view.h"
#include "oris/render/camera.h"

using namespace oris::importer;

namespace oris::viewer {

namespace {

// The capture's frame numbered `frame`, or nullptr (frames are in increasing order).
const CaptureFrame* find_frame(const Capture& capture, int frame) {
  auto it = std::lower_bound(capture.frames.begin(), capture.frames.end(), frame,
                             [](const CaptureFrame& f, int n) { return f.frame < n; });
  return it != capture.frames.end() && it->frame == frame ? &*it : nullptr;
}

// The marker's skin point on the solved mesh (#V x 3 floats), rig units.
Eigen::Vector3d skin_point(const MarkerPoint& m, const float* positions, int vertex_count) {
  Eigen::Vector3d x = Eigen::Vector3d::Zero();
  for (int k = 0; k < 3; ++k) {
    const int v = m.vertices[static_cast<size_t>(k)];
    if (v < 0 || v >= vertex_count)
      throw std::invalid_argument("Solver QA: marker '" + m.name + "' names vertex " + std::to_string(v) +
                                  ", outside the solved mesh's " + std::to_string(vertex_count) + " vertices");
    const float* p = positions + static_cast<size_t>(v) * 3;
    x += m.weights[static_cast<size_t>(k)] * Eigen::Vector3d(p[0], p[1], p[2]);
  }
  return x;
}

}  // namespace

CaptureQaFrame make_capture_qa_frame(const Capture& capture, const RigDescription& desc, int frame,
                                     const std::string& camera_name, const float* positions, int vertex_count) {
  const int camera_index = capture.find_camera(camera_name);
  if (camera_index < 0) throw std::invalid_argument("Solver QA: the capture has no camera '" + camera_name + "'");
  if (vertex_count < 0 || (vertex_count > 0 && positions == nullptr))
    throw std::invalid_argument("Solver QA: expected the solved mesh's positions");

  CaptureQaFrame out;
  out.frame = frame;
  out.camera = capture.cameras[static_cast<size_t>(camera_index)];
  const CaptureFrame* tracked_frame = find_frame(capture, frame);
  out.in_capture = tracked_frame != nullptr;

  static const std::map<std::string, Eigen::Vector2d> kNoMarkers;
  const std::map<std::string, Eigen::Vector2d>* tracked = &kNoMarkers;
  if (tracked_frame) {
    auto it = tracked_frame->markers.find(camera_name);
    if (it != tracked_frame->markers.end()) tracked = &it->second;
  }

  const Projection& P = out.camera.projection;
  std::set<std::string> described;
  out.markers.reserve(desc.markers.size() + tracked->size());
  for (const MarkerPoint& m : desc.markers) {
    described.insert(m.name);
    QaMarker q;
    q.name = m.name;
    const Eigen::Vector3d x = skin_point(m, positions, vertex_count);
    q.solved_in_front = render::camera_depth(P, x) > 0.0;
    if (q.solved_in_front) q.solved_px = render::project(P, x);
    auto t = tracked->find(m.name);
    if (t != tracked->end()) {
      q.tracked = true;
      q.tracked_px = t->second;
    }
    if (q.compared()) q.error_px = (q.solved_px - q.tracked_px).norm();
    out.markers.push_back(std::move(q));
  }
  for (const auto& [name, px] : *tracked) {
    if (described.count(name)) continue;
    QaMarker q;
    q.name = name;
    q.tracked = true;
    q.tracked_px = px;
    out.markers.push_back(std::move(q));
  }

  if (tracked_frame)
    for (const CurveTrack& c : tracked_frame->curves)
      if (c.camera == camera_name) out.curves.push_back(QaCurve{c.contour, c.span, c.points});
  return out;
}

ReprojectionSummary summarize(const CaptureQaFrame& frame) {
  ReprojectionSummary s;
  double sum = 0.0, sum2 = 0.0;
  for (const QaMarker& m : frame.markers) {
    if (m.tracked) ++s.tracked;
    if (!m.compared()) continue;
    ++s.compared;
    sum += m.error_px;
    sum2 += m.error_px * m.error_px;
    if (s.worst_marker.empty() || m.error_px > s.max_px) {
      s.max_px = m.error_px;
      s.worst_marker = m.name;
    }
  }
  if (s.compared > 0) {
    s.mean_px = sum / s.compared;
    s.rms_px = std::sqrt(sum2 / s.compared);
  }
  s.curves = static_cast<int>(frame.curves.size());
  return s;
}

std::string summary_text(const CaptureQaFrame& frame, const ReprojectionSummary& s) {
  char line[512];
  if (!frame.in_capture) {
    std::snprintf(line, sizeof line, "frame %d, %s: no tracking", frame.frame, frame.camera.name.c_str());
    return line;
  }
  if (s.compared == 0) {
    std::snprintf(line, sizeof line, "frame %d, %s: 0/%d markers compared, %d curves", frame.frame,
                  frame.camera.name.c_str(), s.tracked, s.curves);
    return line;
  }
  std::snprintf(line, sizeof line, "frame %d, %s: %d/%d markers, mean %.2f px, max %.2f px (%s), %d curves",
                frame.frame, frame.camera.name.c_str(), s.compared, s.tracked, s.mean_px, s.max_px,
                s.worst_marker.c_str(), s.curves);
  return line;
}

QaViewport fit_camera_image(const Camera& camera, const QaViewport& viewport) {
  if (camera.width <= 0 || camera.height <= 0 || viewport.width <= 0 || viewport.height <= 0)
    return {viewport.x, viewport.y, 0, 0};
  const double scale = std::min(static_cast<double>(viewport.width) / camera.width,
                                static_cast<double>(viewport.height) / camera.height);
  QaViewport fit;
  fit.width = std::clamp(static_cast<int>(std::lround(camera.width * scale)), 1, viewport.width);
  fit.height = std::clamp(static_cast<int>(std::lround(camera.height * scale)), 1, viewport.height);
  fit.x = viewport.x + (viewport.width - fit.width) / 2;
  fit.y = viewport.y + (viewport.height - fit.height) / 2;
  return fit;
}

}  // namespace oris::viewer
