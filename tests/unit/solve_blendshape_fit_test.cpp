// Step 1, the blendshape fit: exact in-subspace recovery from noise-free markers in two helmet
// cameras, the box when the truth lies outside it, warm starts, --exclude-shapes, --smooth.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "oris/importer/core/input_error.h"
#include "oris/importer/rig/procedural_face.h"
#include "oris/importer/solve/blendshape_fit.h"
#include "oris/importer/core/triangulate.h"
#include "oris/synth/helmet_cameras.h"
#include "procedural_setup.h"

namespace {

using namespace oris;
using namespace oris::importer;

using test::ProceduralSetup;
const ProceduralSetup& setup() { return test::procedural_setup(); }

Eigen::VectorXd weights_of(const BlendshapeRig& rig, const std::vector<std::pair<std::string, double>>& named) {
  Eigen::VectorXd w = Eigen::VectorXd::Zero(rig.shape_count());
  for (const auto& [name, value] : named) {
    const int s = rig.find_shape(name);
    EXPECT_GE(s, 0) << name;
    if (s >= 0) w[s] = value;
  }
  return w;
}

// Exact pixels of every marker in front of each camera on the mesh of `truth`.
std::vector<PointConstraint> exact_marker_constraints(const ProceduralSetup& s, const Eigen::VectorXd& truth) {
  const Vertices mesh = s.rig.evaluate(truth);
  std::vector<PointConstraint> constraints;
  for (const Camera& camera : s.cameras) {
    for (const MarkerPoint& m : s.desc.markers) {
      PointConstraint c = pixel_constraint(m.vertices, m.weights, Eigen::Vector2d::Zero(), camera.projection);
      const Eigen::Vector3d x = skin_point(mesh, c);
      if (camera.projection.row(2).head<3>().dot(x) + camera.projection(2, 3) <= 0.0) continue;
      c.pixel = project(camera.projection, x);
      constraints.push_back(c);
    }
  }
  return constraints;
}

const std::vector<std::pair<std::string, double>> kTruth = {
    {"jawOpen", 0.4}, {"mouthSmile_L", 0.6}, {"browInnerUp", 0.5}, {"cheekPuff", 0.3}};

// The shapes named above plus a few others the markers see, all bounded [0, 1].
std::vector<int> observed_subset(const BlendshapeRig& rig) {
  std::vector<int> subset;
  for (const char* name : {"jawOpen", "mouthSmile_L", "mouthSmile_R", "browInnerUp", "cheekPuff", "browDown_L",
                           "mouthPucker", "noseSneer_L"}) {
    const int s = rig.find_shape(name);
    EXPECT_GE(s, 0) << name;
    if (s >= 0) subset.push_back(s);
  }
  return subset;
}

// KKT of the fit's own least-squares problem at its solution (the box-constrained optimum), its pixel
// rows scaled as the fit scales them (by the depth on the previous frame's mesh, or not at all).
void expect_box_optimum(const BlendshapeFit& fit, std::vector<PointConstraint> constraints, const Eigen::VectorXd& previous,
                        const BlendshapeFitResult& r, bool divide_by_depth = true) {
  if (divide_by_depth) {
    Eigen::VectorXd w_prev = Eigen::VectorXd::Zero(fit.gathered().shape_count());
    for (int j = 0; previous.size() && j < w_prev.size(); ++j)
      w_prev[j] = previous[fit.gathered().shapes()[static_cast<size_t>(j)]];
    set_inverse_depths(constraints, fit.gathered(), w_prev);
  }
  const LinearRows rows = linear_rows(constraints, fit.gathered());
  Eigen::VectorXd w(fit.gathered().shape_count());
  for (int j = 0; j < w.size(); ++j) w[j] = r.weights[fit.gathered().shapes()[static_cast<size_t>(j)]];
  const Eigen::VectorXd g = rows.A.transpose() * (rows.A * w - rows.b);
  const double tol = 1e-9 * ((rows.A.transpose() * rows.A).cwiseAbs().maxCoeff() + (rows.A.transpose() * rows.b).cwiseAbs().maxCoeff());
  for (int j = 0; j < w.size(); ++j) {
    ASSERT_GE(w[j], fit.lower()[j]);
    ASSERT_LE(w[j], fit.upper()[j]);
    if (w[j] > fit.lower()[j] && w[j] < fit.upper()[j]) {
      EXPECT_LE(std::abs(g[j]), tol) << j;
    }
    if (w[j] == fit.lower()[j] && fit.lower()[j] < fit.upper()[j]) {
      EXPECT_GE(g[j], -tol) << j;
    }
    if (w[j] == fit.upper()[j] && fit.lower()[j] < fit.upper()[j]) {
      EXPECT_LE(g[j], tol) << j;
    }
  }
}

TEST(SolveBlendshapeFit, NoiseFreeMarkersRecoverTheWeights) {
  const ProceduralSetup& s = setup();
  const Eigen::VectorXd truth = weights_of(s.rig, kTruth);
  const std::vector<PointConstraint> constraints = exact_marker_constraints(s, truth);
  ASSERT_GT(constraints.size(), 150u);  // both cameras see most of the 100 markers
  const BlendshapeFit fit(s.rig, s.desc, observed_subset(s.rig), constrainable_vertices(s.desc));
  const BlendshapeFitResult r = fit.fit(constraints, Eigen::VectorXd::Zero(s.rig.shape_count()), {}, {});
  EXPECT_LT((r.weights - truth).cwiseAbs().maxCoeff(), 1e-4);
  EXPECT_LT(constraint_errors(constraints, s.rig.evaluate(r.weights)).maxCoeff(), 1e-3);  // pixels
}

TEST(SolveBlendshapeFit, NoiseFreeMarkersWithTheWholeRigReproduceTheMarkers) {
  // With all 60 shapes the markers alone do not determine every weight (eye, tongue and other shapes
  // move no marker; some shapes move markers alike), so the check is on the markers' pixels and the
  // marker skin points, which the truth reaches with zero energy.
  const ProceduralSetup& s = setup();
  const Eigen::VectorXd truth = weights_of(s.rig, kTruth);
  const std::vector<PointConstraint> constraints = exact_marker_constraints(s, truth);
  const BlendshapeFit fit(s.rig, s.desc, shape_subset(s.rig, {}), constrainable_vertices(s.desc));
  const BlendshapeFitResult r = fit.fit(constraints, {}, {}, {});
  const Vertices solved = s.rig.evaluate(r.weights), expected = s.rig.evaluate(truth);
  EXPECT_LT(constraint_errors(constraints, solved).maxCoeff(), 1e-3);  // pixels
  for (const PointConstraint& c : constraints) EXPECT_LT((skin_point(solved, c) - skin_point(expected, c)).norm(), 1e-4);
  expect_box_optimum(fit, constraints, {}, r);
}

TEST(SolveBlendshapeFit, BoundsHoldWhenTheTruthIsOutsideThem) {
  const ProceduralSetup& s = setup();
  // jawOpen 1.3 and cheekPuff -0.4: outside the procedural rig's [0, 1].
  const Eigen::VectorXd truth = weights_of(s.rig, {{"jawOpen", 1.3}, {"mouthSmile_L", 0.6}, {"cheekPuff", -0.4}});
  const std::vector<PointConstraint> constraints = exact_marker_constraints(s, truth);
  const BlendshapeFit fit(s.rig, s.desc, observed_subset(s.rig), constrainable_vertices(s.desc));
  const BlendshapeFitResult r = fit.fit(constraints, {}, {}, {});
  EXPECT_EQ(r.weights[s.rig.find_shape("jawOpen")], 1.0);
  EXPECT_EQ(r.weights[s.rig.find_shape("cheekPuff")], 0.0);
  EXPECT_GT(r.energy, 0.0);  // the truth is out of reach
  expect_box_optimum(fit, constraints, {}, r);
}

TEST(SolveBlendshapeFit, WarmStartGivesTheColdAnswerInFewerIterations) {
  const ProceduralSetup& s = setup();
  const BlendshapeFit fit(s.rig, s.desc, shape_subset(s.rig, {}), constrainable_vertices(s.desc));
  const Eigen::VectorXd frame1 = weights_of(s.rig, {{"jawOpen", 1.2}, {"mouthSmile_L", 0.6}, {"browInnerUp", 0.5}});
  const Eigen::VectorXd frame2 = weights_of(s.rig, {{"jawOpen", 1.25}, {"mouthSmile_L", 0.62}, {"browInnerUp", 0.45}});
  const BlendshapeFitResult first = fit.fit(exact_marker_constraints(s, frame1), {}, {}, {});
  const std::vector<PointConstraint> constraints = exact_marker_constraints(s, frame2);
  // Cold: from 0, everything free. Warm: the previous frame's weights and active set. The depth
  // reference is the same for both (divide_by_depth off) so both solve the same problem.
  BlendshapeFitOptions options;
  options.divide_by_depth = false;
  const BlendshapeFitResult cold = fit.fit(constraints, {}, {}, options);
  const BlendshapeFitResult warm = fit.fit(constraints, first.weights, first.active, options);
  EXPECT_LT((warm.weights - cold.weights).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_NEAR(warm.energy, cold.energy, 1e-9 * (1.0 + cold.energy));
  EXPECT_LT(warm.iterations, cold.iterations);
  expect_box_optimum(fit, constraints, {}, warm, false);
}

TEST(SolveBlendshapeFit, ExcludedShapesStayZero) {
  const ProceduralSetup& s = setup();
  const std::vector<int> subset = shape_subset(s.rig, {"jawOpen", "cheekPuff"});
  EXPECT_EQ(static_cast<int>(subset.size()), s.rig.shape_count() - 2);
  const BlendshapeFit fit(s.rig, s.desc, subset, constrainable_vertices(s.desc));
  const BlendshapeFitResult r = fit.fit(exact_marker_constraints(s, weights_of(s.rig, kTruth)), {}, {}, {});
  EXPECT_EQ(r.weights[s.rig.find_shape("jawOpen")], 0.0);
  EXPECT_EQ(r.weights[s.rig.find_shape("cheekPuff")], 0.0);
  EXPECT_GT(r.energy, 0.0);
  try {
    shape_subset(s.rig, {"jawOpen", "notAShape"});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("notAShape"), std::string::npos);
  }
}

TEST(SolveBlendshapeFit, SmoothingPullsTowardsThePreviousFrame) {
  const ProceduralSetup& s = setup();
  const BlendshapeFit fit(s.rig, s.desc, observed_subset(s.rig), constrainable_vertices(s.desc));
  const Eigen::VectorXd truth = weights_of(s.rig, kTruth);
  const Eigen::VectorXd previous = weights_of(s.rig, {{"jawOpen", 0.1}, {"mouthSmile_L", 0.2}});
  const std::vector<PointConstraint> constraints = exact_marker_constraints(s, truth);
  double last_distance = std::numeric_limits<double>::infinity();
  for (double lambda : {0.0, 1e3, 1e5, 1e9}) {
    BlendshapeFitOptions options;
    options.smooth = lambda;
    const BlendshapeFitResult r = fit.fit(constraints, previous, {}, options);
    const double distance = (r.weights - previous).norm();
    EXPECT_LE(distance, last_distance + 1e-12) << lambda;
    last_distance = distance;
    if (lambda == 0.0) {
      EXPECT_LT((r.weights - truth).cwiseAbs().maxCoeff(), 1e-4);
    }
  }
  EXPECT_LT(last_distance, 1e-3);
}

}  // namespace
