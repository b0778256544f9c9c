// Triangulating a 3D point from its 2D observations in calibrated cameras (the tracker's "bundles").
// Pixels in, rig units out. A pure function; std::invalid_argument for fewer than 2 observations.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "oris/importer/core/camera_projection.h"
#include "oris/importer/core/camera.h"

namespace oris::importer {

// The point minimizing the squared reprojection error (pixels^2) of `pixels[i]` through `cameras[i]`
// (at least 2): linear DLT, then Gauss-Newton on the reprojection error. Rig units.
Eigen::Vector3d triangulate(const std::vector<Projection>& cameras, const std::vector<Eigen::Vector2d>& pixels);

}  // namespace oris::importer
