#include "oris/importer/solve/cotangent_laplacian.h"

#include <Eigen/Geometry>
#include <numeric>
#include <string>

#include "oris/importer/core/input_error.h"

namespace oris::importer {

namespace {

// Adds triangle (a, b, c)'s cotangent weights (local indices) to `entries`.
void add_triangle(const Eigen::Vector3d (&p)[3], const int (&local)[3], std::vector<Eigen::Triplet<double>>& entries) {
  const double scale = (p[1] - p[0]).squaredNorm() + (p[2] - p[1]).squaredNorm() + (p[0] - p[2]).squaredNorm();
  const double twice_area = (p[1] - p[0]).cross(p[2] - p[0]).norm();
  if (!(twice_area > 1e-12 * scale)) return;  // degenerate (or NaN): no contribution
  for (int k = 0; k < 3; ++k) {
    // The angle at corner k is opposite edge (i, j).
    const int i = (k + 1) % 3, j = (k + 2) % 3;
    const Eigen::Vector3d u = p[i] - p[k], v = p[j] - p[k];
    const double half_cot = 0.5 * u.dot(v) / twice_area;  // cot = cos / sin = u.v / |u x v|
    const int a = local[i], b = local[j];
    entries.emplace_back(a, b, half_cot);
    entries.emplace_back(b, a, half_cot);
    entries.emplace_back(a, a, -half_cot);
    entries.emplace_back(b, b, -half_cot);
  }
}

}  // namespace

Eigen::SparseMatrix<double> cotangent_laplacian(const Vertices& positions, const Triangles& triangles) {
  std::vector<int> all(static_cast<size_t>(positions.rows()));
  std::iota(all.begin(), all.end(), 0);
  return cotangent_laplacian(positions, triangles, all);
}

Eigen::SparseMatrix<double> cotangent_laplacian(const Vertices& positions, const Triangles& triangles,
                                                const std::vector<int>& vertices) {
  const int vertex_count = static_cast<int>(positions.rows());
  std::vector<int> local(static_cast<size_t>(vertex_count), -1);  // mesh vertex -> row, -1 outside
  for (size_t i = 0; i < vertices.size(); ++i) {
    const int v = vertices[i];
    const std::string path = "vertices[" + std::to_string(i) + "]";
    if (v < 0 || v >= vertex_count)
      throw InputError("cotangent_laplacian", path, "expected a vertex index in [0, " + std::to_string(vertex_count) + ")");
    if (local[static_cast<size_t>(v)] >= 0)
      throw InputError("cotangent_laplacian", path, "expected distinct vertices, " + std::to_string(v) + " is repeated");
    local[static_cast<size_t>(v)] = static_cast<int>(i);
  }
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(static_cast<size_t>(triangles.rows()) * 12);
  for (Eigen::Index t = 0; t < triangles.rows(); ++t) {
    Eigen::Vector3d p[3];
    int l[3];
    bool inside = true;
    for (int k = 0; k < 3; ++k) {
      const int v = triangles(t, k);
      if (v < 0 || v >= vertex_count)
        throw InputError("cotangent_laplacian", "triangles[" + std::to_string(t) + "]",
                         "expected vertex indices in [0, " + std::to_string(vertex_count) + ")");
      l[k] = local[static_cast<size_t>(v)];
      inside = inside && l[k] >= 0;
      p[k] = positions.row(v).transpose();
    }
    if (inside) add_triangle(p, l, entries);
  }
  const auto n = static_cast<Eigen::Index>(vertices.size());
  Eigen::SparseMatrix<double> laplacian(n, n);
  laplacian.setFromTriplets(entries.begin(), entries.end());
  laplacian.makeCompressed();
  return laplacian;
}

}  // namespace oris::importer
