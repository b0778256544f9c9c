#include "oris/importer/solve/vertex_error.h"

#include <algorithm>
#include <cmath>

#include "oris/importer/core/input_error.h"

namespace oris::importer {

namespace {

ErrorStats stats_of(std::vector<double>& errors) {
  const ErrorSummary s = summarize_errors(errors);
  return {s.mean, s.p99, s.max};
}

}  // namespace

VertexErrorReport measure_vertex_error(const PointCache& truth, const PointCache& solved,
                                       const std::map<std::string, std::vector<int>>& regions,
                                       const std::string& truth_file, const std::string& solved_file) {
  if (truth.point_count != solved.point_count)
    throw InputError(solved_file, "header.point_count",
                     "expected " + std::to_string(truth.point_count) + " points like " + truth_file + ", got " +
                         std::to_string(solved.point_count));
  if (truth.sample_count != solved.sample_count)
    throw InputError(solved_file, "header.sample_count",
                     "expected " + std::to_string(truth.sample_count) + " frames like " + truth_file + ", got " +
                         std::to_string(solved.sample_count));

  VertexErrorReport report;
  for (int s = 0; s < truth.sample_count; ++s)
    report.frames.push_back(static_cast<int>(std::lround(truth.start_frame + truth.sample_rate * static_cast<float>(s))));

  for (const auto& [name, vertices] : regions) {
    for (size_t i = 0; i < vertices.size(); ++i)
      if (vertices[i] < 0 || vertices[i] >= truth.point_count)
        throw InputError(truth_file, "regions." + name + "[" + std::to_string(i) + "]",
                         "expected a vertex index below " + std::to_string(truth.point_count));
    RegionError region;
    region.region = name;
    region.vertex_count = static_cast<int>(vertices.size());
    std::vector<double> all, frame_errors;
    all.reserve(vertices.size() * static_cast<size_t>(truth.sample_count));
    double worst = -1.0;
    for (int s = 0; s < truth.sample_count; ++s) {
      const float* t = truth.sample(s);
      const float* v = solved.sample(s);
      frame_errors.clear();
      for (int vi : vertices) {
        const size_t o = static_cast<size_t>(vi) * 3;
        const double dx = double(v[o]) - t[o], dy = double(v[o + 1]) - t[o + 1], dz = double(v[o + 2]) - t[o + 2];
        const double e = 1000.0 * std::sqrt(dx * dx + dy * dy + dz * dz);  // metres -> mm
        frame_errors.push_back(e);
        if (e > worst) {
          worst = e;
          region.worst_vertex = vi;
          region.worst_frame = report.frames[static_cast<size_t>(s)];
        }
      }
      all.insert(all.end(), frame_errors.begin(), frame_errors.end());
      region.frames.push_back(stats_of(frame_errors));
    }
    region.overall = stats_of(all);
    report.regions.push_back(std::move(region));
  }
  return report;
}

}  // namespace oris::importer
