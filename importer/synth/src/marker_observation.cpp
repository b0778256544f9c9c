#include "oris/synth/marker_observation.h"

#include <algorithm>
#include <cmath>

#include "oris/importer/core/input_error.h"
#include "oris/importer/core/triangulate.h"
#include "oris/render/visibility.h"

using namespace oris::importer;

namespace oris::synth {

std::vector<SkinMarker> skin_markers(const RigDescription& desc, const Triangles& triangles, int vertex_count,
                                     const std::string& file) {
  std::map<std::array<int, 3>, int> by_vertices;  // sorted vertex triple -> triangle row
  for (int t = 0; t < triangles.rows(); ++t) {
    std::array<int, 3> key{triangles(t, 0), triangles(t, 1), triangles(t, 2)};
    std::sort(key.begin(), key.end());
    by_vertices.emplace(key, t);
  }
  std::vector<SkinMarker> out;
  for (size_t i = 0; i < desc.markers.size(); ++i) {
    const MarkerPoint& m = desc.markers[i];
    for (int k = 0; k < 3; ++k)
      if (m.vertices[static_cast<size_t>(k)] < 0 || m.vertices[static_cast<size_t>(k)] >= vertex_count)
        throw InputError(file, "markers[" + std::to_string(i) + "].vertices[" + std::to_string(k) + "]",
                         "a vertex index below " + std::to_string(vertex_count));
    SkinMarker s{m.name, m.vertices, m.weights};
    std::array<int, 3> key = m.vertices;
    std::sort(key.begin(), key.end());
    if (auto it = by_vertices.find(key); it != by_vertices.end()) {
      for (int k = 0; k < 3; ++k) {
        const int v = triangles(it->second, k);
        const size_t j = static_cast<size_t>(std::find(m.vertices.begin(), m.vertices.end(), v) - m.vertices.begin());
        s.vertices[static_cast<size_t>(k)] = v;
        s.weights[static_cast<size_t>(k)] = m.weights[j];
      }
    }
    out.push_back(std::move(s));
  }
  return out;
}

Eigen::Vector3d skin_point(const Vertices& vertices, const SkinMarker& marker) {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  for (size_t k = 0; k < 3; ++k) p += marker.weights[k] * vertices.row(marker.vertices[k]).transpose();
  return p;
}

bool marker_visible(const Vertices& vertices, const SkinMarker& marker, const render::PinholeCamera& camera,
                    const render::DepthImage& depth) {
  const Eigen::Vector3d a = vertices.row(marker.vertices[0]).transpose();
  const Eigen::Vector3d b = vertices.row(marker.vertices[1]).transpose();
  const Eigen::Vector3d c = vertices.row(marker.vertices[2]).transpose();
  const Eigen::Vector3d x = skin_point(vertices, marker);
  const Eigen::Vector3d normal = (b - a).cross(c - a).normalized();
  const Eigen::Vector3d to_camera = (render::camera_centre(camera.projection) - x).normalized();
  const double facing = normal.dot(to_camera);
  if (!(facing > 0.05)) return false;  // back-facing or seen edge-on
  // The surface's depth changes by (pixel footprint) x tan(angle) across a pixel; allow that.
  const double d = render::camera_depth(camera.projection, x);
  const Eigen::Vector2d uv = render::project(camera.projection, x);
  const double eps = 1e-3 * std::max(d, 1e-9);
  const double px = (render::project(camera.projection, x + eps * render::image_right_axis(camera.projection)) - uv).norm();
  const double footprint = px > 0.0 ? eps / px : 0.0;  // rig units per pixel at x
  const double slope = std::sqrt(std::max(0.0, 1.0 - facing * facing)) / facing;
  const double tolerance = footprint * (0.25 + 1.5 * std::min(slope, 20.0)) + 1e-6 * d;
  return render::point_visible(depth, camera, x, tolerance);
}

std::map<std::string, Eigen::Vector2d> observe_markers(const Vertices& vertices, const std::vector<SkinMarker>& markers,
                                                       const render::PinholeCamera& camera,
                                                       const render::DepthImage& depth, const MarkerNoise& noise,
                                                       SynthRandom& rng) {
  std::map<std::string, Eigen::Vector2d> out;
  for (const SkinMarker& m : markers) {
    const double nu = rng.normal(), nv = rng.normal(), lost = rng.uniform();
    if (!marker_visible(vertices, m, camera, depth)) continue;
    if (lost < noise.dropout) continue;
    const Eigen::Vector2d uv = render::project(camera.projection, skin_point(vertices, m));
    out[m.name] = uv + noise.noise_px * Eigen::Vector2d(nu, nv);
  }
  return out;
}

std::map<std::string, Eigen::Vector3d> triangulate_bundles(
    const std::vector<Camera>& cameras, const std::map<std::string, std::map<std::string, Eigen::Vector2d>>& observed) {
  std::map<std::string, std::pair<std::vector<Projection>, std::vector<Eigen::Vector2d>>> views;
  for (const Camera& c : cameras) {
    auto it = observed.find(c.name);
    if (it == observed.end()) continue;
    for (const auto& [name, pixel] : it->second) {
      views[name].first.push_back(c.projection);
      views[name].second.push_back(pixel);
    }
  }
  std::map<std::string, Eigen::Vector3d> out;
  for (const auto& [name, v] : views) {
    if (v.first.size() < 2) continue;
    const Eigen::Vector3d X = triangulate(v.first, v.second);
    if (X.allFinite()) out[name] = X;
  }
  return out;
}

}  // namespace oris::synth
