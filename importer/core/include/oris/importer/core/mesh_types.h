// The importer's mesh types: vertex positions and triangles as row-major Eigen matrices, what the rig,
// the solver and the renderer share (a rig's mesh is passed to the renderer without copying).
#pragma once

#include <Eigen/Core>

namespace oris::importer {

using Vertices = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;   // #V x 3, rig units
using Triangles = Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>;     // #F x 3, vertex indices, CCW outward

}  // namespace oris::importer
