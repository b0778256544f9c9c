#include "oris/synth/curve_noise.h"

#include <array>
#include <cmath>
#include <numbers>

namespace oris::synth {

void add_curve_noise(std::vector<Eigen::Vector2d>& points, double noise_px, SynthRandom& rng) {
  constexpr int kModes = 3;
  std::array<double, kModes> amplitude{}, phase{};
  for (int k = 0; k < kModes; ++k) {
    amplitude[static_cast<size_t>(k)] = rng.normal() / (k + 1);
    phase[static_cast<size_t>(k)] = 2.0 * std::numbers::pi * rng.uniform();
  }
  // Per-point jitter comes from a generator seeded off this one, so the count drawn above is fixed.
  SynthRandom jitter(rng.next());
  const size_t n = points.size();
  if (n < 2 || noise_px == 0.0) return;
  std::vector<double> arc(n, 0.0);
  for (size_t i = 1; i < n; ++i) arc[i] = arc[i - 1] + (points[i] - points[i - 1]).norm();
  const double length = arc.back() > 0.0 ? arc.back() : 1.0;
  const std::vector<Eigen::Vector2d> original = points;
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d tangent = original[std::min(i + 1, n - 1)] - original[i == 0 ? 0 : i - 1];
    const Eigen::Vector2d normal = tangent.norm() > 0.0 ? Eigen::Vector2d(-tangent.y(), tangent.x()).normalized()
                                                        : Eigen::Vector2d(0.0, 1.0);
    const double t = arc[i] / length;
    double offset = 0.0;
    for (int k = 0; k < kModes; ++k)
      offset += amplitude[static_cast<size_t>(k)] * std::sin(std::numbers::pi * (k + 1) * t + phase[static_cast<size_t>(k)]);
    points[i] = original[i] + noise_px * (offset * normal + 0.5 * Eigen::Vector2d(jitter.normal(), jitter.normal()));
  }
}

}  // namespace oris::synth
