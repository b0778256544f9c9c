#include "oris/importer/core/lens.h"

#include <Eigen/LU>
#include <cmath>

namespace oris::importer {

namespace {

constexpr int kMaxNewtonSteps = 50;
constexpr double kNewtonTolerance = 1e-14;  // normalized units: 1e-11 px at f = 1000 px

// distort_normalized and its 2x2 Jacobian at `p`.
Eigen::Vector2d distort_with_jacobian(const Distortion& d, const Eigen::Vector2d& p, Eigen::Matrix2d& jacobian) {
  const double k1 = d.k[0], k2 = d.k[1], p1 = d.k[2], p2 = d.k[3], k3 = d.k[4];
  const double x = p.x(), y = p.y();
  const double r2 = x * x + y * y;
  const double radial = 1.0 + r2 * (k1 + r2 * (k2 + r2 * k3));
  const double dradial_dr2 = k1 + r2 * (2.0 * k2 + 3.0 * r2 * k3);
  jacobian(0, 0) = radial + 2.0 * x * x * dradial_dr2 + 2.0 * p1 * y + 6.0 * p2 * x;
  jacobian(0, 1) = 2.0 * x * y * dradial_dr2 + 2.0 * p1 * x + 2.0 * p2 * y;
  jacobian(1, 0) = jacobian(0, 1);
  jacobian(1, 1) = radial + 2.0 * y * y * dradial_dr2 + 6.0 * p1 * y + 2.0 * p2 * x;
  return {x * radial + 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x),
          y * radial + p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y};
}

// Pixels to normalized coordinates of the ideal pinhole, and back.
Eigen::Vector2d to_normalized(const Intrinsics& k, const Eigen::Vector2d& px) {
  return {(px.x() - k.cx) / k.fx, (px.y() - k.cy) / k.fy};
}
Eigen::Vector2d to_pixel(const Intrinsics& k, const Eigen::Vector2d& n) {
  return {k.cx + k.fx * n.x(), k.cy + k.fy * n.y()};
}

}  // namespace

Eigen::Matrix3d Intrinsics::matrix() const {
  Eigen::Matrix3d k;
  k << fx, 0.0, cx, 0.0, fy, cy, 0.0, 0.0, 1.0;
  return k;
}

Eigen::Vector2d distort_normalized(const Distortion& d, const Eigen::Vector2d& ideal) {
  Eigen::Matrix2d unused;
  return distort_with_jacobian(d, ideal, unused);
}

std::optional<Eigen::Vector2d> undistort_normalized(const Distortion& d, const Eigen::Vector2d& distorted) {
  if (!distorted.allFinite()) return std::nullopt;
  if (d.is_zero()) return distorted;
  Eigen::Vector2d p = distorted;
  Eigen::Matrix2d jacobian;
  for (int step = 0;; ++step) {
    const Eigen::Vector2d residual = distort_with_jacobian(d, p, jacobian) - distorted;
    if (!(jacobian.determinant() > 0.0) || !residual.allFinite()) return std::nullopt;
    if (residual.norm() <= kNewtonTolerance) return p;
    if (step == kMaxNewtonSteps) return std::nullopt;
    p -= jacobian.inverse() * residual;
  }
}

Eigen::Vector2d distort_pixel(const Lens& lens, const Eigen::Vector2d& ideal_px) {
  return to_pixel(lens.intrinsics, distort_normalized(lens.distortion, to_normalized(lens.intrinsics, ideal_px)));
}

std::optional<Eigen::Vector2d> undistort_pixel(const Lens& lens, const Eigen::Vector2d& distorted_px) {
  const std::optional<Eigen::Vector2d> ideal =
      undistort_normalized(lens.distortion, to_normalized(lens.intrinsics, distorted_px));
  if (!ideal) return std::nullopt;
  return to_pixel(lens.intrinsics, *ideal);
}

}  // namespace oris::importer
