#include "oris/render/camera.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

using namespace oris::importer;

namespace oris::render {

namespace {

constexpr double kPi = 3.14159265358979323846;

// P scaled so that its third row is (r_3, t_3) with r_3 the unit optical axis: the third coordinate
// w is then the camera depth.
Projection normalized(const Projection& p) {
  const Eigen::Matrix3d m = p.leftCols<3>();
  const double norm = m.row(2).norm();
  if (!(norm > 0.0) || !std::isfinite(norm)) throw std::invalid_argument("camera projection: expected a finite P with a non-zero third row");
  const double sign = m.determinant() < 0.0 ? -1.0 : 1.0;
  return p * (sign / norm);
}

}  // namespace

Intrinsics intrinsics_from_fov(int width, int height, double fov_y_degrees) {
  if (width <= 0 || height <= 0 || !(fov_y_degrees > 0.0 && fov_y_degrees < 180.0))
    throw std::invalid_argument("intrinsics_from_fov: expected a positive size and a field of view in (0, 180) degrees");
  Intrinsics k;
  k.fy = 0.5 * height / std::tan(0.5 * fov_y_degrees * kPi / 180.0);
  k.fx = k.fy;
  k.cx = 0.5 * width;
  k.cy = 0.5 * height;
  return k;
}

Eigen::Matrix3d look_at_rotation(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, const Eigen::Vector3d& up) {
  const Eigen::Vector3d forward = (target - eye).normalized();
  Eigen::Vector3d right = forward.cross(up);
  if (!(right.norm() > 1e-12 * up.norm()) || !forward.allFinite())
    throw std::invalid_argument("look_at_rotation: expected eye != target and `up` not parallel to the view direction");
  right.normalize();
  const Eigen::Vector3d down = forward.cross(right);
  Eigen::Matrix3d r;
  r.row(0) = right.transpose();
  r.row(1) = down.transpose();
  r.row(2) = forward.transpose();
  return r;
}

Projection make_projection(const Intrinsics& k, const Eigen::Matrix3d& world_to_camera, const Eigen::Vector3d& centre) {
  importer::Pose pose;
  pose.leftCols<3>() = world_to_camera;
  pose.col(3) = -world_to_camera * centre;
  return importer::compose_projection(k, pose);
}

PinholeCamera make_look_at_camera(const Intrinsics& k, int width, int height, const Eigen::Vector3d& eye,
                                  const Eigen::Vector3d& target, const Eigen::Vector3d& up, double near_depth,
                                  double far_depth) {
  PinholeCamera c;
  c.projection = make_projection(k, look_at_rotation(eye, target, up), eye);
  c.width = width;
  c.height = height;
  c.near_depth = near_depth;
  c.far_depth = far_depth;
  return c;
}

double camera_depth(const Projection& p, const Eigen::Vector3d& x) { return normalized(p).row(2).dot(x.homogeneous()); }

Eigen::Vector3d optical_axis(const Projection& p) { return normalized(p).block<1, 3>(2, 0).transpose(); }

Eigen::Vector3d image_down_axis(const Projection& p) {
  const Projection n = normalized(p);
  const Eigen::Vector3d forward = n.block<1, 3>(2, 0).transpose();
  const Eigen::Vector3d m2 = n.block<1, 3>(1, 0).transpose();
  return (m2 - m2.dot(forward) * forward).normalized();
}

Eigen::Vector3d image_right_axis(const Projection& p) { return image_down_axis(p).cross(optical_axis(p)); }

Eigen::Matrix4d gl_projection(const PinholeCamera& camera, GlRows rows) {
  if (camera.width <= 0 || camera.height <= 0) throw std::invalid_argument("gl_projection: expected a positive image size");
  const double n = camera.near_depth, f = camera.far_depth;
  if (!(n > 0.0) || !(f > n) || !std::isfinite(f)) throw std::invalid_argument("gl_projection: expected 0 < near < far < inf");
  const Projection p = normalized(camera.projection);
  const Eigen::RowVector4d u = p.row(0), v = p.row(1), w = p.row(2);  // u w, v w, w (= depth)
  const Eigen::RowVector4d one(0.0, 0.0, 0.0, 1.0);
  Eigen::Matrix4d gl;
  gl.row(0) = (2.0 / camera.width) * u - w;    // x_ndc = 2 u / width - 1
  if (rows == GlRows::image_order)
    gl.row(1) = (2.0 / camera.height) * v - w;  // y_ndc = 2 v / height - 1: window y = v
  else
    gl.row(1) = w - (2.0 / camera.height) * v;  // y_ndc = 1 - 2 v / height: window y = height - v
  gl.row(2) = ((f + n) / (f - n)) * w - (2.0 * f * n / (f - n)) * one;  // z_ndc = -1 at near, +1 at far
  gl.row(3) = w;
  return gl;
}

double linearize_window_depth(double window_depth, double near_depth, double far_depth) {
  if (!(window_depth < 1.0)) return std::numeric_limits<double>::infinity();
  const double n = near_depth, f = far_depth;
  const double z_ndc = 2.0 * window_depth - 1.0;
  return 2.0 * f * n / ((f + n) - z_ndc * (f - n));
}

PinholeCamera scaled_camera(const PinholeCamera& camera, int factor) {
  PinholeCamera c = camera;
  c.projection.topRows<2>() *= static_cast<double>(factor);
  c.width *= factor;
  c.height *= factor;
  return c;
}

PinholeCamera frame_points(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& view_direction,
                           const Eigen::Vector3d& up, int width, int height, double fov_y_degrees, double margin) {
  if (points.empty()) throw std::invalid_argument("frame_points: expected at least one point");
  Eigen::AlignedBox3d box;
  for (const Eigen::Vector3d& p : points) box.extend(p);
  const Eigen::Vector3d target = box.center();
  const Eigen::Matrix3d r = look_at_rotation(Eigen::Vector3d::Zero(), view_direction, up);
  const Intrinsics k = intrinsics_from_fov(width, height, fov_y_degrees);
  const double tan_x = (0.5 * width / k.fx) * (1.0 - margin), tan_y = (0.5 * height / k.fy) * (1.0 - margin);
  // The camera sits at target - distance * forward; a point at camera coordinates (x, y, z) relative to
  // the target has depth distance + z and fits when |x| <= tan_x (distance + z).
  double distance = 0.0, z_min = std::numeric_limits<double>::infinity(), z_max = -z_min;
  for (const Eigen::Vector3d& p : points) {
    const Eigen::Vector3d c = r * (p - target);
    distance = std::max({distance, std::abs(c.x()) / tan_x - c.z(), std::abs(c.y()) / tan_y - c.z()});
    z_min = std::min(z_min, c.z());
    z_max = std::max(z_max, c.z());
  }
  const double extent = std::max(box.diagonal().norm(), 1e-9);
  distance = std::max(distance, -z_min + 0.05 * extent);  // every point in front of the camera
  PinholeCamera c;
  c.width = width;
  c.height = height;
  c.projection = make_projection(k, r, target - distance * r.row(2).transpose());
  c.near_depth = 0.5 * (distance + z_min);
  c.far_depth = 2.0 * (distance + z_max) + extent;
  return c;
}

}  // namespace oris::render
