// The mesh types the renderer takes: the same Eigen types as oris::BlendshapeRig (oris::Vertices,
// oris::Triangles), so a rig's mesh is passed without copying, without oris_render depending on the
// importer's headers.
#pragma once

#include <Eigen/Core>
#include <cstdint>

namespace oris::render {

using MeshVertices = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;   // #V x 3, rig units
using MeshTriangles = Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>;     // #F x 3, vertex indices, CCW outward
using VertexColors = Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>;    // #V x 3, linear RGB in [0, 1]
using TriangleLabels = Eigen::Matrix<std::uint8_t, Eigen::Dynamic, 1>;            // #F, one label per triangle

}  // namespace oris::render
