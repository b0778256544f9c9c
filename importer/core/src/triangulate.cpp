#include "oris/importer/core/triangulate.h"

#include <Eigen/Dense>
#include <stdexcept>

namespace oris::importer {

Eigen::Vector3d triangulate(const std::vector<Projection>& cameras, const std::vector<Eigen::Vector2d>& pixels) {
  if (cameras.size() < 2 || cameras.size() != pixels.size())
    throw std::invalid_argument("triangulate: needs at least 2 cameras, one pixel each");
  const Eigen::Index n = static_cast<Eigen::Index>(cameras.size());
  // DLT: u (P2 . Y) - (P0 . Y) = 0, v (P2 . Y) - (P1 . Y) = 0 for Y = [X, 1] (paper eq. 1). Rows are
  // normalized so each camera counts alike.
  Eigen::MatrixXd A(2 * n, 4);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Projection& P = cameras[static_cast<size_t>(i)];
    const Eigen::Vector2d& m = pixels[static_cast<size_t>(i)];
    A.row(2 * i) = m.x() * P.row(2) - P.row(0);
    A.row(2 * i + 1) = m.y() * P.row(2) - P.row(1);
    A.row(2 * i).normalize();
    A.row(2 * i + 1).normalize();
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullV);
  const Eigen::Vector4d Y = svd.matrixV().col(3);
  Eigen::Vector3d X = Y.head<3>() / Y.w();

  // Gauss-Newton on the reprojection error; converges in a few steps from the DLT point.
  for (int iteration = 0; iteration < 10; ++iteration) {
    Eigen::Matrix3d JtJ = Eigen::Matrix3d::Zero();
    Eigen::Vector3d Jtr = Eigen::Vector3d::Zero();
    for (Eigen::Index i = 0; i < n; ++i) {
      const Projection& P = cameras[static_cast<size_t>(i)];
      const Eigen::Vector3d h = P.leftCols<3>() * X + P.col(3);
      const Eigen::Vector2d r = h.head<2>() / h.z() - pixels[static_cast<size_t>(i)];
      Eigen::Matrix<double, 2, 3> J;
      J.row(0) = (P.row(0).head<3>() - (h.x() / h.z()) * P.row(2).head<3>()) / h.z();
      J.row(1) = (P.row(1).head<3>() - (h.y() / h.z()) * P.row(2).head<3>()) / h.z();
      JtJ += J.transpose() * J;
      Jtr += J.transpose() * r;
    }
    const Eigen::Vector3d step = JtJ.ldlt().solve(Jtr);
    X -= step;
    if (step.norm() < 1e-12 * (1.0 + X.norm())) break;
  }
  return X;
}

}  // namespace oris::importer
