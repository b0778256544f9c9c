// PointCache: the PC2 vertex cache (spec/formats.md), every frame's mesh, always in metres.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace oris::importer {

struct PointCache {
  int point_count = 0;
  float start_frame = 0.0f;   // the capture's first frame number
  float sample_rate = 1.0f;   // frames between samples
  int sample_count = 0;
  std::vector<float> positions;  // sample_count x point_count x 3, metres, x y z

  const float* sample(int s) const { return positions.data() + static_cast<size_t>(s) * point_count * 3; }
  float* sample(int s) { return positions.data() + static_cast<size_t>(s) * point_count * 3; }
};

}  // namespace oris::importer
