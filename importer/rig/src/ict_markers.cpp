// ICT preset: about 100 stipple-makeup marker dots, spread by farthest-point sampling over the skin the
// helmet cameras see.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>

#include <Eigen/Geometry>

#include "oris/importer/rig/ict_parts.h"
#include "oris/importer/core/input_error.h"

namespace oris::importer::ict {

namespace {

// Triangles of the face region with their centroids and unit outward normals. Rig units.
struct SkinTriangles {
  std::vector<int> rows;                 // rows of rig.triangles
  std::vector<Eigen::Vector3d> centroid;
  std::vector<Eigen::Vector3d> normal;
};

SkinTriangles skin_triangles(const BlendshapeRig& rig) {
  const Vertices& V = rig.neutral;
  const Triangles& F = rig.triangles;
  SkinTriangles out;
  Eigen::Vector3d face_centre = Eigen::Vector3d::Zero();
  for (int v = kFace.first; v <= kFace.last; ++v) face_centre += V.row(v).transpose();
  face_centre /= kFace.size();
  double outwardness = 0.0;  // > 0 when the triangles wind counter-clockwise seen from outside
  for (int t = 0; t < F.rows(); ++t) {
    if (!kFace.contains(F(t, 0)) || !kFace.contains(F(t, 1)) || !kFace.contains(F(t, 2))) continue;
    const Eigen::Vector3d a = V.row(F(t, 0)).transpose(), b = V.row(F(t, 1)).transpose(), c = V.row(F(t, 2)).transpose();
    const Eigen::Vector3d n = (b - a).cross(c - a);
    if (n.norm() == 0.0) continue;
    out.rows.push_back(t);
    out.centroid.push_back((a + b + c) / 3.0);
    out.normal.push_back(n.normalized());
    outwardness += n.dot(out.centroid.back() - face_centre);
  }
  if (outwardness < 0.0)
    for (auto& n : out.normal) n = -n;
  return out;
}

// Which skin triangles block the line of sight from a camera at `eye` (in front of the face, +Z).
// Triangles are binned by their perspective projection seen from `eye`, so the ray to a point only
// meets the triangles in that point's bin.
class Occluders {
 public:
  Occluders(const BlendshapeRig& rig, const SkinTriangles& skin, const Eigen::Vector3d& eye) : rig_(rig), skin_(skin), eye_(eye) {
    lo_ = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
    hi_ = -lo_;
    std::vector<std::array<Eigen::Vector2d, 3>> projected(skin.rows.size());
    for (size_t i = 0; i < skin.rows.size(); ++i)
      for (int k = 0; k < 3; ++k) {
        projected[i][static_cast<size_t>(k)] = project(rig.neutral.row(rig.triangles(skin.rows[i], k)).transpose());
        lo_ = lo_.cwiseMin(projected[i][static_cast<size_t>(k)]);
        hi_ = hi_.cwiseMax(projected[i][static_cast<size_t>(k)]);
      }
    cells_.assign(static_cast<size_t>(kGrid * kGrid), {});
    for (size_t i = 0; i < skin.rows.size(); ++i) {
      Eigen::Vector2d a = projected[i][0].cwiseMin(projected[i][1]).cwiseMin(projected[i][2]);
      Eigen::Vector2d b = projected[i][0].cwiseMax(projected[i][1]).cwiseMax(projected[i][2]);
      const auto [x0, y0] = cell_of(a);
      const auto [x1, y1] = cell_of(b);
      for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) cells_[static_cast<size_t>(y * kGrid + x)].push_back(static_cast<int>(i));
    }
  }

  // Whether the segment from skin triangle `own`'s point p to the camera crosses another skin triangle.
  bool blocked(const Eigen::Vector3d& p, size_t own) const {
    const auto [x, y] = cell_of(project(p));
    const Eigen::Vector3d direction = eye_ - p;
    for (int i : cells_[static_cast<size_t>(y * kGrid + x)]) {
      if (static_cast<size_t>(i) == own) continue;
      if (segment_hits(p, direction, skin_.rows[static_cast<size_t>(i)])) return true;
    }
    return false;
  }

 private:
  static constexpr int kGrid = 96;

  Eigen::Vector2d project(const Eigen::Vector3d& p) const {
    const Eigen::Vector3d d = p - eye_;
    const double depth = std::max(1e-9, -d.z());
    return {d.x() / depth, d.y() / depth};
  }
  std::pair<int, int> cell_of(const Eigen::Vector2d& q) const {
    const Eigen::Vector2d span = (hi_ - lo_).cwiseMax(1e-12);
    auto to_cell = [](double f) { return std::clamp(static_cast<int>(f * kGrid), 0, kGrid - 1); };
    return {to_cell((q.x() - lo_.x()) / span.x()), to_cell((q.y() - lo_.y()) / span.y())};
  }
  // Moller-Trumbore, for p + t * direction with t in (eps, 1).
  bool segment_hits(const Eigen::Vector3d& p, const Eigen::Vector3d& direction, int row) const {
    const Eigen::Vector3d a = rig_.neutral.row(rig_.triangles(row, 0)).transpose();
    const Eigen::Vector3d e1 = rig_.neutral.row(rig_.triangles(row, 1)).transpose() - a;
    const Eigen::Vector3d e2 = rig_.neutral.row(rig_.triangles(row, 2)).transpose() - a;
    const Eigen::Vector3d h = direction.cross(e2);
    const double det = e1.dot(h);
    if (std::abs(det) < 1e-14) return false;
    const Eigen::Vector3d s = p - a;
    const double u = s.dot(h) / det;
    if (u < 0.0 || u > 1.0) return false;
    const Eigen::Vector3d q = s.cross(e1);
    const double v = direction.dot(q) / det;
    if (v < 0.0 || u + v > 1.0) return false;
    const double t = e2.dot(q) / det;
    return t > 1e-6 && t < 1.0;
  }

  const BlendshapeRig& rig_;
  const SkinTriangles& skin_;
  Eigen::Vector3d eye_;
  Eigen::Vector2d lo_, hi_;
  std::vector<std::vector<int>> cells_;
};

}  // namespace

std::vector<MarkerPoint> sample_markers(const BlendshapeRig& rig, const FaceOpenings& openings, const MarkerRules& rules) {
  const Vertices& V = rig.neutral;
  const SkinTriangles skin = skin_triangles(rig);

  // Where the default helmet cameras are (oris/synth/helmet_cameras.h): 17 cm from the mouth, 7 cm to each
  // side, 2 cm below.
  Eigen::Vector3d mouth = Eigen::Vector3d::Zero();
  for (int v : openings.mouth) mouth += V.row(v).transpose();
  mouth /= static_cast<double>(openings.mouth.size());
  const double forward = std::sqrt(17.0 * 17.0 - 7.0 * 7.0 - 2.0 * 2.0);
  const std::array<Eigen::Vector3d, 2> eyes = {mouth + Eigen::Vector3d(7.0, -2.0, forward),
                                               mouth + Eigen::Vector3d(-7.0, -2.0, forward)};
  const std::array<Occluders, 2> occluders = {Occluders(rig, skin, eyes[0]), Occluders(rig, skin, eyes[1])};
  // A view from far in front (+Z): what it does not see is tucked away, like the inside of the nostrils
  // that a camera below the nose could still glimpse.
  const Occluders from_front(rig, skin, mouth + Eigen::Vector3d(0.0, 0.0, 1000.0));

  double front = -std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3d& p : skin.centroid) front = std::max(front, p.z());

  std::vector<size_t> candidates;
  for (size_t i = 0; i < skin.rows.size(); ++i) {
    const Eigen::Vector3d& p = skin.centroid[i];
    const Eigen::Vector3d& n = skin.normal[i];
    if (n.y() < -rules.max_down || p.z() < front - rules.max_depth) continue;
    if (distance_to_loop(V, openings.mouth, p) < rules.mouth_band) continue;
    if (distance_to_loop(V, openings.eye_L, p) < rules.eye_band) continue;
    if (distance_to_loop(V, openings.eye_R, p) < rules.eye_band) continue;
    if (distance_to_loop(V, openings.outer, p) < rules.border_band) continue;
    bool seen = false;
    for (size_t c = 0; c < eyes.size() && !seen; ++c)
      seen = n.dot((eyes[c] - p).normalized()) >= rules.min_facing && !occluders[c].blocked(p, i);
    if (seen && !from_front.blocked(p, i)) candidates.push_back(i);
  }
  if (candidates.size() < static_cast<size_t>(rules.count))
    throw InputError(kSource, "triangles",
                     "expected room for " + std::to_string(rules.count) + " markers on the visible skin, found " +
                         std::to_string(candidates.size()) + " places");

  // Farthest-point sampling from the most forward point (the nose tip).
  size_t first = 0;
  for (size_t k = 1; k < candidates.size(); ++k)
    if (skin.centroid[candidates[k]].z() > skin.centroid[candidates[first]].z()) first = k;
  std::vector<double> nearest(candidates.size(), std::numeric_limits<double>::infinity());
  std::vector<size_t> chosen;
  for (size_t pick = first; chosen.size() < static_cast<size_t>(rules.count);) {
    chosen.push_back(pick);
    const Eigen::Vector3d& q = skin.centroid[candidates[pick]];
    size_t farthest = 0;
    for (size_t k = 0; k < candidates.size(); ++k) {
      nearest[k] = std::min(nearest[k], (skin.centroid[candidates[k]] - q).norm());
      if (nearest[k] > nearest[farthest]) farthest = k;
    }
    pick = farthest;
  }

  std::vector<MarkerPoint> markers;
  for (size_t k = 0; k < chosen.size(); ++k) {
    const int row = skin.rows[candidates[chosen[k]]];
    MarkerPoint m;
    char name[32];
    std::snprintf(name, sizeof name, "m%03zu", k);
    m.name = name;
    m.vertices = {rig.triangles(row, 0), rig.triangles(row, 1), rig.triangles(row, 2)};
    m.weights = {1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0};
    markers.push_back(m);
  }
  return markers;
}

}  // namespace oris::importer::ict
