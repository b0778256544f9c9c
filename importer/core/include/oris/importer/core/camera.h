// Camera: a calibrated pinhole camera as the capture and cameras formats store it (spec/formats.md): a
// name, an image size in pixels and a 3x4 projection P with [u w, v w, w]^T = P [X, 1]^T for a point X
// of the file's space, pixel origin at the top-left corner of the top-left pixel, y down; optionally
// the lens (intrinsics, distortion: lens.h) and the pose [R | t] with P = K [R | t]. Plain data; the
// math is in camera_projection.h and lens.h.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>

#include "oris/importer/core/lens.h"

namespace oris::importer {

using Projection = Eigen::Matrix<double, 3, 4, Eigen::RowMajor>;  // [u w, v w, w]^T = P [X, 1]^T
using Pose = Eigen::Matrix<double, 3, 4, Eigen::RowMajor>;        // [R | t]: x_camera = R x + t

struct Camera {
  std::string name;
  int width = 0;   // pixels
  int height = 0;  // pixels
  Projection projection = Projection::Zero();
  // The lens, when the file describes it (a calibrated helmet; synthetic truth). Pixels in captures are
  // ideal (undistorted) whatever these say.
  std::optional<Intrinsics> intrinsics;
  std::optional<Distortion> distortion;  // only with intrinsics
  std::optional<Pose> pose;              // from the file's space to the camera

  // The lens for distort_pixel / undistort_pixel: the intrinsics and the distortion (zero when absent).
  // Requires intrinsics.
  Lens lens() const { return Lens{*intrinsics, distortion.value_or(Distortion{})}; }
};

}  // namespace oris::importer
