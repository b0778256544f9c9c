// The wide-mouth creature sculpt (creature_sculpt.h) on the procedural face: the mouth found from the
// rig description, the measured corner ratio, a warp that folds no triangle, and bad descriptions.
#include "oris/importer/rig/creature_sculpt.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "oris/importer/core/input_error.h"
#include "oris/importer/rig/procedural_face.h"

using namespace oris::importer;

namespace {

// The procedural face's lip edge (mouth ring 9, where the lips meet at rest) is candidate 3 of its lip
// contours (rings 6..11), and its mouth is 5 cm wide corner to corner (procedural_face_layout.h).
constexpr int kLipEdgeCandidate = 3;

TEST(CreatureSculpt, FindsTheProceduralMouthAtTheLipEdge) {
  const oris::importer::BlendshapeRig rig = oris::importer::make_procedural_face();
  const oris::importer::RigDescription desc = oris::importer::annotate_procedural(rig);
  const oris::importer::MouthCorners mouth = oris::importer::find_mouth_corners(rig.neutral, desc, "face.rig.json");
  EXPECT_EQ(mouth.candidate, kLipEdgeCandidate);
  const std::vector<int>& chain = desc.contours.at("lip_upper").candidates[kLipEdgeCandidate].vertices;
  EXPECT_EQ(mouth.minus_x, chain.front());
  EXPECT_EQ(mouth.plus_x, chain.back());
  EXPECT_LT(rig.neutral(mouth.minus_x, 0), rig.neutral(mouth.plus_x, 0));
  EXPECT_NEAR(mouth.distance, 5.0, 0.05);
}

TEST(CreatureSculpt, WideMouthMeetsTheRatioAndFoldsNothing) {
  const oris::importer::BlendshapeRig rig = oris::importer::make_procedural_face();
  const oris::importer::RigDescription desc = oris::importer::annotate_procedural(rig);
  for (double wanted : {1.3, 1.6}) {
    oris::importer::WideMouthOptions options;
    options.mouth_ratio = wanted;
    const oris::importer::CreatureSculpt sculpt = oris::importer::sculpt_wide_mouth(rig.neutral, desc, "face.rig.json", options);
    const oris::importer::MouthCorners& mouth = sculpt.actor_mouth;
    const double measured = (sculpt.neutral.row(mouth.plus_x) - sculpt.neutral.row(mouth.minus_x)).norm() /
                            (rig.neutral.row(mouth.plus_x) - rig.neutral.row(mouth.minus_x)).norm();
    EXPECT_NEAR(measured, wanted, 1e-6);
    EXPECT_NEAR(sculpt.mouth_ratio, measured, 1e-12);
    // No triangle turns over: each keeps its normal within 90 degrees of the actor's.
    int turned = 0;
    for (Eigen::Index t = 0; t < rig.triangles.rows(); ++t) {
      const auto normal = [&](const oris::importer::Vertices& V) {
        const Eigen::Vector3d a = V.row(rig.triangles(t, 0)), b = V.row(rig.triangles(t, 1)),
                              c = V.row(rig.triangles(t, 2));
        return Eigen::Vector3d((b - a).cross(c - a));
      };
      if (normal(rig.neutral).dot(normal(sculpt.neutral)) <= 0.0) ++turned;
    }
    EXPECT_EQ(turned, 0) << "ratio " << wanted;
    // The warp of a vertex is the sculpted vertex (corneas are moved with the same warp).
    EXPECT_LT(
        (sculpt.warp.apply(Eigen::Vector3d(rig.neutral.row(100))) - Eigen::Vector3d(sculpt.neutral.row(100))).norm(),
        1e-12);
  }
}

TEST(CreatureSculpt, RefusesADescriptionWithoutLips) {
  const oris::importer::BlendshapeRig rig = oris::importer::make_procedural_face();
  oris::importer::RigDescription desc = oris::importer::annotate_procedural(rig);
  desc.contours.erase("lip_lower");
  try {
    oris::importer::sculpt_wide_mouth(rig.neutral, desc, "face.rig.json");
    FAIL() << "expected InputError";
  } catch (const oris::importer::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("face.rig.json"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("lip_lower"), std::string::npos) << e.what();
  }
}

}  // namespace
