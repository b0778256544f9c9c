// Vertex error of a solved performance against ground truth, per region and per frame, in millimetres
// (`oris eval`). Both caches are PC2 point caches, so positions are in metres. Pure functions; errors
// are InputError naming the file or region.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "oris/importer/core/error_summary.h"
#include "oris/importer/formats/point_cache.h"

namespace oris::importer {

// Summary statistics of a set of per-vertex errors, mm (summarize_errors, error_summary.h).
struct ErrorStats {
  double mean_mm = 0.0;
  double p99_mm = 0.0;  // 99th percentile (nearest rank)
  double max_mm = 0.0;
};

struct RegionError {
  std::string region;
  int vertex_count = 0;
  ErrorStats overall;             // over every vertex of the region on every frame
  int worst_vertex = -1;          // rig vertex index where overall.max_mm happens
  int worst_frame = 0;            // capture frame number where it happens
  std::vector<ErrorStats> frames;  // one per sample of the caches
};

struct VertexErrorReport {
  std::vector<int> frames;  // capture frame number of each sample
  std::vector<RegionError> regions;
};

// Compares `solved` to `truth` (same point and sample counts, else InputError naming the files) over
// each region (vertex index lists; an index outside the caches is an InputError naming the region).
VertexErrorReport measure_vertex_error(const PointCache& truth, const PointCache& solved,
                                       const std::map<std::string, std::vector<int>>& regions,
                                       const std::string& truth_file = "truth", const std::string& solved_file = "solved");

}  // namespace oris::importer
