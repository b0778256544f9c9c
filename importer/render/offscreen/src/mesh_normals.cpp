#include "oris/render/mesh_normals.h"

#include <Eigen/Geometry>
#include <stdexcept>
#include <string>

using namespace oris::importer;

namespace oris::render {

Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor> vertex_normals(const Vertices& vertices,
                                                                       const Triangles& triangles) {
  const Eigen::Index vertex_count = vertices.rows();
  Vertices sum = Vertices::Zero(vertex_count, 3);
  for (Eigen::Index f = 0; f < triangles.rows(); ++f) {
    const int a = triangles(f, 0), b = triangles(f, 1), c = triangles(f, 2);
    if (a < 0 || b < 0 || c < 0 || a >= vertex_count || b >= vertex_count || c >= vertex_count)
      throw std::invalid_argument("vertex_normals: triangle " + std::to_string(f) + " indexes outside the " +
                                  std::to_string(vertex_count) + " vertices");
    // The cross product's length is twice the area: the sum is area-weighted.
    const Eigen::RowVector3d n = (vertices.row(b) - vertices.row(a)).cross(vertices.row(c) - vertices.row(a));
    sum.row(a) += n;
    sum.row(b) += n;
    sum.row(c) += n;
  }
  Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor> normals(vertex_count, 3);
  for (Eigen::Index v = 0; v < vertex_count; ++v) {
    const double length = sum.row(v).norm();
    if (length > 0.0)
      normals.row(v) = (sum.row(v) / length).cast<float>();
    else
      normals.row(v) << 0.0f, 0.0f, 1.0f;
  }
  return normals;
}

}  // namespace oris::render
