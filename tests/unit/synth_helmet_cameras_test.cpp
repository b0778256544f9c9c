// The default helmet rig: two wide HMC lenses that see the whole face of the procedural rig.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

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
