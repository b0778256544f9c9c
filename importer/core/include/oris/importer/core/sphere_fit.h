// Least-squares sphere fit to a point set (the ICT preset fits each cornea with it). In the points'
// units. A pure function; std::invalid_argument when the points cannot determine a sphere.
#pragma once

#include <Eigen/Core>
#include <span>

#include "oris/importer/core/mesh_types.h"

namespace oris::importer {

struct SphereFit {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  // point units
  double radius = 0.0;                               // point units
  double rms = 0.0;  // root mean square of (|p - center| - radius) over the points, point units
};

// Fits a sphere to V's rows `indices` (at least 4, not coplanar): the algebraic fit
// |p|^2 = 2 c.p + (r^2 - |c|^2) solved by least squares, refined by Gauss-Newton on the geometric
// residuals |p - c| - r. Throws std::invalid_argument when the points cannot determine a sphere.
//   V  #V x 3 points
//   indices  the rows of V to fit
SphereFit fit_sphere(const Vertices& V, std::span<const int> indices);

}  // namespace oris::importer
