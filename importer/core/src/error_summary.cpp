#include "oris/importer/core/error_summary.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

namespace oris::importer {

size_t nearest_rank_index(size_t n, double q) {
  const auto rank = static_cast<size_t>(std::ceil(q * static_cast<double>(n)));
  return std::min(n - 1, rank == 0 ? 0 : rank - 1);
}

double percentile_in_place(std::vector<double>& values, double q) {
  if (values.empty()) return 0.0;
  const size_t k = nearest_rank_index(values.size(), q);
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(k), values.end());
  return values[k];
}

ErrorSummary summarize_errors(std::vector<double>& errors) {
  ErrorSummary s;
  if (errors.empty()) return s;
  s.count = errors.size();
  double sum = 0.0;
  for (const double e : errors) {
    sum += e;
    s.max = std::max(s.max, e);
  }
  s.mean = sum / static_cast<double>(s.count);
  const Eigen::Map<const Eigen::VectorXd> v(errors.data(), static_cast<Eigen::Index>(errors.size()));
  s.rms = std::sqrt(v.squaredNorm() / static_cast<double>(s.count));
  s.p99 = percentile_in_place(errors, 0.99);
  return s;
}

}  // namespace oris::importer
