// The interchange readers on real files from ../shared/data.
#include <gtest/gtest.h>

#include <cmath>

#include "oris/importer/formats/load_rig.h"
#include "oris/importer/formats/rig_description_io.h"
#include "oris/importer/formats/weights_csv_io.h"
#include "test_data.h"

using namespace oris::importer;

namespace {

// facecap's solved ARKit weights, one row per frame (CRLF line ends).
TEST(FormatsData, ReadsFacecapWeightsCsv) {
  const std::string path = oris::test::shared_data_dir() + "/facecap/derived/facecap_weights_frames.csv";
  ORIS_REQUIRE_PATH(path);
  const oris::importer::WeightsTable t = oris::importer::read_weights_csv(path);
  ASSERT_EQ(t.frames.size(), 335u);
  ASSERT_EQ(t.names.size(), 52u);  // the 52 ARKit blendshapes
  EXPECT_EQ(t.names.front(), "browInnerUp");
  EXPECT_EQ(t.names[13], "eyeBlink_L");
  for (size_t r = 0; r < t.frames.size(); ++r) EXPECT_EQ(t.frames[r], static_cast<int>(r));
  EXPECT_EQ(t.values.rows(), 335);
  EXPECT_EQ(t.values.cols(), 52);
  // ARKit weights lie in [0, 1].
  EXPECT_GE(t.values.minCoeff(), 0.0);
  EXPECT_LE(t.values.maxCoeff(), 1.0);
}

// The ICT-FaceKit rig description of the data fixtures (`oris rig annotate --preset ict`), with its mesh.
TEST(FormatsData, LoadsIctRigDescriptionWithItsMesh) {
  const std::string path = oris::test::build_data_dir() + "/ict/ict.rig.json";
  ORIS_REQUIRE_PATH(path);
  const oris::importer::LoadedRig loaded = oris::importer::load_rig(path);
  EXPECT_EQ(loaded.rig.vertex_count(), 26719);
  EXPECT_EQ(loaded.rig.shape_count(), 53);
  EXPECT_EQ(loaded.rig.unit_m, 0.01);  // ICT-FaceKit is in centimetres
  EXPECT_EQ(loaded.description.contours.size(), 6u);
  EXPECT_EQ(loaded.description.eyes.size(), 2u);
  EXPECT_FALSE(loaded.description.markers.empty());
}

}  // namespace
