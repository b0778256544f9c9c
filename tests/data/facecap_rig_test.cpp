// facecap (three.js's Face Cap head): the decoded glb loads as a 52-shape ARKit rig; the original,
// which needs EXT_meshopt_compression, is refused with a clear error.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "oris/importer/core/input_error.h"
#include "oris/importer/formats/rig_gltf_io.h"
#include "test_data.h"

using namespace oris::importer;

namespace {

std::string decoded_path() { return oris::test::shared_data_dir() + "/facecap/derived/facecap_decoded_notexture.glb"; }

// The 52 ARKit names in facecap's order, as /work/shared/data/facecap/SOURCE.txt lists them.
std::vector<std::string> arkit_names() {
  std::vector<std::string> names;
  for (const std::string n : {"browInnerUp",      "browDown_L/R",     "browOuterUp_L/R",    "eyeLookUp_L/R",
                              "eyeLookDown_L/R",  "eyeLookIn_L/R",    "eyeLookOut_L/R",     "eyeBlink_L/R",
                              "eyeSquint_L/R",    "eyeWide_L/R",      "cheekPuff",          "cheekSquint_L/R",
                              "noseSneer_L/R",    "jawOpen",          "jawForward",         "jawLeft",
                              "jawRight",         "mouthFunnel",      "mouthPucker",        "mouthLeft",
                              "mouthRight",       "mouthRollUpper",   "mouthRollLower",     "mouthShrugUpper",
                              "mouthShrugLower",  "mouthClose",       "mouthSmile_L/R",     "mouthFrown_L/R",
                              "mouthDimple_L/R",  "mouthUpperUp_L/R", "mouthLowerDown_L/R", "mouthPress_L/R",
                              "mouthStretch_L/R", "tongueOut"}) {
    if (n.size() > 4 && n.substr(n.size() - 4) == "_L/R") {
      names.push_back(n.substr(0, n.size() - 4) + "_L");
      names.push_back(n.substr(0, n.size() - 4) + "_R");
    } else {
      names.push_back(n);
    }
  }
  return names;
}

TEST(FacecapRig, HeadLoadsWithTheArkitTargets) {
  ORIS_REQUIRE_PATH(decoded_path());
  const oris::importer::BlendshapeRig rig = oris::importer::load_rig_gltf(decoded_path(), "head");
  EXPECT_EQ(rig.vertex_count(), 2694);
  EXPECT_EQ(rig.triangles.rows(), 5032);
  ASSERT_EQ(rig.shape_count(), 52);
  EXPECT_EQ(rig.shape_names, arkit_names());
  EXPECT_EQ(rig.deltas[static_cast<size_t>(rig.find_shape("tongueOut"))].squaredNorm(), 0.0);
  EXPECT_GT(rig.deltas[static_cast<size_t>(rig.find_shape("jawOpen"))].squaredNorm(), 0.0);
  EXPECT_GT(rig.deltas[static_cast<size_t>(rig.find_shape("eyeBlink_L"))].squaredNorm(), 0.0);
  EXPECT_DOUBLE_EQ(rig.unit_m, 1.0);  // no oris_unit_m: glTF's default
  EXPECT_GE(rig.triangles.minCoeff(), 0);
  EXPECT_LT(rig.triangles.maxCoeff(), 2694);
}

TEST(FacecapRig, WithoutANameTheOnlyMeshWithTargetsIsPicked) {
  ORIS_REQUIRE_PATH(decoded_path());
  const oris::importer::BlendshapeRig rig = oris::importer::load_rig_gltf(decoded_path());
  EXPECT_EQ(rig.vertex_count(), 2694);
  EXPECT_EQ(rig.shape_count(), 52);
  // The rigid meshes load by their node names too (530 vertices per eye, SOURCE.txt).
  EXPECT_EQ(oris::importer::load_rig_gltf(decoded_path(), "eyeLeft").vertex_count(), 530);
  EXPECT_EQ(oris::importer::load_rig_gltf(decoded_path(), "eyeLeft").shape_count(), 0);
}

TEST(FacecapRig, UnknownMeshNameListsTheMeshes) {
  ORIS_REQUIRE_PATH(decoded_path());
  try {
    oris::importer::load_rig_gltf(decoded_path(), "face");
    FAIL() << "expected an InputError";
  } catch (const oris::importer::InputError& e) {
    EXPECT_EQ(e.file(), decoded_path());
    EXPECT_EQ(e.path(), "meshes");
    EXPECT_NE(e.expected().find("'head'"), std::string::npos) << e.what();
  }
}

TEST(FacecapRig, OriginalWithMeshoptCompressionIsRefusedClearly) {
  const std::string path = oris::test::shared_data_dir() + "/facecap/facecap.glb";
  ORIS_REQUIRE_PATH(path);
  try {
    oris::importer::load_rig_gltf(path, "head");
    FAIL() << "expected an InputError";
  } catch (const oris::importer::InputError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.path(), "extensionsRequired");
    EXPECT_NE(e.expected().find("unsupported required extension"), std::string::npos) << e.what();
    EXPECT_NE(e.expected().find("EXT_meshopt_compression"), std::string::npos) << e.what();
  }
}

}  // namespace
