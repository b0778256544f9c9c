// The procedural face's rig description (`oris rig annotate --preset procedural`): everything is read
// off the construction (procedural_face_layout.h), so it is exact.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <set>

#include <Eigen/Geometry>

#include "oris/importer/core/input_error.h"
#include "oris/importer/rig/procedural_face.h"
#include "oris/importer/rig/procedural_face_layout.h"

namespace oris::importer {

namespace {

using procedural::FaceLayout;
using procedural::Part;
using procedural::VertexInfo;

constexpr double kPi = std::numbers::pi;
constexpr int kMarkerCount = 100;
constexpr const char* kSource = "rig (--preset procedural)";

// The procedural face's rig, or InputError.
void check_is_procedural(const BlendshapeRig& rig, const FaceLayout& f) {
  if (rig.vertex_count() != f.vertex_count())
    throw InputError(kSource, "neutral",
                     "expected the procedural face's " + std::to_string(f.vertex_count()) +
                         " vertices (written by `oris rig procedural`), got " + std::to_string(rig.vertex_count()));
  // The file stores float32 positions: allow their rounding, nothing more.
  for (int v = 0; v < f.vertex_count(); ++v) {
    const double err = (rig.neutral.row(v) - f.neutral.row(v)).cwiseAbs().maxCoeff();
    if (!(err <= 1e-4))
      throw InputError(kSource, "neutral[" + std::to_string(v) + "]",
                       "expected the procedural face's neutral position (the rig is not the one `oris rig procedural` writes)");
  }
}

ContourCandidate chain_candidate(std::vector<int> chain) {
  ContourCandidate c;
  const int edges = static_cast<int>(chain.size()) - 1;
  c.middle = edges % 2 == 0 ? edges / 2 : -1;
  c.vertices = std::move(chain);
  return c;
}

// The deformable face: the front of the head grid, the mouth and the eye rings.
std::vector<char> face_region(const FaceLayout& f) {
  std::vector<char> in(static_cast<size_t>(f.vertex_count()), 0);
  for (int v = 0; v < f.skin_count; ++v) {
    const VertexInfo& vi = f.info[static_cast<size_t>(v)];
    if (vi.part == Part::kMouth || vi.part == Part::kMouthCap || vi.part == Part::kEye) {
      in[static_cast<size_t>(v)] = 1;
    } else if (vi.column >= 0) {
      const double u = f.column_angle[static_cast<size_t>(vi.column)], lat = f.row_angle[static_cast<size_t>(vi.row)];
      in[static_cast<size_t>(v)] = std::abs(u) <= 115.0 * kPi / 180 && lat >= -78.0 * kPi / 180 && lat <= 66.0 * kPi / 180;
    }
  }
  return in;
}

// The barycentric weights of p on triangle (a, b, c), p projected onto its plane.
Eigen::Vector3d barycentric(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d e1 = b - a, e2 = c - a, q = p - a;
  const double d11 = e1.dot(e1), d12 = e1.dot(e2), d22 = e2.dot(e2), q1 = q.dot(e1), q2 = q.dot(e2);
  const double det = d11 * d22 - d12 * d12;
  const double wb = (d22 * q1 - d12 * q2) / det, wc = (d11 * q2 - d12 * q1) / det;
  return {1.0 - wb - wc, wb, wc};
}

// A marker at point p on one of the triangles around the vertices `near`, or none when p lies on none.
bool marker_at(const FaceLayout& f, const std::vector<std::vector<int>>& vertex_triangles, const std::vector<int>& near,
               const Eigen::Vector3d& p, MarkerPoint& m) {
  double best = -1e30;
  std::vector<int> around;
  for (int v : near) around.insert(around.end(), vertex_triangles[static_cast<size_t>(v)].begin(), vertex_triangles[static_cast<size_t>(v)].end());
  for (int t : around) {
    const int a = f.triangles(t, 0), b = f.triangles(t, 1), c = f.triangles(t, 2);
    const Eigen::Vector3d w = barycentric(p, f.neutral.row(a).transpose(), f.neutral.row(b).transpose(), f.neutral.row(c).transpose());
    if (w.minCoeff() > best) {
      best = w.minCoeff();
      m.vertices = {a, b, c};
      const Eigen::Vector3d clamped = w.cwiseMax(0.0) / w.cwiseMax(0.0).sum();
      m.weights = {clamped[0], clamped[1], 1.0 - clamped[0] - clamped[1]};
    }
  }
  return best > -1e-6;
}

// About 100 painted dots spread evenly (farthest-point order) over the front of the face, mirror
// symmetric, away from the red of the lips, the lids and the inside of the mouth.
std::vector<MarkerPoint> place_markers(const FaceLayout& f) {
  std::vector<Eigen::Vector3d> keep_away;  // vermilion border and the outer lid rings
  for (int v : f.mouth.rings[procedural::kMouthVermilion0]) keep_away.push_back(f.neutral.row(v).transpose());
  for (const auto& eye : f.eyes)
    for (int v : eye.rings[procedural::kEyeLid0]) keep_away.push_back(f.neutral.row(v).transpose());

  // Each vertex's mirror image (-x, y, z): the construction is symmetric.
  std::map<std::array<long, 3>, int> by_position;
  auto key = [](double x, double y, double z) {
    return std::array<long, 3>{std::lround(x * 1e5), std::lround(y * 1e5), std::lround(z * 1e5)};
  };
  for (int v = 0; v < f.skin_count; ++v) by_position[key(f.neutral(v, 0), f.neutral(v, 1), f.neutral(v, 2))] = v;
  std::vector<std::vector<int>> vertex_triangles(static_cast<size_t>(f.vertex_count()));
  for (int t = 0; t < f.skin_triangle_count; ++t)
    for (int k = 0; k < 3; ++k) vertex_triangles[static_cast<size_t>(f.triangles(t, k))].push_back(t);

  auto on_open_skin = [&](int v) {
    const VertexInfo& vi = f.info[static_cast<size_t>(v)];
    if (vi.part == Part::kHead) return v != f.pole_bottom && v != f.pole_top;
    if (vi.part == Part::kMouth) return vi.ring < procedural::kMouthVermilion0;
    if (vi.part == Part::kEye) return vi.ring < procedural::kEyeLid0;
    return false;
  };
  // Candidates: triangle centroids on the actor's left half (x >= 0), facing the helmet cameras.
  std::vector<int> candidates;
  std::vector<Eigen::Vector3d> centroids;
  for (int t = 0; t < f.skin_triangle_count; ++t) {
    const int a = f.triangles(t, 0), b = f.triangles(t, 1), c = f.triangles(t, 2);
    if (!on_open_skin(a) || !on_open_skin(b) || !on_open_skin(c)) continue;
    const Eigen::Vector3d pa = f.neutral.row(a).transpose(), pb = f.neutral.row(b).transpose(), pc = f.neutral.row(c).transpose();
    const Eigen::Vector3d centroid = (pa + pb + pc) / 3.0;
    const Eigen::Vector3d normal = (pb - pa).cross(pc - pa).normalized();
    if (centroid.x() < 0.0 || centroid.x() > 6.0 || centroid.y() < -11.0 || centroid.y() > 5.5 || normal.z() < 0.35) continue;
    double nearest = 1e30;
    for (const Eigen::Vector3d& q : keep_away) nearest = std::min(nearest, (q - centroid).norm());
    if (nearest < 0.4) continue;
    candidates.push_back(t);
    centroids.push_back(centroid);
  }
  // Farthest-point sampling from the frontmost candidate; each pick off the middle gets its mirror.
  std::vector<double> distance(candidates.size(), 1e30);
  size_t next = 0;
  for (size_t i = 1; i < centroids.size(); ++i)
    if (centroids[i].z() > centroids[next].z()) next = i;
  std::vector<MarkerPoint> markers;
  auto add = [&](MarkerPoint m) {
    char name[16];
    std::snprintf(name, sizeof name, "m%03d", static_cast<int>(markers.size()));
    m.name = name;
    markers.push_back(std::move(m));
  };
  while (static_cast<int>(markers.size()) < kMarkerCount && !candidates.empty()) {
    const int t = candidates[next];
    const Eigen::Vector3d p = centroids[next];
    MarkerPoint m;
    m.vertices = {f.triangles(t, 0), f.triangles(t, 1), f.triangles(t, 2)};
    m.weights = {1.0 / 3.0, 1.0 / 3.0, 1.0 - 2.0 / 3.0};
    add(m);
    const Eigen::Vector3d mirrored(-p.x(), p.y(), p.z());
    if (p.x() > 0.3) {
      std::vector<int> images;
      for (int v : m.vertices) {
        const auto it = by_position.find(key(-f.neutral(v, 0), f.neutral(v, 1), f.neutral(v, 2)));
        if (it != by_position.end()) images.push_back(it->second);
      }
      MarkerPoint image;
      if (marker_at(f, vertex_triangles, images, mirrored, image)) add(image);
    }
    for (size_t i = 0; i < centroids.size(); ++i)
      distance[i] = std::min({distance[i], (centroids[i] - p).norm(), (centroids[i] - mirrored).norm()});
    next = static_cast<size_t>(std::max_element(distance.begin(), distance.end()) - distance.begin());
  }
  return markers;
}

}  // namespace

RigDescription annotate_procedural(const BlendshapeRig& rig) {
  const FaceLayout f = procedural::build_face_layout();
  check_is_procedural(rig, f);

  RigDescription desc;
  desc.unit_m = 0.01;
  desc.default_bounds = {0.0, 1.0};

  // Lips: the lip edge loop and the rings beside it, out onto the lips and in toward the cavity.
  Contour lip_upper, lip_lower;
  for (int ring = procedural::kMouthVermilion2; ring <= procedural::kMouthInner2; ++ring) {
    lip_upper.candidates.push_back(chain_candidate(f.mouth.upper_chain(ring)));
    lip_lower.candidates.push_back(chain_candidate(f.mouth.lower_chain(ring)));
  }
  desc.contours["lip_upper"] = std::move(lip_upper);
  desc.contours["lip_lower"] = std::move(lip_lower);

  // Lids: the eye opening's border, the margin and the two lid rings above (below) it.
  for (int e = 0; e < 2; ++e) {
    const std::string side = e == 0 ? "R" : "L";
    Contour upper, lower;
    upper.eye = lower.eye = side;
    for (int ring = procedural::kEyeMarginInner; ring >= procedural::kEyeLid1; --ring) {
      upper.candidates.push_back(chain_candidate(f.eyes[static_cast<size_t>(e)].upper_chain(ring)));
      lower.candidates.push_back(chain_candidate(f.eyes[static_cast<size_t>(e)].lower_chain(ring)));
    }
    desc.contours["lid_upper_" + side] = std::move(upper);
    desc.contours["lid_lower_" + side] = std::move(lower);
    // The eyeball is a sphere: its front is the cornea.
    desc.eyes[side] = Cornea{f.eye_center[static_cast<size_t>(e)], f.dims.eyeball_radius};
  }

  desc.markers = place_markers(f);

  // The deformable face, its border with the rest of the head, and the report regions.
  const std::vector<char> face = face_region(f);
  std::vector<int> corrective, mouth, eyes;
  std::set<int> fixed;
  for (int t = 0; t < f.skin_triangle_count; ++t) {
    for (int k = 0; k < 3; ++k) {
      const int a = f.triangles(t, k), b = f.triangles(t, (k + 1) % 3);
      if (face[static_cast<size_t>(a)] && !face[static_cast<size_t>(b)]) fixed.insert(a);
      if (face[static_cast<size_t>(b)] && !face[static_cast<size_t>(a)]) fixed.insert(b);
    }
  }
  for (int v = 0; v < f.skin_count; ++v) {
    const VertexInfo& vi = f.info[static_cast<size_t>(v)];
    if (face[static_cast<size_t>(v)]) corrective.push_back(v);
    if ((vi.part == Part::kMouth && vi.ring > procedural::kMouthBorder) || vi.part == Part::kMouthCap) mouth.push_back(v);
    if (vi.part == Part::kEye && vi.ring > procedural::kEyeBorder) eyes.push_back(v);
  }
  desc.fixed_vertices.assign(fixed.begin(), fixed.end());
  desc.regions["face"] = corrective;
  desc.regions["mouth"] = std::move(mouth);
  desc.regions["eyes"] = std::move(eyes);
  desc.corrective_vertices = std::move(corrective);
  return desc;
}

}  // namespace oris::importer
