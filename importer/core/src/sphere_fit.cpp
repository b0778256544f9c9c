#include "oris/importer/core/sphere_fit.h"

#include <Eigen/Dense>
#include <cmath>
#include <stdexcept>

namespace oris::importer {

namespace {

double rms_of(const Vertices& V, std::span<const int> indices, const Eigen::Vector3d& c, double r) {
  double sum = 0.0;
  for (int i : indices) {
    const double d = (V.row(i).transpose() - c).norm() - r;
    sum += d * d;
  }
  return std::sqrt(sum / static_cast<double>(indices.size()));
}

}  // namespace

SphereFit fit_sphere(const Vertices& V, std::span<const int> indices) {
  const Eigen::Index n = static_cast<Eigen::Index>(indices.size());
  if (n < 4) throw std::invalid_argument("fit_sphere: needs at least 4 points");
  // Centre the points for conditioning.
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (int i : indices) mean += V.row(i).transpose();
  mean /= static_cast<double>(n);

  Eigen::MatrixXd A(n, 4);
  Eigen::VectorXd b(n);
  for (Eigen::Index k = 0; k < n; ++k) {
    const Eigen::Vector3d p = V.row(indices[static_cast<size_t>(k)]).transpose() - mean;
    A.row(k) << 2.0 * p.x(), 2.0 * p.y(), 2.0 * p.z(), 1.0;
    b[k] = p.squaredNorm();
  }
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(A);
  if (qr.rank() < 4) throw std::invalid_argument("fit_sphere: the points are coplanar or collinear");
  const Eigen::Vector4d s = qr.solve(b);
  Eigen::Vector3d c = s.head<3>();
  const double r2 = s[3] + c.squaredNorm();
  if (!(r2 > 0.0) || !std::isfinite(r2)) throw std::invalid_argument("fit_sphere: no real sphere fits the points");
  double r = std::sqrt(r2);

  // Gauss-Newton on e_k = |p_k - c| - r, unknowns (c, r).
  for (int iteration = 0; iteration < 20; ++iteration) {
    Eigen::MatrixXd J(n, 4);
    Eigen::VectorXd e(n);
    for (Eigen::Index k = 0; k < n; ++k) {
      const Eigen::Vector3d d = V.row(indices[static_cast<size_t>(k)]).transpose() - mean - c;
      const double length = d.norm();
      if (length == 0.0) throw std::invalid_argument("fit_sphere: a point sits at the centre");
      e[k] = length - r;
      J.row(k) << -d.transpose() / length, -1.0;
    }
    const Eigen::Vector4d step = J.colPivHouseholderQr().solve(-e);
    c += step.head<3>();
    r += step[3];
    if (step.norm() < 1e-12 * (1.0 + r)) break;
  }
  SphereFit fit;
  fit.center = c + mean;
  fit.radius = std::abs(r);
  fit.rms = rms_of(V, indices, fit.center, fit.radius);
  return fit;
}

}  // namespace oris::importer
