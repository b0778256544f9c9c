// The mesh types the renderer takes: the importer's own (oris::importer::Vertices and Triangles, so a
// rig's mesh is passed without copying) and the per-vertex colours and per-triangle labels of a render.
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "oris/importer/core/mesh_types.h"

namespace oris::render {

using importer::Triangles;  // #F x 3, vertex indices, CCW outward
using importer::Vertices;   // #V x 3, rig units
using VertexColors = Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>;  // #V x 3, linear RGB in [0, 1]
using TriangleLabels = Eigen::Matrix<std::uint8_t, Eigen::Dynamic, 1>;          // #F, one label per triangle

}  // namespace oris::render
