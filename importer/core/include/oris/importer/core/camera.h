// Camera: a calibrated pinhole camera as the capture format stores it (spec/formats.md): a name, an image
// size in pixels and a 3x4 projection P with [u w, v w, w]^T = P [X, 1]^T for a rig-space point X,
// pixel origin at the top-left corner of the top-left pixel, y down. Plain data; the math is in
// camera_projection.h.
#pragma once

#include <Eigen/Core>
#include <string>

namespace oris::importer {

using Projection = Eigen::Matrix<double, 3, 4, Eigen::RowMajor>;  // [u w, v w, w]^T = P [X, 1]^T

struct Camera {
  std::string name;
  int width = 0;   // pixels
  int height = 0;  // pixels
  Projection projection = Projection::Zero();
};

}  // namespace oris::importer
