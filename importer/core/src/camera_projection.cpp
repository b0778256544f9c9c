#include "oris/importer/core/camera_projection.h"

#include <Eigen/LU>
#include <Eigen/QR>

namespace oris::importer {

Eigen::Vector2d project(const Projection& P, const Eigen::Vector3d& X) {
  const Eigen::Vector3d h = P.leftCols<3>() * X + P.col(3);
  return h.head<2>() / h.z();
}

Eigen::Vector3d camera_centre(const Projection& P) {
  const Eigen::Matrix3d M = P.leftCols<3>();
  return -M.partialPivLu().solve(P.col(3));
}

Pose decompose_projection(const Projection& P, Eigen::Matrix3d* intrinsics_matrix) {
  // RQ of M through QR of (J M)^T with J the exchange matrix: J M = (Q R)^T... M = (J R^T J) (J Q^T).
  const Eigen::Matrix3d M = P.leftCols<3>();
  Eigen::Matrix3d J = Eigen::Matrix3d::Zero();
  J(0, 2) = J(1, 1) = J(2, 0) = 1.0;
  Eigen::HouseholderQR<Eigen::Matrix3d> qr((J * M).transpose());
  const Eigen::Matrix3d Qf = qr.householderQ();
  const Eigen::Matrix3d Rf = qr.matrixQR().triangularView<Eigen::Upper>();
  Eigen::Matrix3d K = J * Rf.transpose() * J;
  Eigen::Matrix3d R = J * Qf.transpose();
  for (int i = 0; i < 3; ++i)  // K's diagonal positive: K D, D R with D = diag(+-1)
    if (K(i, i) < 0) {
      K.col(i) = -K.col(i);
      R.row(i) = -R.row(i);
    }
  double scale = K(2, 2);
  K /= scale;
  if (R.determinant() < 0) {  // P's overall sign: -P is the same camera
    R = -R;
    scale = -scale;
  }
  const Eigen::Vector3d t = (scale * K).inverse() * P.col(3);
  if (intrinsics_matrix) *intrinsics_matrix = K;
  Pose pose;
  pose.leftCols<3>() = R;
  pose.col(3) = t;
  return pose;
}

Projection compose_projection(const Intrinsics& k, const Pose& pose) {
  return k.matrix() * pose;
}

}  // namespace oris::importer
