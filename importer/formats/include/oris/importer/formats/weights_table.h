// WeightsTable: a weights CSV (spec/formats.md): header `frame,<shape names...>`, one row per frame.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace oris::importer {

// The largest |weight| an input may hold (a weights CSV for synth, an override's value and amount):
// weights are about 0..1 and override layers multiply, so past this a value is a mistake that would
// only show later, as a mesh of non-finite size.
inline constexpr double kMaxWeightMagnitude = 1000.0;

struct WeightsTable {
  std::vector<std::string> names;  // column names after `frame`
  std::vector<int> frames;         // one per row, strictly increasing
  Eigen::MatrixXd values;          // frames.size() x names.size()
};

}  // namespace oris::importer
