// Named views of a clip node (importer/render/gl/include/oris/render/clip_views.h).
#include "oris/render/clip_views.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace oris::render {

namespace {

bool starts_with(const std::string& s, const char* prefix) { return s.rfind(prefix, 0) == 0; }

// The vertices the targets accepted by `use` move by more than `fraction` of their largest delta.
template <class Use>
std::vector<Eigen::Vector3d> moved_points(const runtime::ClipNode& node, Use use, double fraction) {
  const runtime::MorphTargets& t = node.targets();
  std::vector<double> moved(node.vertex_count(), 0.0);
  double largest = 0.0;
  for (size_t k = 0; k < t.count(); ++k) {
    if (!use(t.names[k])) continue;
    for (uint32_t e = t.offsets[k]; e < t.offsets[k + 1]; ++e) {
      const float* d = t.deltas.data() + size_t(e) * 3;
      const double length = std::sqrt(double(d[0]) * d[0] + double(d[1]) * d[1] + double(d[2]) * d[2]);
      moved[t.vertices[e]] = std::max(moved[t.vertices[e]], length);
      largest = std::max(largest, length);
    }
  }
  std::vector<Eigen::Vector3d> points;
  const std::vector<float>& p = node.positions();
  for (size_t v = 0; v < moved.size(); ++v)
    if (largest > 0 && moved[v] > fraction * largest) points.emplace_back(p[v * 3], p[v * 3 + 1], p[v * 3 + 2]);
  return points;
}

}  // namespace

const std::vector<std::string>& clip_view_names() {
  static const std::vector<std::string> names = {"front", "left", "right", "three-quarter", "mouth"};
  return names;
}

PinholeCamera clip_view_camera(const runtime::ClipNode& node, const std::string& view, int width, int height) {
  const std::vector<std::string>& names = clip_view_names();
  if (std::find(names.begin(), names.end(), view) == names.end())
    throw std::invalid_argument("clip view '" + view + "': expected front, left, right, three-quarter or mouth");
  const Eigen::Vector3d left = Eigen::Vector3d::UnitX(), up = Eigen::Vector3d::UnitY(), forward = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d toward_camera = forward;
  if (view == "left") toward_camera = left;
  if (view == "right") toward_camera = -left;
  if (view == "three-quarter") toward_camera = (forward + 0.8 * left).normalized();

  std::vector<Eigen::Vector3d> points;
  double margin = 0.06;
  if (view == "mouth") {
    points = moved_points(
        node, [](const std::string& n) { return starts_with(n, "jaw") || starts_with(n, "mouth"); }, 1.0 / 3.0);
    margin = 0.4;
  }
  if (points.empty()) points = moved_points(node, [](const std::string&) { return true; }, 0.0);
  if (points.empty()) {
    const std::vector<float>& p = node.positions();
    for (size_t v = 0; v < node.vertex_count(); ++v) points.emplace_back(p[v * 3], p[v * 3 + 1], p[v * 3 + 2]);
  }
  return frame_points(points, -toward_camera, up, width, height, 25.0, margin);
}

}  // namespace oris::render
