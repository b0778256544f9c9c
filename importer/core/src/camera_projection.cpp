#include "oris/importer/core/camera_projection.h"

#include <Eigen/LU>

namespace oris::importer {

Eigen::Vector2d project(const Projection& P, const Eigen::Vector3d& X) {
  const Eigen::Vector3d h = P.leftCols<3>() * X + P.col(3);
  return h.head<2>() / h.z();
}

Eigen::Vector3d camera_centre(const Projection& P) {
  const Eigen::Matrix3d M = P.leftCols<3>();
  return -M.partialPivLu().solve(P.col(3));
}

Projection compose_projection(const Intrinsics& k, const Pose& pose) {
  return k.matrix() * pose;
}

}  // namespace oris::importer
