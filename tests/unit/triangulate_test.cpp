#include "oris/importer/core/triangulate.h"

#include "oris/render/camera.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

using namespace oris::importer;

namespace {

oris::importer::Projection look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, double f) {
  oris::render::Intrinsics k;
  k.fx = k.fy = f;
  k.cx = 960;
  k.cy = 540;
  return oris::render::make_projection(k, oris::render::look_at_rotation(eye, target, Eigen::Vector3d::UnitY()), eye);
}

TEST(Triangulate, ExactObservationsGiveThePoint) {
  const oris::importer::Projection a = look_at({-8, 0, 20}, {0, 0, 0}, 1500);
  const oris::importer::Projection b = look_at({8, -1, 19}, {0, 0, 0}, 1400);
  const Eigen::Vector3d X(1.3, -2.2, 3.1);
  const Eigen::Vector3d Y = oris::importer::triangulate({a, b}, {oris::importer::project(a, X), oris::importer::project(b, X)});
  EXPECT_LT((Y - X).norm(), 1e-9);
}

TEST(Triangulate, NoisyObservationsReprojectNoWorseThanTheTruth) {
  const oris::importer::Projection a = look_at({-8, 0, 20}, {0, 0, 0}, 1500);
  const oris::importer::Projection b = look_at({8, -1, 19}, {0, 0, 0}, 1400);
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.5);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Vector3d X(0.3 * trial - 3, 0.1 * trial - 1, 2.0);
    const Eigen::Vector2d pa = oris::importer::project(a, X) + Eigen::Vector2d(noise(rng), noise(rng));
    const Eigen::Vector2d pb = oris::importer::project(b, X) + Eigen::Vector2d(noise(rng), noise(rng));
    const Eigen::Vector3d Y = oris::importer::triangulate({a, b}, {pa, pb});
    auto cost = [&](const Eigen::Vector3d& P) {
      return (oris::importer::project(a, P) - pa).squaredNorm() + (oris::importer::project(b, P) - pb).squaredNorm();
    };
    EXPECT_LE(cost(Y), cost(X) + 1e-9);  // the least-squares point is at least as good as the truth
    EXPECT_LT((Y - X).norm(), 0.1);      // 0.5 px noise at 20 units with f=1500: well under 0.1 units
  }
}

}  // namespace

namespace {

TEST(LookAtProjection, TargetProjectsToPrincipalPointAndUpIsImageUp) {
  const Eigen::Vector3d eye(5, -2, 17), target(0, 1, 0);
  const oris::importer::Projection P = look_at(eye, target, 850);
  const Eigen::Vector2d c = oris::importer::project(P, target);
  EXPECT_NEAR(c.x(), 960, 1e-9);
  EXPECT_NEAR(c.y(), 540, 1e-9);
  // A point above the target (+Y) appears higher in the image (smaller v, y down).
  EXPECT_LT(oris::importer::project(P, target + Eigen::Vector3d(0, 1, 0)).y(), 540);
  // A point on the actor's left (+X) of a face looking down +Z appears on the image's right when the
  // camera looks back at the face from +Z (as a person facing the actor sees the actor's left hand on
  // their right; a camera image is not mirrored), i.e. larger u.
  EXPECT_GT(oris::importer::project(P, target + Eigen::Vector3d(1, 0, 0)).x(), 960);
  // Depth w grows along the optical axis: a point at distance d has w = d.
  const Eigen::Vector3d h = P.leftCols<3>() * target + P.col(3);
  EXPECT_NEAR(h.z(), (target - eye).norm(), 1e-9);
}

}  // namespace
