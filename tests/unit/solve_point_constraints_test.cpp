// Point constraints (paper eq. 1 and 2): residuals, pixel errors, and the linear rows in the weights.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "oris/importer/core/input_error.h"
#include "oris/importer/rig/procedural_face.h"
#include "oris/importer/solve/point_constraints.h"
#include "oris/importer/core/triangulate.h"
#include "oris/synth/helmet_cameras.h"
#include "procedural_setup.h"

namespace {

using namespace oris;
using namespace oris::importer;

using test::ProceduralSetup;
const ProceduralSetup& setup() { return test::procedural_setup(); }

double depth_of(const Projection& P, const Eigen::Vector3d& x) { return P.row(2).head<3>().dot(x) + P(2, 3); }

TEST(SolvePointConstraints, PixelResidualIsThePixelErrorTimesDepth) {
  const ProceduralSetup& s = setup();
  const MarkerPoint& m = s.desc.markers[10];
  const Projection& P = s.cameras[0].projection;
  const Eigen::Vector3d x = m.weights[0] * s.rig.neutral.row(m.vertices[0]).transpose() +
                            m.weights[1] * s.rig.neutral.row(m.vertices[1]).transpose() +
                            m.weights[2] * s.rig.neutral.row(m.vertices[2]).transpose();
  const Eigen::Vector2d offset(3.0, -4.0);  // pixels: a 3-4-5 triangle
  std::vector<PointConstraint> c = {pixel_constraint(m.vertices, m.weights, project(P, x) + offset, P)};
  EXPECT_NEAR((skin_point(s.rig.neutral, c[0]) - x).norm(), 0.0, 1e-12);
  EXPECT_NEAR(constraint_errors(c, s.rig.neutral)[0], 5.0, 1e-9);
  const double w = depth_of(P, x);
  ASSERT_GT(w, 0.0);
  // Row = m w - P_0.y = w (m - u): the pixel offset times the depth.
  const Eigen::VectorXd algebraic = algebraic_residuals(c, s.rig.neutral);
  ASSERT_EQ(algebraic.size(), 2);
  EXPECT_NEAR(algebraic[0], w * offset.x(), 1e-9 * w);
  EXPECT_NEAR(algebraic[1], w * offset.y(), 1e-9 * w);
  // Divided by the depth on the same mesh, the rows are the pixel offset itself.
  set_inverse_depths(c, s.rig.neutral);
  EXPECT_NEAR(c[0].inverse_depth, 1.0 / w, 1e-15);
  const Eigen::VectorXd normalized = algebraic_residuals(c, s.rig.neutral);
  EXPECT_NEAR(normalized[0], offset.x(), 1e-9);
  EXPECT_NEAR(normalized[1], offset.y(), 1e-9);
  // omega weighs the energy: rows scale by sqrt(omega).
  c[0].omega = 4.0;
  EXPECT_NEAR(algebraic_residuals(c, s.rig.neutral).norm(), 2.0 * 5.0, 1e-9);
  EXPECT_NEAR(constraint_errors(c, s.rig.neutral)[0], 5.0, 1e-9);  // the pixel error is unweighted
}

TEST(SolvePointConstraints, PointResidualIsTheOffsetAndBehindTheCameraIsInfinite) {
  const ProceduralSetup& s = setup();
  const MarkerPoint& m = s.desc.markers[3];
  const Eigen::Vector3d x = skin_point(s.rig.neutral, point_constraint(m.vertices, m.weights, Eigen::Vector3d::Zero()));
  std::vector<PointConstraint> c = {point_constraint(m.vertices, m.weights, x + Eigen::Vector3d(1, 2, 2), 9.0)};
  const Eigen::VectorXd r = algebraic_residuals(c, s.rig.neutral);
  ASSERT_EQ(r.size(), 3);
  EXPECT_NEAR((r - 3.0 * Eigen::Vector3d(-1, -2, -2)).norm(), 0.0, 1e-12);  // sqrt(9) (x - p)
  EXPECT_NEAR(constraint_errors(c, s.rig.neutral)[0], 3.0, 1e-12);
  // A camera looking away from the face: the point is behind it.
  Projection away = s.cameras[0].projection;
  away.row(2) *= -1.0;
  const std::vector<PointConstraint> behind = {pixel_constraint(m.vertices, m.weights, Eigen::Vector2d(0, 0), away)};
  EXPECT_TRUE(std::isinf(constraint_errors(behind, s.rig.neutral)[0]));
}

TEST(SolvePointConstraints, LinearRowsReproduceTheResidualsOfTheDeformedMesh) {
  const ProceduralSetup& s = setup();
  std::vector<PointConstraint> constraints;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> pixel(0.0, 1000.0);
  for (size_t i = 0; i < s.desc.markers.size(); i += 3) {
    const MarkerPoint& m = s.desc.markers[i];
    constraints.push_back(pixel_constraint(m.vertices, m.weights, {pixel(rng), pixel(rng)},
                                           s.cameras[i % 2].projection, 0.5 + (i % 4)));
    if (i % 2 == 0) constraints.push_back(point_constraint(m.vertices, m.weights, {pixel(rng), 1.0, -2.0}, 2.0));
  }
  // A subset: every other shape.
  std::vector<int> subset;
  for (int k = 0; k < s.rig.shape_count(); k += 2) subset.push_back(k);
  const GatheredShapes gathered(s.rig, subset, constrainable_vertices(s.desc));
  Eigen::VectorXd w_subset(static_cast<Eigen::Index>(subset.size()));
  std::uniform_real_distribution<double> weight(-0.5, 1.0);
  for (Eigen::Index j = 0; j < w_subset.size(); ++j) w_subset[j] = weight(rng);
  Eigen::VectorXd w_full = Eigen::VectorXd::Zero(s.rig.shape_count());
  for (size_t j = 0; j < subset.size(); ++j) w_full[subset[j]] = w_subset[static_cast<Eigen::Index>(j)];
  const Vertices mesh = s.rig.evaluate(w_full);

  // Depth scaling from a different mesh (the "previous frame"): the rows stay linear.
  set_inverse_depths(constraints, gathered, Eigen::VectorXd::Constant(w_subset.size(), 0.1));
  const LinearRows rows = linear_rows(constraints, gathered);
  ASSERT_EQ(rows.A.rows(), row_count(constraints));
  ASSERT_EQ(rows.A.cols(), static_cast<Eigen::Index>(subset.size()));
  const Eigen::VectorXd expected = algebraic_residuals(constraints, mesh);
  EXPECT_LT((rows.A * w_subset - rows.b - expected).norm(), 1e-9 * (1.0 + expected.norm()));
  // The gathered skin points are the mesh's.
  for (const PointConstraint& c : constraints)
    EXPECT_LT((gathered.point_at(c, w_subset) - skin_point(mesh, c)).norm(), 1e-10);
}

TEST(SolvePointConstraints, GatheredShapesRejectsVerticesNotGathered) {
  const ProceduralSetup& s = setup();
  const GatheredShapes gathered(s.rig, {0, 1}, {5, 6, 7});
  EXPECT_TRUE(gathered.has_vertex(6));
  EXPECT_FALSE(gathered.has_vertex(8));
  const PointConstraint c = point_constraint({5, 6, 8}, {0.5, 0.25, 0.25}, Eigen::Vector3d::Zero());
  EXPECT_THROW(linear_rows({c}, gathered), std::out_of_range);
  // A zero barycentric weight leaves its vertex unused.
  const PointConstraint unused = point_constraint({5, 6, 8}, {0.5, 0.5, 0.0}, Eigen::Vector3d::Zero());
  EXPECT_NO_THROW(linear_rows({unused}, gathered));
  EXPECT_THROW(GatheredShapes(s.rig, {s.rig.shape_count()}, {0}), std::out_of_range);
}

TEST(SolvePointConstraints, FrameConstraintsFromTheCapture) {
  const ProceduralSetup& s = setup();
  Capture capture;
  capture.cameras = s.cameras;
  CaptureFrame frame;
  frame.frame = 12;
  frame.markers[s.cameras[0].name][s.desc.markers[0].name] = {100, 200};
  frame.markers[s.cameras[0].name][s.desc.markers[1].name] = {110, 210};
  frame.markers[s.cameras[1].name][s.desc.markers[0].name] = {120, 220};
  frame.bundles[s.desc.markers[0].name] = {1, 2, 3};
  const std::vector<PointConstraint> all = frame_point_constraints(capture, frame, s.desc, 1.0, 2.0, "c.json");
  ASSERT_EQ(all.size(), 4u);
  EXPECT_EQ(row_count(all), 2 + 2 + 2 + 3);
  EXPECT_EQ(all[3].target, PointTarget::point3d);
  EXPECT_EQ(all[3].omega, 2.0);
  EXPECT_EQ(frame_point_constraints(capture, frame, s.desc, 1.0, 0.0, "c.json").size(), 3u);

  frame.markers[s.cameras[0].name]["no_such_marker"] = {0, 0};
  try {
    frame_point_constraints(capture, frame, s.desc, 1.0, 1.0, "c.json");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "c.json");
    EXPECT_NE(e.path().find("no_such_marker"), std::string::npos);
    EXPECT_NE(e.path().find("frame 12"), std::string::npos);
  }
}

}  // namespace
