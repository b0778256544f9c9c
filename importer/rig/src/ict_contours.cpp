// ICT preset: the face region's openings and the edge loops around them (lip and lid candidates).
#include <algorithm>
#include <cmath>
#include <limits>

#include "oris/importer/rig/ict_parts.h"
#include "oris/importer/core/input_error.h"

namespace oris::importer::ict {

namespace {

Eigen::Vector3d centroid_of(const Vertices& V, const std::vector<int>& loop) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (int v : loop) c += V.row(v).transpose();
  return c / static_cast<double>(std::max<size_t>(1, loop.size()));
}

double mean_edge_length(const Vertices& V, const std::vector<int>& cycle) {
  double sum = 0.0;
  for (size_t i = 0; i < cycle.size(); ++i) sum += (V.row(cycle[i]) - V.row(cycle[(i + 1) % cycle.size()])).norm();
  return sum / static_cast<double>(std::max<size_t>(1, cycle.size()));
}

// The loop traced as the boundary of {vertices at distance <= k} when ring k is not a simple cycle:
// the boundary loop of that induced sub-mesh holding the most distance-k vertices.
std::vector<int> ring_as_boundary(const Triangles& F, const std::vector<int>& distance, int k) {
  std::vector<char> within(distance.size(), 0);
  for (size_t v = 0; v < distance.size(); ++v) within[v] = distance[v] >= 0 && distance[v] <= k;
  std::vector<int> best;
  size_t best_count = 0;
  for (auto& loop : boundary_loops_of_subset(F, within)) {
    const size_t count = static_cast<size_t>(
        std::count_if(loop.begin(), loop.end(), [&](int v) { return distance[static_cast<size_t>(v)] == k; }));
    const bool touches_opening = std::any_of(loop.begin(), loop.end(), [&](int v) { return distance[static_cast<size_t>(v)] == 0; });
    if (!touches_opening && count > best_count) {
      best_count = count;
      best = std::move(loop);
    }
  }
  return best;
}

}  // namespace

std::vector<char> range_mask(int vertex_count, VertexRange range) {
  std::vector<char> mask(static_cast<size_t>(vertex_count), 0);
  for (int v = std::max(0, range.first); v <= std::min(range.last, vertex_count - 1); ++v) mask[static_cast<size_t>(v)] = 1;
  return mask;
}

double distance_to_loop(const Vertices& V, const std::vector<int>& loop, const Eigen::Vector3d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < loop.size(); ++i) {
    const Eigen::Vector3d a = V.row(loop[i]).transpose(), b = V.row(loop[(i + 1) % loop.size()]).transpose();
    const Eigen::Vector3d ab = b - a;
    const double length2 = ab.squaredNorm();
    const double t = length2 > 0.0 ? std::clamp((p - a).dot(ab) / length2, 0.0, 1.0) : 0.0;
    best = std::min(best, (a + t * ab - p).norm());
  }
  return best;
}

FaceOpenings find_face_openings(const BlendshapeRig& rig) {
  const Vertices& V = rig.neutral;
  std::vector<std::vector<int>> loops =
      boundary_loops_of_subset(rig.triangles, range_mask(rig.vertex_count(), kFace));  // longest first
  if (loops.size() != 4)
    throw InputError(kSource, "triangles",
                     "expected the ICT-FaceKit face region (vertices 0..9408) to have 4 boundary loops (outer border, "
                     "mouth, two eyes), found " + std::to_string(loops.size()));
  FaceOpenings out;
  out.outer = loops[0];
  // Of the three openings the mouth is the lowest; the eyes are the other two, L at +X.
  std::sort(loops.begin() + 1, loops.end(),
            [&](const auto& a, const auto& b) { return centroid_of(V, a).y() < centroid_of(V, b).y(); });
  out.mouth = loops[1];
  const bool first_is_left = centroid_of(V, loops[2]).x() > centroid_of(V, loops[3]).x();
  out.eye_L = first_is_left ? loops[2] : loops[3];
  out.eye_R = first_is_left ? loops[3] : loops[2];
  const Eigen::Vector3d mouth = centroid_of(V, out.mouth), eye_L = centroid_of(V, out.eye_L),
                        eye_R = centroid_of(V, out.eye_R);
  if (out.mouth.size() < 8 || out.eye_L.size() < 6 || out.eye_R.size() < 6 || !(eye_L.x() > 0.0) ||
      !(eye_R.x() < 0.0) || !(eye_L.y() > mouth.y()) || !(eye_R.y() > mouth.y()))
    throw InputError(kSource, "triangles",
                     "expected ICT-FaceKit's face openings: a mouth below two eyes at +X and -X (+Y up)");
  return out;
}

std::vector<EdgeRing> rings_around_opening(const BlendshapeRig& rig, const CompressedRows& adjacency,
                                           const std::vector<int>& opening, const std::vector<char>& face,
                                           const std::vector<char>& socket, int inward, int outward,
                                           const std::string& what) {
  std::vector<EdgeRing> out{{0, opening}};
  // Outward on the face; inward on the socket (the opening is where the two meet).
  std::vector<char> socket_side = socket;
  for (int v : opening) socket_side[static_cast<size_t>(v)] = 1;
  const std::vector<int> face_distance = graph_distance(adjacency, opening, face);
  const std::vector<int> socket_distance = graph_distance(adjacency, opening, socket_side);
  auto trace = [&](const std::vector<int>& distance, int k) {
    std::vector<int> ring;
    for (size_t v = 0; v < distance.size(); ++v)
      if (distance[v] == k) ring.push_back(static_cast<int>(v));
    std::vector<int> cycle = order_ring_into_cycle(adjacency, ring);
    if (cycle.empty()) cycle = ring_as_boundary(rig.triangles, distance, k);
    if (cycle.size() < 3)
      throw InputError(kSource, "triangles",
                       "expected an edge loop " + std::to_string(k) + " rings from the " + what +
                           " opening (ICT-FaceKit topology)");
    return cycle;
  };
  for (int k = 1; k <= std::max(inward, outward); ++k) {
    if (k <= inward) out.push_back({-k, trace(socket_distance, k)});
    if (k <= outward) out.push_back({k, trace(face_distance, k)});
  }
  return out;
}

SplitLoop split_at_corners(const Vertices& V, const std::vector<int>& cycle, const SplitLoop* previous) {
  const size_t n = cycle.size();
  size_t lo = 0, hi = 0;
  for (size_t i = 1; i < n; ++i) {
    if (V(cycle[i], 0) < V(cycle[lo], 0)) lo = i;
    if (V(cycle[i], 0) > V(cycle[hi], 0)) hi = i;
  }
  if (previous) {
    // Keep the corners of neighbouring rings together: an extreme-x vertex far from the previous ring's
    // corner (a flat or bent corner region) gives way to the vertex nearest that corner.
    const double near = 3.0 * mean_edge_length(V, cycle);
    auto nearest_to = [&](int corner, size_t fallback) {
      if ((V.row(cycle[fallback]) - V.row(corner)).norm() <= near) return fallback;
      size_t best = 0;
      for (size_t i = 1; i < n; ++i)
        if ((V.row(cycle[i]) - V.row(corner)).squaredNorm() < (V.row(cycle[best]) - V.row(corner)).squaredNorm()) best = i;
      return best;
    };
    lo = nearest_to(previous->corner_minus_x, lo);
    hi = nearest_to(previous->corner_plus_x, hi);
  }
  SplitLoop out;
  out.corner_minus_x = cycle[lo];
  out.corner_plus_x = cycle[hi];
  if (lo == hi) return out;  // degenerate: the caller rejects empty chains
  std::vector<int> forward, backward;
  for (size_t i = lo;; i = (i + 1) % n) {
    forward.push_back(cycle[i]);
    if (i == hi) break;
  }
  for (size_t i = lo;; i = (i + n - 1) % n) {
    backward.push_back(cycle[i]);
    if (i == hi) break;
  }
  auto mean_y = [&](const std::vector<int>& chain) {
    double sum = 0.0;
    for (int v : chain) sum += V(v, 1);
    return sum / static_cast<double>(chain.size());
  };
  const bool forward_is_upper = mean_y(forward) > mean_y(backward);
  out.upper = forward_is_upper ? forward : backward;
  out.lower = forward_is_upper ? backward : forward;
  return out;
}

int middle_index(const Vertices& V, const std::vector<int>& chain, double x_middle) {
  int best = 0;
  for (size_t i = 1; i < chain.size(); ++i)
    if (std::abs(V(chain[i], 0) - x_middle) < std::abs(V(chain[static_cast<size_t>(best)], 0) - x_middle))
      best = static_cast<int>(i);
  return best;
}

}  // namespace oris::importer::ict
