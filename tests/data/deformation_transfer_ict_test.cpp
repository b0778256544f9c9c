// Deformation transfer on ICT-FaceKit (26,719 vertices, 53 shapes, several mesh parts): the actor onto
// itself reproduces every shape to 1e-5 m; the wide-mouth creature is deterministic, 1.5-1.7x wider corner
// to corner, and its transferred shapes are finite and of a sane size.
#include <gtest/gtest.h>

#include "oris/importer/rig/creature_sculpt.h"
#include "oris/importer/retarget/deformation_transfer.h"
#include "oris/importer/core/input_error.h"
#include "oris/importer/formats/load_rig.h"
#include "oris/importer/formats/rig_description_io.h"
#include "test_data.h"

using namespace oris::importer;

namespace {

// ICT's lip candidates start with the mouth opening itself, the inner edge of the lips
// (ict_annotation.cpp: rings in the order 0, -1, +1, ...).
constexpr size_t kIctMouthOpeningCandidate = 0;

const oris::importer::LoadedRig& ict() {
  static const oris::importer::LoadedRig loaded = oris::importer::load_rig(oris::test::build_data_dir() + "/ict/ict.rig.json");
  return loaded;
}

double max_row_distance(const oris::importer::Vertices& a, const oris::importer::Vertices& b) {
  return (a - b).rowwise().norm().maxCoeff();
}

TEST(DeformationTransferIct, TheActorOntoItselfReproducesEveryShape) {
  ORIS_REQUIRE_PATH(oris::test::build_data_dir() + "/ict/ict.rig.json");
  const oris::importer::BlendshapeRig& rig = ict().rig;
  ASSERT_EQ(rig.vertex_count(), 26719);
  ASSERT_EQ(rig.shape_count(), 53);
  const oris::importer::DeformationTransfer transfer(rig.neutral, rig.neutral, rig.triangles, ict().description.fixed_vertices);
  const double tolerance = 1e-5 / rig.unit_m;  // 1e-5 m in rig units
  double worst = 0.0;
  for (int s = 0; s < rig.shape_count(); ++s) {
    const double error = max_row_distance(transfer.transfer_delta(rig.deltas[static_cast<size_t>(s)]),
                                          rig.deltas[static_cast<size_t>(s)]);
    worst = std::max(worst, error);
    EXPECT_LT(error, tolerance) << rig.shape_names[static_cast<size_t>(s)];
  }
  RecordProperty("worst_self_retarget_error_m", oris::importer::message_number(worst * rig.unit_m));
}

TEST(DeformationTransferIct, WideMouthCreature) {
  ORIS_REQUIRE_PATH(oris::test::build_data_dir() + "/ict/ict.rig.json");
  const oris::importer::BlendshapeRig& actor = ict().rig;
  const oris::importer::RigDescription& desc = ict().description;
  const oris::importer::CreatureSculpt sculpt = oris::importer::sculpt_wide_mouth(actor.neutral, desc, "ict.rig.json");
  const oris::importer::CreatureSculpt again = oris::importer::sculpt_wide_mouth(actor.neutral, desc, "ict.rig.json");
  EXPECT_EQ(sculpt.neutral, again.neutral) << "deterministic";

  const std::vector<int>& lip = desc.contours.at("lip_upper").candidates.at(kIctMouthOpeningCandidate).vertices;
  const double ratio = (sculpt.neutral.row(lip.back()) - sculpt.neutral.row(lip.front())).norm() /
                       (actor.neutral.row(lip.back()) - actor.neutral.row(lip.front())).norm();
  EXPECT_GE(ratio, 1.5);
  EXPECT_LE(ratio, 1.7);
  RecordProperty("mouth_corner_ratio", oris::importer::message_number(ratio));
  for (const auto& candidate : desc.contours.at("lip_upper").candidates) {  // every lip line widens alike
    const std::vector<int>& chain = candidate.vertices;
    const double r = (sculpt.neutral.row(chain.back()) - sculpt.neutral.row(chain.front())).norm() /
                     (actor.neutral.row(chain.back()) - actor.neutral.row(chain.front())).norm();
    EXPECT_GE(r, 1.5);
    EXPECT_LE(r, 1.7);
  }
  // The eyeballs (ICT vertices 21451..24590) are out of the warp's reach: the corneas stay valid.
  for (int v = 21451; v <= 24590; ++v) ASSERT_EQ(sculpt.neutral.row(v), actor.neutral.row(v)) << v;

  const oris::importer::BlendshapeRig creature = oris::importer::transfer_blendshapes(actor, sculpt.neutral, desc.fixed_vertices);
  ASSERT_EQ(creature.shape_count(), actor.shape_count());
  for (int s = 0; s < actor.shape_count(); ++s) {
    const oris::importer::Vertices& a = actor.deltas[static_cast<size_t>(s)];
    const oris::importer::Vertices& c = creature.deltas[static_cast<size_t>(s)];
    ASSERT_TRUE(c.allFinite()) << actor.shape_names[static_cast<size_t>(s)];
    const double actor_max = a.rowwise().norm().maxCoeff(), creature_max = c.rowwise().norm().maxCoeff();
    EXPECT_LE(creature_max, 2.5 * actor_max + 1e-4) << actor.shape_names[static_cast<size_t>(s)];
    if (actor_max > 0.05) {
      EXPECT_GE(creature_max, 0.3 * actor_max) << actor.shape_names[static_cast<size_t>(s)];
    }
  }
  // The same transfer twice gives the same numbers.
  const int jaw = actor.find_shape("jawOpen");
  ASSERT_GE(jaw, 0);
  const oris::importer::DeformationTransfer transfer(actor.neutral, sculpt.neutral, actor.triangles, desc.fixed_vertices);
  EXPECT_EQ(transfer.transfer_delta(actor.deltas[static_cast<size_t>(jaw)]), creature.deltas[static_cast<size_t>(jaw)]);
}

}  // namespace
