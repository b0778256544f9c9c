// PinholeCamera: the capture's camera model (spec/formats.md) as the renderer uses it.
//
// A rig-space point X maps to pixels by [u w, v w, w]^T = P [X, 1]^T (P 3x4 row-major), pixel origin at
// the top-left corner of the top-left pixel, y down, pixel (i, j) centred at (i + 0.5, j + 0.5). The
// renderer converts P to an OpenGL projection (gl_projection) so that GL rasterizes a vertex exactly
// at the pixel position P gives it (up to float rounding and the rasterizer's 1/256 px snapping).
// Pure functions; std::invalid_argument for a camera they cannot make (non-finite P, a bad size or range).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "oris/importer/core/camera_projection.h"

namespace oris::render {

// The capture camera's projection and its math (pixel position, camera centre) are the importer's.
using importer::camera_centre;
using importer::project;
using importer::Projection;

struct PinholeCamera {
  importer::Projection projection = importer::Projection::Zero();
  int width = 0, height = 0;                   // pixels
  double near_depth = 0.1, far_depth = 1000.0;  // clip range along the optical axis, rig units, 0 < near < far
};

using importer::Intrinsics;  // fx, fy, cx, cy in pixels (core/lens.h)

// Intrinsics with square pixels, the principal point at the image centre and a vertical field of view.
Intrinsics intrinsics_from_fov(int width, int height, double fov_y_degrees);

// World-to-camera rotation of a camera at `eye` looking at `target`: rows are the camera's x (image
// right), y (image down) and z (forward, the optical axis) in rig space. `up` is roughly image-up.
Eigen::Matrix3d look_at_rotation(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, const Eigen::Vector3d& up);

// P = K [R | -R c] for intrinsics K, world-to-camera rotation R and camera centre c (rig units).
importer::Projection make_projection(const Intrinsics& k, const Eigen::Matrix3d& world_to_camera, const Eigen::Vector3d& centre);

// A whole camera from intrinsics and a look-at pose.
PinholeCamera make_look_at_camera(const Intrinsics& k, int width, int height, const Eigen::Vector3d& eye,
                                  const Eigen::Vector3d& target, const Eigen::Vector3d& up, double near_depth,
                                  double far_depth);

// Camera-space depth of X: signed distance along the optical axis from the camera centre, rig units,
// positive in front. Exact for any scale of P: sign(det M) (P_3 . [X, 1]) / |m_3|, M = P(:, 0:3).
double camera_depth(const importer::Projection& p, const Eigen::Vector3d& x);

// Unit directions in rig space of the image's right, down and forward (optical axis) axes.
Eigen::Vector3d optical_axis(const importer::Projection& p);
Eigen::Vector3d image_right_axis(const importer::Projection& p);
Eigen::Vector3d image_down_axis(const importer::Projection& p);

// Which way up GL's window y runs for gl_projection.
enum class GlRows {
  image_order,  // window y = v: GL row r is image row r (top first), read-back needs no flip; the
                // picture is upside down in GL's y-up sense, so outward faces wind clockwise
  window_order, // window y = height - v: upright in an on-screen window, read back bottom-up
};

// The OpenGL matrix (column-major, for glLoadMatrixd) from rig space to clip space, for a viewport
// (0, 0, width, height): window x = u, window y = v (image_order) or height - v (window_order),
// clip w = camera depth, window depth in [0, 1] over [near, far]. GL's pixel centres are at +0.5 like
// the image's, so GL rasterizes a point at exactly the pixel position P gives it.
Eigen::Matrix4d gl_projection(const PinholeCamera& camera, GlRows rows = GlRows::image_order);

// Camera depth of a GL window depth (glReadPixels(GL_DEPTH_COMPONENT)) of a gl_projection render:
// +inf for 1 (cleared: nothing rasterized).
double linearize_window_depth(double window_depth, double near_depth, double far_depth);

// The same camera at `factor` times the resolution (supersampling): pixel (i, j) of the big image
// covers [i, i+1) / factor of the original pixels.
PinholeCamera scaled_camera(const PinholeCamera& camera, int factor);

// A camera looking along `view_direction` (from the camera towards the points) that frames `points`
// (rig units): they project inside the image with `margin` (a fraction of the half-size) spare, the
// optical axis through the centre of their bounding box. near/far bracket the points.
PinholeCamera frame_points(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& view_direction,
                           const Eigen::Vector3d& up, int width, int height, double fov_y_degrees = 25.0,
                           double margin = 0.08);

}  // namespace oris::render
