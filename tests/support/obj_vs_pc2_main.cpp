// oris_obj_vs_pc2 OBJ PC2 FRAME TOLERANCE_M: the largest distance (metres) between the OBJ's `v` lines
// and sample FRAME - start_frame of the PC2 (same vertex count and order); exit 0 when it is at most
// TOLERANCE_M, 1 when larger or the files disagree in size. For sdk.engine_minimal.
#include <cmath>
#include <cstdio>
#include <exception>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "oris/importer/formats/point_cache_io.h"

using namespace oris::importer;

int main(int argc, char** argv) {
  if (argc != 5) {
    std::fprintf(stderr, "usage: oris_obj_vs_pc2 OBJ PC2 FRAME TOLERANCE_M\n");
    return 2;
  }
  try {
    std::vector<double> obj;  // #V x 3, metres
    std::ifstream in(argv[1]);
    if (!in) throw std::runtime_error(std::string(argv[1]) + ": cannot open");
    for (std::string line; std::getline(in, line);) {
      if (line.rfind("v ", 0) != 0) continue;
      std::istringstream fields(line.substr(2));
      double x, y, z;
      if (!(fields >> x >> y >> z)) throw std::runtime_error(std::string(argv[1]) + ": bad line " + line);
      obj.insert(obj.end(), {x, y, z});
    }
    const oris::importer::PointCache cache = oris::importer::read_point_cache(argv[2]);
    const int sample = std::stoi(argv[3]) - static_cast<int>(std::lround(cache.start_frame));
    if (sample < 0 || sample >= cache.sample_count)
      throw std::runtime_error("frame " + std::string(argv[3]) + " not in the PC2");
    if (obj.size() != static_cast<size_t>(cache.point_count) * 3)
      throw std::runtime_error("the OBJ has " + std::to_string(obj.size() / 3) + " vertices, the PC2 " +
                               std::to_string(cache.point_count));
    const float* p = cache.sample(sample);
    double worst = 0;
    for (size_t i = 0; i < obj.size(); i += 3) {
      double d2 = 0;
      for (size_t c = 0; c < 3; ++c) d2 += (obj[i + c] - p[i + c]) * (obj[i + c] - p[i + c]);
      worst = std::max(worst, std::sqrt(d2));
    }
    const double tolerance = std::stod(argv[4]);
    std::printf("max vertex distance %.3g m over %zu vertices (tolerance %.3g m)\n", worst, obj.size() / 3, tolerance);
    return worst <= tolerance ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "oris_obj_vs_pc2: %s\n", e.what());
    return 1;
  }
}
