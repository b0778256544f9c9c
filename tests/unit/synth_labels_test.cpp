// Face labels of the procedural rig, checked against its geometry.
#include <gtest/gtest.h>

#include "oris/importer/core/input_error.h"
#include "oris/importer/rig/procedural_face.h"
#include "oris/synth/synth_labels.h"

namespace {

using namespace oris;
using namespace oris::importer;
using namespace oris::synth;
using render::FaceLabel;

TEST(SynthLabels, ProceduralFaceParts) {
  const BlendshapeRig rig = make_procedural_face();
  const RigDescription desc = annotate_procedural(rig);
  const FaceLabeling l = label_face(rig, desc, "procedural");
  EXPECT_EQ(l.preset, "procedural");
  ASSERT_EQ(l.labels.size(), static_cast<Eigen::Index>(rig.triangles.rows()));
  std::map<int, int> count;
  std::map<int, double> mean_y;
  for (int t = 0; t < rig.triangles.rows(); ++t) {
    const int label = l.labels[t];
    const Eigen::Vector3d c = (rig.neutral.row(rig.triangles(t, 0)) + rig.neutral.row(rig.triangles(t, 1)) +
                               rig.neutral.row(rig.triangles(t, 2))).transpose() / 3.0;
    ++count[label];
    mean_y[label] += c.y();
    if (label == render::label_value(FaceLabel::eyeball)) {
      // On one of the corneas' spheres (the procedural eyeball is a sphere of the cornea's radius).
      double best = 1e30;
      for (const auto& [side, cornea] : desc.eyes)
        for (int k = 0; k < 3; ++k)
          best = std::min(best, std::abs((rig.neutral.row(rig.triangles(t, k)).transpose() - cornea.center).norm() - cornea.radius));
      EXPECT_LT(best, 1e-6);
    }
    if (label == render::label_value(FaceLabel::upper_lid) || label == render::label_value(FaceLabel::lower_lid)) {
      double best = 1e30;
      for (const auto& [side, cornea] : desc.eyes) best = std::min(best, (c - cornea.center).norm());
      EXPECT_LT(best, 2.5);  // cm: around an eye
    }
  }
  for (FaceLabel f : {FaceLabel::skin, FaceLabel::upper_lip, FaceLabel::lower_lip, FaceLabel::upper_lid,
                      FaceLabel::lower_lid, FaceLabel::eyeball, FaceLabel::mouth_interior})
    EXPECT_GT(count[render::label_value(f)], 20) << static_cast<int>(f);
  auto mean = [&](FaceLabel f) { return mean_y[render::label_value(f)] / count[render::label_value(f)]; };
  EXPECT_GT(mean(FaceLabel::upper_lip), mean(FaceLabel::lower_lip));
  EXPECT_GT(mean(FaceLabel::upper_lid), mean(FaceLabel::lower_lid));
  EXPECT_GT(mean(FaceLabel::upper_lid), mean(FaceLabel::upper_lip));
  // Nothing is left out of the render on the procedural face.
  EXPECT_EQ(l.rendered.rows(), rig.triangles.rows());
  // Outline ends: corners at -X and +X, the middle between them.
  for (const char* c : {"lip_upper", "lip_lower", "lid_upper_L", "lid_lower_L", "lid_upper_R", "lid_lower_R"}) {
    ASSERT_TRUE(l.outlines.count(c)) << c;
    const OutlineEnds& e = l.outlines.at(c);
    EXPECT_LT(rig.neutral(e.corner_minus_x, 0), rig.neutral(e.corner_plus_x, 0)) << c;
  }
  const OutlineEnds& lip = l.outlines.at("lip_upper");
  EXPECT_NEAR(rig.neutral(lip.middle, 0), 0.0, 1e-6);
  EXPECT_NEAR(rig.neutral(lip.corner_minus_x, 0), -rig.neutral(lip.corner_plus_x, 0), 1e-6);
}

TEST(SynthLabels, AnUnknownRigIsAnInputError) {
  BlendshapeRig rig;
  rig.neutral.resize(3, 3);
  rig.neutral << 0, 0, 0, 1, 0, 0, 0, 1, 0;
  rig.triangles.resize(1, 3);
  rig.triangles << 0, 1, 2;
  try {
    label_face(rig, RigDescription{}, "tiny.rig.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "tiny.rig.json");
    EXPECT_EQ(e.path(), "mesh");
  }
}

}  // namespace
