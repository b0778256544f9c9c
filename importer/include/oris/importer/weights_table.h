// WeightsTable: a weights CSV (spec/formats.md): header `frame,<shape names...>`, one row per frame.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace oris {

struct WeightsTable {
  std::vector<std::string> names;  // column names after `frame`
  std::vector<int> frames;         // one per row, strictly increasing
  Eigen::MatrixXd values;          // frames.size() x names.size()
};

}  // namespace oris
