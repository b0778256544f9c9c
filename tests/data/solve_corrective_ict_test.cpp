// Step 2 on ICT-FaceKit (26,719 vertices): the fast corrective solve equals the direct sparse LDLT, the
// fixed border stays at zero.
#include <gtest/gtest.h>

#include <random>

#include "oris/importer/formats/load_rig.h"
#include "oris/importer/formats/rig_description_io.h"
#include "oris/importer/solve/corrective_solver.h"
#include "test_data.h"

using namespace oris::importer;

namespace {

TEST(SolveCorrectiveIct, FastSolveMatchesDirectLdltAndHoldsTheBorder) {
  const std::string path = oris::test::build_data_dir() + "/ict/ict.rig.json";
  ORIS_REQUIRE_PATH(path);
  const oris::importer::LoadedRig loaded = oris::importer::load_rig(path);
  const oris::importer::RigDescription& desc = loaded.description;
  std::vector<int> corrective = desc.corrective_vertices.value_or(std::vector<int>{});
  std::vector<int> hint;
  for (const auto& m : desc.markers) hint.insert(hint.end(), m.vertices.begin(), m.vertices.end());
  oris::importer::CorrectiveSolver solver(loaded.rig.neutral, loaded.rig.triangles, corrective, desc.fixed_vertices, 1.0, hint);
  // Every marker pulled towards a point 1 mm (0.1 rig units) off its neutral position, in a random direction.
  std::mt19937 rng(4);
  std::normal_distribution<double> normal;
  std::vector<oris::importer::PointConstraint> constraints;
  for (const auto& m : desc.markers) {
    Eigen::Vector3d x = Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k) x += m.weights[static_cast<size_t>(k)] * loaded.rig.neutral.row(m.vertices[static_cast<size_t>(k)]).transpose();
    const Eigen::Vector3d direction = Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
    constraints.push_back(oris::importer::point_constraint(m.vertices, m.weights, x + 0.1 * direction, 1.0));
  }
  ASSERT_GT(constraints.size(), 20u);
  const oris::importer::Vertices fast = solver.solve(loaded.rig.neutral, constraints);
  const oris::importer::Vertices direct = solver.solve_direct(loaded.rig.neutral, constraints);
  ASSERT_GT(direct.norm(), 1e-3);
  EXPECT_LT((fast - direct).norm() / direct.norm(), 1e-6);
  for (int v : desc.fixed_vertices) EXPECT_EQ(fast.row(v).cwiseAbs().maxCoeff(), 0.0) << "fixed vertex " << v;
}

}  // namespace
