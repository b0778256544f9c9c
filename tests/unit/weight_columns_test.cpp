#include "oris/importer/formats/weight_columns.h"

#include <gtest/gtest.h>

using namespace oris::importer;

namespace {

oris::importer::BlendshapeRig rig_with_shapes(std::vector<std::string> names) {
  oris::importer::BlendshapeRig rig;
  rig.neutral = oris::importer::Vertices::Zero(1, 3);
  rig.shape_names = std::move(names);
  rig.deltas.assign(rig.shape_names.size(), oris::importer::Vertices::Zero(1, 3));
  return rig;
}

TEST(WeightColumns, ExactNamesSplitSidesUnknownAndUndriven) {
  const oris::importer::BlendshapeRig rig = rig_with_shapes({"browInnerUp_L", "browInnerUp_R", "jawOpen", "eyeBlink_L", "extra"});
  const oris::importer::WeightColumnMap map = oris::importer::map_weight_columns({"jawOpen", "browInnerUp", "eyeBlink_L", "tongueOut"}, rig);
  ASSERT_EQ(map.shapes_of_column.size(), 4u);
  EXPECT_EQ(map.shapes_of_column[0], (std::vector<int>{2}));
  EXPECT_EQ(map.shapes_of_column[1], (std::vector<int>{0, 1}));
  EXPECT_EQ(map.shapes_of_column[2], (std::vector<int>{3}));
  EXPECT_TRUE(map.shapes_of_column[3].empty());
  EXPECT_EQ(map.unknown_columns, (std::vector<std::string>{"tongueOut"}));
  EXPECT_EQ(map.undriven_shapes, (std::vector<std::string>{"extra"}));

  oris::importer::WeightsTable table;
  table.names = {"jawOpen", "browInnerUp", "eyeBlink_L", "tongueOut"};
  table.frames = {0, 1};
  table.values.resize(2, 4);
  table.values << 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8;
  const Eigen::MatrixXd w = oris::importer::rig_weights_from_table(table, map, rig.shape_count());
  ASSERT_EQ(w.rows(), 2);
  ASSERT_EQ(w.cols(), 5);
  EXPECT_DOUBLE_EQ(w(1, 0), 0.6);  // browInnerUp_L from browInnerUp
  EXPECT_DOUBLE_EQ(w(1, 1), 0.6);  // browInnerUp_R from browInnerUp
  EXPECT_DOUBLE_EQ(w(0, 2), 0.1);
  EXPECT_DOUBLE_EQ(w(1, 3), 0.7);
  EXPECT_DOUBLE_EQ(w(0, 4), 0.0);  // undriven stays 0
}

TEST(WeightColumns, ExactNameWinsOverSplitSides) {
  const oris::importer::BlendshapeRig rig = rig_with_shapes({"cheekPuff", "cheekPuff_L", "cheekPuff_R"});
  const oris::importer::WeightColumnMap map = oris::importer::map_weight_columns({"cheekPuff"}, rig);
  EXPECT_EQ(map.shapes_of_column[0], (std::vector<int>{0}));
  EXPECT_EQ(map.undriven_shapes, (std::vector<std::string>{"cheekPuff_L", "cheekPuff_R"}));
}

}  // namespace
