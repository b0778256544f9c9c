#include "oris/importer/solve/silhouette.h"

#include <Eigen/Geometry>
#include <Eigen/LU>

namespace oris::importer {

SilhouetteTopology silhouette_topology(const Triangles& F) {
  SilhouetteTopology t;
  t.triangles = F;
  t.edges = unique_edges(F);
  t.edge_triangles = edge_triangles(F, t.edges);
  return t;
}

bool triangle_faces(const Vertices& V, const Triangles& F, int t, const Eigen::Vector3d& C) {
  const Eigen::Vector3d a = V.row(F(t, 0)).transpose();
  const Eigen::Vector3d b = V.row(F(t, 1)).transpose();
  const Eigen::Vector3d c = V.row(F(t, 2)).transpose();
  return (C - a).dot((b - a).cross(c - a)) > 0.0;
}

std::vector<char> front_facing_triangles(const Vertices& V, const Triangles& F, const Eigen::Vector3d& C) {
  std::vector<char> front(static_cast<size_t>(F.rows()));
  for (int t = 0; t < F.rows(); ++t) front[static_cast<size_t>(t)] = triangle_faces(V, F, t, C) ? 1 : 0;
  return front;
}

bool is_silhouette_edge(const SilhouetteTopology& topology, const Vertices& V, const Eigen::Vector3d& C, int a, int b) {
  const int e = find_edge(topology.edges, a, b);
  if (e < 0) return false;
  bool any_front = false, any_back = false;
  for (int t : topology.edge_triangles.row(e)) (triangle_faces(V, topology.triangles, t, C) ? any_front : any_back) = true;
  return any_front && any_back;
}

int count_silhouette_edges(const SilhouetteTopology& topology, const Vertices& V, const Eigen::Vector3d& C,
                           std::span<const int> chain) {
  int count = 0;
  for (size_t i = 0; i + 1 < chain.size(); ++i)
    if (is_silhouette_edge(topology, V, C, chain[i], chain[i + 1])) ++count;
  return count;
}

}  // namespace oris::importer
