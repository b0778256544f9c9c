// Lens: a camera's intrinsics and Brown-Conrady distortion (spec/formats.md, "Cameras"), and the one
// distort/undistort implementation that synth, calibration and tracking use (tested against OpenCV's).
// Normalized coordinates are (x, y) = ((u - cx) / fx, (v - cy) / fy) of the ideal pinhole; footage pixels
// are distorted, capture pixels ideal. Units: pixels. Pure functions, safe from any thread; undistortion
// returns nullopt where the lens model does not invert (far outside the image of a strong lens).
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>

namespace oris::importer {

struct Intrinsics {
  double fx = 0, fy = 0;  // focal lengths, pixels
  double cx = 0, cy = 0;  // principal point, pixels (pixel (i, j) is centred at (i + 0.5, j + 0.5))

  Eigen::Matrix3d matrix() const;  // K = [fx 0 cx; 0 fy cy; 0 0 1]
};

// OpenCV's five parameters [k1, k2, p1, p2, k3]: radial k1 r^2 + k2 r^4 + k3 r^6, tangential p1, p2.
struct Distortion {
  std::array<double, 5> k{};

  bool is_zero() const { return k[0] == 0 && k[1] == 0 && k[2] == 0 && k[3] == 0 && k[4] == 0; }
};

struct Lens {
  Intrinsics intrinsics;
  Distortion distortion;
};

// The distorted normalized position of the ideal normalized position `ideal` (formats.md's formula).
Eigen::Vector2d distort_normalized(const Distortion& d, const Eigen::Vector2d& ideal);

// The ideal normalized position whose distortion is `distorted`, by Newton's method to 1e-14; nullopt
// where it does not converge or the lens folds over (the Jacobian's determinant is not positive).
std::optional<Eigen::Vector2d> undistort_normalized(const Distortion& d, const Eigen::Vector2d& distorted);

// The same in pixels: where an ideal pinhole pixel lands on the sensor, and back.
Eigen::Vector2d distort_pixel(const Lens& lens, const Eigen::Vector2d& ideal_px);
std::optional<Eigen::Vector2d> undistort_pixel(const Lens& lens, const Eigen::Vector2d& distorted_px);

}  // namespace oris::importer
