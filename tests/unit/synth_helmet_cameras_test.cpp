// The default helmet rig: two wide HMC lenses that see the whole face of the procedural rig.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include <Eigen/Geometry>

#include "oris/importer/core/camera_projection.h"
#include "oris/importer/core/lens.h"
#include "oris/importer/rig/procedural_face.h"
#include "oris/render/camera.h"
#include "oris/synth/helmet_cameras.h"

namespace {

using namespace oris;
using namespace oris::importer;

TEST(HelmetCameras, WideLensesLeftAndRightInFrontOfTheMouth) {
  const BlendshapeRig rig = make_procedural_face();
  const RigDescription desc = annotate_procedural(rig);
  const std::vector<Camera> cams = synth::default_helmet_cameras(rig, desc);
  ASSERT_EQ(cams.size(), 2u);
  const Eigen::Vector3d mouth = synth::mouth_center(rig, desc);
  for (const Camera& c : cams) {
    EXPECT_EQ(c.width, 1920);
    EXPECT_EQ(c.height, 1080);
    const Eigen::Vector3d centre = render::camera_centre(c.projection);
    const double distance_cm = (centre - mouth).norm() * desc.unit_m * 100.0;
    EXPECT_GT(distance_cm, 15.0);
    EXPECT_LT(distance_cm, 20.0);
    EXPECT_GT(centre.z(), mouth.z());  // in front of the face
    EXPECT_EQ(c.name == "hmc_left", centre.x() > mouth.x());
    // Horizontal field of view: the half-width of the image over the focal length (fx: |P row 0| x
    // scale of a K [R|t] with unit-norm rotation rows).
    const double fx = (c.projection.row(0).head<3>() - 960.0 * c.projection.row(2).head<3>()).norm() /
                      c.projection.row(2).head<3>().norm();
    const double fov_deg = 2.0 * std::atan(960.0 / fx) * 180.0 / std::numbers::pi;
    EXPECT_GT(fov_deg, 85.0);
    EXPECT_LT(fov_deg, 110.0);
  }
}

TEST(HelmetCameras, TheWholeFaceIsInBothImages) {
  const BlendshapeRig rig = make_procedural_face();
  const RigDescription desc = annotate_procedural(rig);
  for (const Camera& c : synth::default_helmet_cameras(rig, desc)) {
    // Every lid and lip candidate vertex (eyes, mouth, both mouth corners) and every marker.
    std::vector<int> vertices;
    for (const auto& [name, contour] : desc.contours)
      for (const ContourCandidate& cand : contour.candidates) vertices.insert(vertices.end(), cand.vertices.begin(), cand.vertices.end());
    for (const MarkerPoint& m : desc.markers) vertices.insert(vertices.end(), m.vertices.begin(), m.vertices.end());
    for (int v : vertices) {
      const Eigen::Vector2d uv = render::project(c.projection, rig.neutral.row(v).transpose());
      EXPECT_GT(uv.x(), 0.0) << c.name << " vertex " << v;
      EXPECT_LT(uv.x(), 1920.0) << c.name << " vertex " << v;
      EXPECT_GT(uv.y(), 0.0) << c.name << " vertex " << v;
      EXPECT_LT(uv.y(), 1080.0) << c.name << " vertex " << v;
    }
  }
}

}  // namespace

// with_lens keeps where each camera is and what it looks at, and the default lens is a wide barrel lens
// that stays invertible out to the sensor's corners.
TEST(HelmetCameras, DefaultLensKeepsThePoseAndInvertsToTheCorners) {
  const BlendshapeRig rig = make_procedural_face();
  const RigDescription desc = annotate_procedural(rig);
  const std::vector<Camera> cams = synth::default_helmet_cameras(rig, desc);
  for (int i = 0; i < 2; ++i) {
    const Lens lens = synth::default_hmc_lens(i, 1920, 1080);
    EXPECT_NEAR(lens.distortion.k[0], -0.2, 0.02);
    const Camera c = synth::with_lens(cams[size_t(i)], lens);
    ASSERT_TRUE(c.pose && c.intrinsics && c.distortion);
    EXPECT_LT((render::camera_centre(c.projection) - render::camera_centre(cams[size_t(i)].projection)).norm(), 1e-9);
    const Eigen::Matrix3d R = c.pose->leftCols<3>();
    EXPECT_LT((R * R.transpose() - Eigen::Matrix3d::Identity()).norm(), 1e-12);
    EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
    // The optical axis is the one the pinhole camera had (row 2 of P, normalized).
    const Eigen::Vector3d axis = cams[size_t(i)].projection.row(2).head<3>().normalized();
    EXPECT_LT((R.row(2).transpose() - axis).norm(), 1e-12);
    for (const Eigen::Vector2d& corner : {Eigen::Vector2d(0, 0), Eigen::Vector2d(1920, 1080), Eigen::Vector2d(0, 1080)}) {
      const auto ideal = undistort_pixel(lens, corner);
      ASSERT_TRUE(ideal.has_value());
      EXPECT_LT((distort_pixel(lens, *ideal) - corner).norm(), 1e-9);
      EXPECT_GT((*ideal - Eigen::Vector2d(lens.intrinsics.cx, lens.intrinsics.cy)).norm(), 1.2 * 1100.0);  // barrel: wider than the pinhole
    }
  }
}

// decompose_projection recovers K and [R | t] from any positive or negative multiple of K [R | t].
TEST(HelmetCameras, DecomposeProjectionInvertsCompose) {
  Intrinsics k;
  k.fx = 851.6;
  k.fy = 850.9;
  k.cx = 962.3;
  k.cy = 538.1;
  Pose pose;
  pose.leftCols<3>() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(0.3, -1.0, 0.2).normalized()).toRotationMatrix();
  pose.col(3) = Eigen::Vector3d(3.4, -0.7, 26.9);
  for (double scale : {1.0, 3.5, -0.02}) {
    Eigen::Matrix3d K;
    const Pose back = decompose_projection(scale * compose_projection(k, pose), &K);
    EXPECT_LT((back - pose).norm(), 1e-9) << scale;
    EXPECT_LT((K - k.matrix()).norm(), 1e-7) << scale;
  }
}
