// Visibility of 3D points against a rendered depth image (the capture's marker occlusion test).
#pragma once

#include <Eigen/Core>

#include "oris/render/camera.h"
#include "oris/render/image.h"

namespace oris::render {

// True when `point` (rig units) projects inside the image of `camera`, lies between its near and far
// depths, and is not behind the rendered surface: depth(point) <= depth(pixel) + tolerance, where
// pixel is the one containing the projection and tolerance is in rig units (allow for the surface's
// slope across half a pixel when testing points on the surface itself). `depth` must be the render of
// `camera` (for a supersampled render, LabelRender::camera).
bool point_visible(const DepthImage& depth, const PinholeCamera& camera, const Eigen::Vector3d& point,
                   double tolerance);

}  // namespace oris::render
