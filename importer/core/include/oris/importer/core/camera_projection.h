// The pinhole camera of a capture (spec/formats.md): a rig-space point X maps to pixels by
// [u w, v w, w]^T = P [X, 1]^T with P the camera's 3x4 projection. The one implementation of this math:
// the solver, the triangulation and the renderer (oris_render) all call these. Rig units, pixels.
// Pure functions; no errors (the caller keeps w != 0).
#pragma once

#include <Eigen/Core>

#include "oris/importer/core/camera.h"

namespace oris::importer {

// Pixel position (u, v) of rig-space point X through P. w must be != 0 (in front: w > 0).
Eigen::Vector2d project(const Projection& P, const Eigen::Vector3d& X);

// The camera centre of P (its null vector: C = -M^-1 p4 for P = [M | p4]), rig units.
Eigen::Vector3d camera_centre(const Projection& P);

// The pose [R | t] and the upper-triangular K (positive diagonal, K(2, 2) = 1) with P = s K [R | t],
// s > 0, det R = +1: the RQ decomposition of P's left 3x3. `intrinsics_matrix` receives K when given.
Pose decompose_projection(const Projection& P, Eigen::Matrix3d* intrinsics_matrix = nullptr);

// K [R | t]: the projection of a camera with intrinsics K and pose [R | t].
Projection compose_projection(const Intrinsics& k, const Pose& pose);

}  // namespace oris::importer
