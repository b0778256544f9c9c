// Sampling a weight track (sdk/include/oris/runtime/sample_weights_job.h).
#include "oris/runtime/sample_weights_job.h"

#include <algorithm>
#include <cmath>

namespace oris::runtime {

bool SampleWeightsJob::Validate() const {
  if (!track || track->times.empty() || !std::isfinite(time_s)) return false;
  const size_t per_key = (track->interpolation == Interpolation::kCubicSpline ? 3 : 1) * target_count;
  return track->values.size() == track->times.size() * per_key && output.size() == target_count &&
         (target_count == 0 || output.data() != nullptr);
}

bool SampleWeightsJob::Run() const {
  if (!Validate()) return false;
  const std::vector<float>& times = track->times;
  const float* values = track->values.data();
  const size_t n = target_count, keys = times.size();
  const bool cubic = track->interpolation == Interpolation::kCubicSpline;
  const size_t key_stride = cubic ? 3 * n : n;
  const size_t value_offset = cubic ? n : 0;  // a key's values follow its in-tangents
  // Clamped outside the keys (and with one key).
  if (keys == 1 || time_s <= double(times.front()) || time_s >= double(times.back())) {
    const size_t k = keys == 1 || time_s <= double(times.front()) ? 0 : keys - 1;
    std::copy_n(values + k * key_stride + value_offset, n, output.data());
    return true;
  }
  // k: the last key with t_k <= t (0 <= k < keys - 1 here), compared in double.
  const size_t k = size_t(std::upper_bound(times.begin(), times.end(), time_s,
                                           [](double t, float key) { return t < double(key); }) -
                          times.begin()) - 1;
  const double t0 = times[k], t1 = times[k + 1];
  const double d = t1 - t0;
  const double s = (time_s - t0) / d;  // [0, 1)
  const float* v0 = values + k * key_stride + value_offset;
  const float* v1 = values + (k + 1) * key_stride + value_offset;
  switch (track->interpolation) {
    case Interpolation::kStep:
      std::copy_n(v0, n, output.data());
      break;
    case Interpolation::kLinear:
      for (size_t i = 0; i < n; ++i) output[i] = float((1.0 - s) * v0[i] + s * v1[i]);
      break;
    case Interpolation::kCubicSpline: {
      const float* b0 = v0 + n;  // key k's out-tangent
      const float* a1 = v1 - n;  // key k+1's in-tangent
      const double s2 = s * s, s3 = s2 * s;
      const double h00 = 2 * s3 - 3 * s2 + 1, h10 = d * (s3 - 2 * s2 + s), h01 = -2 * s3 + 3 * s2, h11 = d * (s3 - s2);
      for (size_t i = 0; i < n; ++i) output[i] = float(h00 * v0[i] + h10 * b0[i] + h01 * v1[i] + h11 * a1[i]);
      break;
    }
  }
  return true;
}

}  // namespace oris::runtime
