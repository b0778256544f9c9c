#include "oris/importer/formats/weight_columns.h"

namespace oris::importer {

WeightColumnMap map_weight_columns(const std::vector<std::string>& columns, const BlendshapeRig& rig) {
  WeightColumnMap map;
  std::vector<bool> driven(static_cast<size_t>(rig.shape_count()), false);
  for (const std::string& column : columns) {
    std::vector<int> shapes;
    if (int s = rig.find_shape(column); s >= 0) {
      shapes.push_back(s);
    } else {
      for (const char* side : {"_L", "_R"})
        if (int sided = rig.find_shape(column + side); sided >= 0) shapes.push_back(sided);
    }
    if (shapes.empty()) map.unknown_columns.push_back(column);
    for (int s : shapes) driven[static_cast<size_t>(s)] = true;
    map.shapes_of_column.push_back(std::move(shapes));
  }
  for (int s = 0; s < rig.shape_count(); ++s)
    if (!driven[static_cast<size_t>(s)]) map.undriven_shapes.push_back(rig.shape_names[static_cast<size_t>(s)]);
  return map;
}

Eigen::MatrixXd rig_weights_from_table(const WeightsTable& table, const WeightColumnMap& map, int shape_count) {
  Eigen::MatrixXd w = Eigen::MatrixXd::Zero(table.values.rows(), shape_count);
  for (size_t c = 0; c < map.shapes_of_column.size(); ++c)
    for (int s : map.shapes_of_column[c]) w.col(s) = table.values.col(static_cast<Eigen::Index>(c));
  return w;
}

}  // namespace oris::importer
