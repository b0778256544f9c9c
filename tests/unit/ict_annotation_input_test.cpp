// annotate_ict refuses rigs that are not ICT-FaceKit (the data tests run it on the real rig).
#include "oris/importer/rig/ict_annotation.h"

#include <gtest/gtest.h>

#include "oris/importer/core/input_error.h"

using namespace oris::importer;

namespace {

TEST(IctAnnotationInput, RejectsTheWrongVertexCount) {
  oris::importer::BlendshapeRig rig;
  rig.neutral = oris::importer::Vertices::Zero(4, 3);
  rig.triangles.resize(1, 3);
  rig.triangles << 0, 1, 2;
  try {
    oris::importer::annotate_ict(rig);
    FAIL() << "no InputError";
  } catch (const oris::importer::InputError& e) {
    EXPECT_EQ(e.path(), "neutral");
    EXPECT_NE(e.expected().find("26719"), std::string::npos) << e.what();
  }
}

TEST(IctAnnotationInput, RejectsIctSizedMeshesWithoutItsOpenings) {
  oris::importer::BlendshapeRig rig;
  rig.neutral = oris::importer::Vertices::Random(26719, 3);
  rig.triangles.resize(2, 3);
  rig.triangles << 0, 1, 2, 2, 1, 3;  // one quad: a single boundary loop on the "face"
  EXPECT_THROW(oris::importer::annotate_ict(rig), oris::importer::InputError);
  rig.triangles(0, 0) = 26719;  // out of range
  EXPECT_THROW(oris::importer::annotate_ict(rig), oris::importer::InputError);
}

}  // namespace
