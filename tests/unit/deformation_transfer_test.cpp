// Deformation transfer (deformation_transfer.h) on the procedural face and on small meshes whose answer
// is known without the code: the actor onto itself, affine and similarity maps, rotating the whole setup,
// anchors, threads, and a mismatched topology.
#include "oris/importer/retarget/deformation_transfer.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <thread>

#include "oris/importer/rig/creature_sculpt.h"
#include "oris/importer/core/input_error.h"
#include "oris/importer/rig/procedural_face.h"

using namespace oris::importer;

namespace {

using oris::importer::DeformationTransfer;
using oris::importer::Triangles;
using oris::importer::Vertices;

struct ProceduralActor {
  oris::importer::BlendshapeRig rig = oris::importer::make_procedural_face();
  oris::importer::RigDescription desc = oris::importer::annotate_procedural(rig);
};

const ProceduralActor& procedural() {
  static const ProceduralActor actor;
  return actor;
}

double max_row_distance(const Vertices& a, const Vertices& b) { return (a - b).rowwise().norm().maxCoeff(); }

// An n x n grid of unit squares in the plane z = 0, two triangles each (CCW seen from +Z).
struct Grid {
  Vertices vertices;
  Triangles triangles;
};
Grid flat_grid(int n) {
  Grid g;
  g.vertices.resize((n + 1) * (n + 1), 3);
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) g.vertices.row(j * (n + 1) + i) << i, j, 0.0;
  g.triangles.resize(2 * n * n, 3);
  int t = 0;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = j * (n + 1) + i, b = a + 1, c = a + n + 1, d = c + 1;
      g.triangles.row(t++) << a, b, d;
      g.triangles.row(t++) << a, d, c;
    }
  return g;
}

// Residual of pose - (M x + const) per triangle edge: zero when pose is M x plus one translation per component.
double affine_edge_residual(const Vertices& pose, const Eigen::Matrix3d& M, const Vertices& rest, const Triangles& F) {
  const Vertices mapped = rest * M.transpose();
  double worst = 0.0;
  for (Eigen::Index t = 0; t < F.rows(); ++t)
    for (int k = 0; k < 3; ++k) {
      const int a = F(t, k), b = F(t, (k + 1) % 3);
      const Eigen::Vector3d got = pose.row(b) - pose.row(a), want = mapped.row(b) - mapped.row(a);
      worst = std::max(worst, (got - want).norm());
    }
  return worst;
}

TEST(DeformationTransfer, TheActorOntoItselfReproducesEveryProceduralShape) {
  const auto& [rig, desc] = procedural();
  const DeformationTransfer transfer(rig.neutral, rig.neutral, rig.triangles, desc.fixed_vertices);
  const double tolerance = 1e-5 / rig.unit_m;  // 1e-5 m in rig units (cm)
  double worst = 0.0;
  for (int s = 0; s < rig.shape_count(); ++s) {
    const Vertices got = transfer.transfer_delta(rig.deltas[static_cast<size_t>(s)]);
    const double error = max_row_distance(got, rig.deltas[static_cast<size_t>(s)]);
    worst = std::max(worst, error);
    EXPECT_LT(error, tolerance) << rig.shape_names[static_cast<size_t>(s)];
  }
  RecordProperty("worst_self_retarget_error_m", oris::importer::message_number(worst * rig.unit_m));
}

TEST(DeformationTransfer, AnAffineMapOfAFlatActorIsTheSameMapOfAFlatCreature) {
  // In a plane every triangle's gradient is the map itself, so any creature in that plane gets M x + t.
  const Grid grid = flat_grid(8);
  Vertices creature = grid.vertices;  // an in-plane, non-linear resculpt
  for (Eigen::Index v = 0; v < creature.rows(); ++v) {
    const double x = grid.vertices(v, 0), y = grid.vertices(v, 1);
    creature(v, 0) = x + 0.3 * std::sin(0.7 * y);
    creature(v, 1) = 1.4 * y + 0.2 * std::cos(0.5 * x);
  }
  Eigen::Matrix3d M;
  M << 1.3, 0.2, 0.0, -0.1, 0.8, 0.0, 0.3, 0.1, 1.0;
  const Vertices actor_pose = grid.vertices * M.transpose();
  const DeformationTransfer transfer(grid.vertices, creature, grid.triangles, std::vector<int>{});
  const Vertices pose = transfer.transfer(actor_pose);
  EXPECT_LT(affine_edge_residual(pose, M, creature, grid.triangles), 1e-10);
  EXPECT_EQ(transfer.anchors(), std::vector<int>{0}) << "one component: one anchor, its smallest vertex";
}

TEST(DeformationTransfer, AScaledRotationOfTheActorIsTheSameOnTheCreature) {
  // A similarity s R maps Sumner-Popovic's fourth vertex too, so every gradient is s R.
  const auto& [rig, desc] = procedural();
  const oris::importer::CreatureSculpt creature = oris::importer::sculpt_wide_mouth(rig.neutral, desc, "procedural");
  const Eigen::Matrix3d M =
      1.2 * Eigen::AngleAxisd(0.4, Eigen::Vector3d(1.0, 2.0, -0.5).normalized()).toRotationMatrix();
  const Vertices actor_pose = (rig.neutral * M.transpose()).rowwise() + Eigen::RowVector3d(1.0, -2.0, 3.0);
  const DeformationTransfer transfer(rig.neutral, creature.neutral, rig.triangles, std::vector<int>{});
  const Vertices pose = transfer.transfer(actor_pose);
  EXPECT_LT(affine_edge_residual(pose, M, creature.neutral, rig.triangles), 1e-8);
}

TEST(DeformationTransfer, RotatingActorAndCreatureTogetherRotatesTheTransferredShapes) {
  // Gradients live in world space: a rigid motion of the creature alone does not rotate what the actor's
  // shapes do, but moving the actor and the creature by the same rotation (each with any translation)
  // rotates every transferred shape. The anchors' displacements rotate with the actor's.
  const auto& [rig, desc] = procedural();
  const oris::importer::CreatureSculpt creature = oris::importer::sculpt_wide_mouth(rig.neutral, desc, "procedural");
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.9, Eigen::Vector3d(0.3, -1.0, 0.4).normalized()).toRotationMatrix();
  const auto moved = [&](const Vertices& v, const Eigen::RowVector3d& t) -> Vertices {
    return (v * R.transpose()).rowwise() + t;
  };
  const DeformationTransfer original(rig.neutral, creature.neutral, rig.triangles, desc.fixed_vertices);
  const DeformationTransfer rotated(moved(rig.neutral, {4.0, 1.0, -2.0}), moved(creature.neutral, {-3.0, 5.0, 0.5}),
                                    rig.triangles, desc.fixed_vertices);
  for (const char* name : {"jawOpen", "mouthSmile_L", "mouthFunnel", "eyeBlink_R"}) {
    const int s = rig.find_shape(name);
    ASSERT_GE(s, 0) << name;
    const Vertices& delta = rig.deltas[static_cast<size_t>(s)];
    const Vertices want = original.transfer_delta(delta) * R.transpose();
    const Vertices got = rotated.transfer_delta(delta * R.transpose());
    ASSERT_GT(want.rowwise().norm().maxCoeff(), 0.05) << name << " moves the creature";
    EXPECT_LT(max_row_distance(got, want), 1e-8) << name;
  }
}

TEST(DeformationTransfer, AnchorsFollowTheActorsDisplacement) {
  const auto& [rig, desc] = procedural();
  const oris::importer::CreatureSculpt creature = oris::importer::sculpt_wide_mouth(rig.neutral, desc, "procedural");
  const std::vector<int> anchors = {desc.fixed_vertices[0], desc.fixed_vertices[5]};
  const DeformationTransfer transfer(rig.neutral, creature.neutral, rig.triangles, anchors);
  const Vertices actor_pose = rig.neutral + rig.deltas[static_cast<size_t>(rig.find_shape("jawOpen"))];
  Vertices pose_with_moved_anchor = actor_pose;
  pose_with_moved_anchor.row(anchors[0]) += Eigen::RowVector3d(0.5, -0.25, 0.125);
  const Vertices pose = transfer.transfer(pose_with_moved_anchor);
  for (int a : anchors)
    EXPECT_LT((pose.row(a) - (creature.neutral.row(a) + pose_with_moved_anchor.row(a) - rig.neutral.row(a))).norm(),
              1e-12)
        << a;
  for (int a : anchors) EXPECT_TRUE(std::binary_search(transfer.anchors().begin(), transfer.anchors().end(), a));
}

TEST(DeformationTransfer, ConcurrentTransfersAgreeWithOneThread) {
  const auto& [rig, desc] = procedural();
  const oris::importer::CreatureSculpt creature = oris::importer::sculpt_wide_mouth(rig.neutral, desc, "procedural");
  const DeformationTransfer transfer(rig.neutral, creature.neutral, rig.triangles, desc.fixed_vertices);
  const int shapes = 8;
  std::vector<Vertices> alone(shapes), together(shapes);
  for (int s = 0; s < shapes; ++s)
    alone[static_cast<size_t>(s)] = transfer.transfer_delta(rig.deltas[static_cast<size_t>(s)]);
  std::vector<std::thread> threads;
  for (int s = 0; s < shapes; ++s)
    threads.emplace_back(
        [&, s] { together[static_cast<size_t>(s)] = transfer.transfer_delta(rig.deltas[static_cast<size_t>(s)]); });
  for (auto& t : threads) t.join();
  for (int s = 0; s < shapes; ++s) EXPECT_EQ(alone[static_cast<size_t>(s)], together[static_cast<size_t>(s)]) << s;
}

TEST(DeformationTransfer, AMismatchedTopologyIsRefusedNamingBothFiles) {
  const Grid grid = flat_grid(3), other = flat_grid(4);
  const auto message_of = [](const auto& call) -> std::string {
    try {
      call();
    } catch (const oris::importer::InputError& e) {
      return e.what();
    }
    return "";
  };
  const std::string by_count = message_of([&] {
    oris::importer::require_shared_topology(static_cast<int>(grid.vertices.rows()), grid.triangles, "actor.glb",
                                  static_cast<int>(other.vertices.rows()), other.triangles, "creature.glb");
  });
  EXPECT_NE(by_count.find("actor.glb"), std::string::npos) << by_count;
  EXPECT_NE(by_count.find("creature.glb"), std::string::npos) << by_count;
  EXPECT_NE(by_count.find("16 vertices"), std::string::npos) << by_count;

  Triangles flipped = grid.triangles;
  std::swap(flipped(5, 1), flipped(5, 2));
  const std::string by_triangle = message_of([&] {
    oris::importer::require_shared_topology(static_cast<int>(grid.vertices.rows()), grid.triangles, "actor.glb",
                                  static_cast<int>(grid.vertices.rows()), flipped, "creature.glb");
  });
  EXPECT_NE(by_triangle.find("actor.glb"), std::string::npos) << by_triangle;
  EXPECT_NE(by_triangle.find("creature.glb"), std::string::npos) << by_triangle;
  EXPECT_NE(by_triangle.find("triangles[5]"), std::string::npos) << by_triangle;

  EXPECT_EQ(message_of([&] {
              oris::importer::require_shared_topology(static_cast<int>(grid.vertices.rows()), grid.triangles, "actor.glb",
                                            static_cast<int>(grid.vertices.rows()), grid.triangles, "creature.glb");
            }),
            "");
  EXPECT_THROW(DeformationTransfer(grid.vertices, other.vertices, grid.triangles, std::vector<int>{}),
               oris::importer::InputError);
}

}  // namespace
