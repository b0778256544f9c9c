// Smooth per-vertex normals of a triangle mesh: the area-weighted mean of the adjacent faces' normals.
#pragma once

#include "oris/render/mesh_types.h"

namespace oris::render {

// #V x 3 unit normals (float, for GL). A vertex on no (or only degenerate) triangles gets (0, 0, 1).
// Throws std::invalid_argument when a triangle indexes outside the vertices.
Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor> vertex_normals(const importer::Vertices& vertices,
                                                                       const importer::Triangles& triangles);

}  // namespace oris::render
