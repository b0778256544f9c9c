// `oris rig procedural --out RIG.glb` and `oris rig annotate RIG.glb --preset procedural`, run as a farm
// script would: the written rig is the procedural face, the written description is its annotation.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "oris/importer/rig/procedural_face.h"
#include "oris/importer/formats/rig_description_io.h"
#include "oris/importer/formats/rig_gltf_io.h"
#include "run_oris.h"

using namespace oris::importer;

namespace {

using oris::test::run_oris;

TEST(CliRigProcedural, WritesTheProceduralFaceAndItsDescription) {
  const auto dir = oris::test::fresh_temp_dir("rig_procedural");
  const std::string glb = (dir / "face.glb").string(), desc_path = (dir / "face.rig.json").string();
  const auto made = run_oris({"rig", "procedural", "--out", glb});
  ASSERT_EQ(made.exit_code, 0) << made.err;
  ASSERT_TRUE(std::filesystem::exists(glb));

  const oris::importer::BlendshapeRig expected = oris::importer::make_procedural_face();
  const oris::importer::BlendshapeRig loaded = oris::importer::load_rig_gltf(glb);
  ASSERT_EQ(loaded.vertex_count(), expected.vertex_count());
  EXPECT_EQ(loaded.shape_names, expected.shape_names);
  EXPECT_EQ(loaded.triangles.rows(), expected.triangles.rows());
  EXPECT_DOUBLE_EQ(loaded.unit_m, 0.01);
  EXPECT_LT((loaded.neutral - expected.neutral).cwiseAbs().maxCoeff(), 1e-5);  // float32 in the file
  for (size_t s = 0; s < expected.deltas.size(); ++s)
    EXPECT_LT((loaded.deltas[s] - expected.deltas[s]).cwiseAbs().maxCoeff(), 1e-5) << expected.shape_names[s];

  const auto annotated = run_oris({"rig", "annotate", glb, "--preset", "procedural", "--out", desc_path});
  ASSERT_EQ(annotated.exit_code, 0) << annotated.err;
  const oris::importer::RigDescription desc = oris::importer::read_rig_description(desc_path);
  const oris::importer::RigDescription direct = oris::importer::annotate_procedural(expected);
  EXPECT_EQ(desc.markers.size(), direct.markers.size());
  EXPECT_EQ(desc.contours.size(), 6u);
  EXPECT_EQ(desc.eyes.size(), 2u);
  EXPECT_EQ(desc.mesh, "face.glb");
  EXPECT_DOUBLE_EQ(desc.unit_m, 0.01);
  std::filesystem::remove_all(dir);
}

TEST(CliRigProcedural, AnnotateRejectsAnotherRig) {
  const auto dir = oris::test::fresh_temp_dir("rig_procedural_other");
  oris::importer::BlendshapeRig other = oris::importer::make_procedural_face();
  other.neutral(10, 0) += 0.5;
  const std::string glb = (dir / "other.glb").string(), out = (dir / "other.rig.json").string();
  oris::importer::save_rig_glb(other, glb);
  const auto run = run_oris({"rig", "annotate", glb, "--preset", "procedural", "--out", out});
  EXPECT_EQ(run.exit_code, 1) << run.err;
  EXPECT_NE(run.err.find("procedural"), std::string::npos) << run.err;
  EXPECT_FALSE(std::filesystem::exists(out)) << "no partial output";
  std::filesystem::remove_all(dir);
}

TEST(CliRigProcedural, UsageErrors) {
  EXPECT_EQ(run_oris({"rig", "procedural"}).exit_code, 2) << "--out is required";
  EXPECT_EQ(run_oris({"rig", "procedural", "--out", "x.glb", "--bogus"}).exit_code, 2);
  const auto help = run_oris({"rig", "procedural", "--help"});
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("--out"), std::string::npos);
}

}  // namespace
