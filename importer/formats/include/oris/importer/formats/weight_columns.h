// Mapping the columns of a weights CSV onto a rig's shapes (`oris synth --weights`).
//
// A column drives the shape of the same name; an ARKit name without a side drives both sides when the
// rig splits it (ICT-FaceKit has browInnerUp_L/_R and cheekPuff_L/_R for ARKit's browInnerUp and
// cheekPuff). Columns that drive nothing are reported; shapes no column drives stay at 0. Pure
// functions, no errors.
#pragma once

#include <string>
#include <vector>

#include "oris/importer/formats/blendshape_rig.h"
#include "oris/importer/formats/weights_table.h"

namespace oris::importer {

struct WeightColumnMap {
  std::vector<std::vector<int>> shapes_of_column;  // per CSV column: the rig shapes it drives
  std::vector<std::string> unknown_columns;        // columns that drive no shape
  std::vector<std::string> undriven_shapes;        // rig shapes no column drives (kept at 0)
};

WeightColumnMap map_weight_columns(const std::vector<std::string>& columns, const BlendshapeRig& rig);

// Rig weights (frames x #S) from a weights table through `map`.
Eigen::MatrixXd rig_weights_from_table(const WeightsTable& table, const WeightColumnMap& map, int shape_count);

}  // namespace oris::importer
