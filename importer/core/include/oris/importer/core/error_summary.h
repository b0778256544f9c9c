// ErrorSummary: count, mean, RMS, p99 and max of a set of errors, in whatever unit they come (mm,
// px). The one definition of these figures for `oris eval`, the corrective encoder, the lip-sync
// measure and the solve report: p99 is by nearest rank, the value at 0-based index ceil(0.99 n) - 1
// in increasing order (nearest_rank_index). An empty set summarizes to all zeros. Not thread-safe per
// call (the values are reordered in place); separate calls may run concurrently.
#pragma once

#include <cstddef>
#include <vector>

namespace oris::importer {

struct ErrorSummary {
  size_t count = 0;
  double mean = 0.0;
  double rms = 0.0;
  double p99 = 0.0;
  double max = 0.0;
};

// Reorders `errors`.
ErrorSummary summarize_errors(std::vector<double>& errors);

// The 0-based index of the nearest-rank q-quantile (0 < q <= 1) of n >= 1 sorted values.
size_t nearest_rank_index(size_t n, double q);

// The nearest-rank q-quantile of `values` (reordered in place); 0 when empty.
double percentile_in_place(std::vector<double>& values, double q);

}  // namespace oris::importer
