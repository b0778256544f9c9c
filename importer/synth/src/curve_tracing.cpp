#include "oris/synth/curve_tracing.h"

#include <algorithm>
#include <cmath>
#include <limits>

using namespace oris::importer;

namespace oris::synth {

namespace {

bool in_set(std::uint32_t set, std::uint8_t label) { return label < 32 && ((set >> label) & 1u) != 0; }

}  // namespace

std::vector<OutlineSample> outline_samples(const render::LabelRender& render, const ImageCrop& crop,
                                           std::uint32_t inside, std::uint32_t outside, double hidden_depth) {
  const render::LabelImage& L = render.labels;
  const render::DepthImage& D = render.depth;
  const render::Projection& P = render.camera.projection;
  const Eigen::Matrix3d M_inverse = P.leftCols<3>().inverse();
  const Eigen::Vector3d centre = render::camera_centre(P);
  const double k = render.supersample;
  std::vector<OutlineSample> out;
  // The rig-space point at render pixel position (u, v) and camera depth `depth`.
  auto unproject = [&](double u, double v, double depth) {
    const Eigen::Vector3d ray = M_inverse * Eigen::Vector3d(u, v, 1.0);
    const double unit_depth = render::camera_depth(P, centre + ray);
    return Eigen::Vector3d(centre + (depth / unit_depth) * ray);
  };
  // (ix, iy): the inside pixel; (ox, oy): the outside one; (u, v): the edge between them.
  auto add = [&](int ix, int iy, int ox, int oy, double u, double v) {
    const float depth = D.at(ix, iy);
    if (!std::isfinite(depth)) return;
    if (static_cast<double>(D.at(ox, oy)) < static_cast<double>(depth) - hidden_depth) return;
    OutlineSample s;
    s.pixel = Eigen::Vector2d(u / k + crop.x0, v / k + crop.y0);
    s.point = unproject(u, v, depth);
    s.s = s.point.x();
    out.push_back(s);
  };
  for (int y = 0; y < L.height; ++y) {
    for (int x = 0; x < L.width; ++x) {
      const std::uint8_t here = L.at(x, y);
      const bool here_in = in_set(inside, here), here_out = in_set(outside, here);
      if (!here_in && !here_out) continue;
      if (x + 1 < L.width) {
        const std::uint8_t right = L.at(x + 1, y);
        if (here_in && in_set(outside, right)) add(x, y, x + 1, y, x + 1.0, y + 0.5);
        if (here_out && in_set(inside, right)) add(x + 1, y, x, y, x + 1.0, y + 0.5);
      }
      if (y + 1 < L.height) {
        const std::uint8_t below = L.at(x, y + 1);
        if (here_in && in_set(outside, below)) add(x, y, x, y + 1, x + 0.5, y + 1.0);
        if (here_out && in_set(inside, below)) add(x, y + 1, x, y, x + 0.5, y + 1.0);
      }
    }
  }
  return out;
}

void parameterize_along_chain(std::vector<OutlineSample>& samples, const Vertices& vertices,
                              const std::vector<int>& chain, int middle) {
  const size_t n = chain.size();
  if (n < 2) {
    samples.clear();
    return;
  }
  // s at each chain vertex.
  std::vector<double> arc(n, 0.0), s_at(n, 0.0);
  for (size_t i = 1; i < n; ++i) arc[i] = arc[i - 1] + (vertices.row(chain[i]) - vertices.row(chain[i - 1])).norm();
  for (size_t i = 0; i < n; ++i) {
    if (middle > 0 && middle < static_cast<int>(n) - 1) {
      const size_t m = static_cast<size_t>(middle);
      s_at[i] = i <= m ? 0.5 * arc[i] / std::max(arc[m], 1e-300)
                       : 0.5 + 0.5 * (arc[i] - arc[m]) / std::max(arc[n - 1] - arc[m], 1e-300);
    } else {
      s_at[i] = arc[i] / std::max(arc[n - 1], 1e-300);
    }
  }
  std::vector<OutlineSample> kept;
  kept.reserve(samples.size());
  for (OutlineSample& sample : samples) {
    double best = std::numeric_limits<double>::infinity(), best_s = 0.0;
    bool at_end = false;
    for (size_t i = 0; i + 1 < n; ++i) {
      const Eigen::Vector3d a = vertices.row(chain[i]).transpose(), b = vertices.row(chain[i + 1]).transpose();
      const Eigen::Vector3d ab = b - a;
      const double length2 = ab.squaredNorm();
      const double t = length2 > 0.0 ? std::clamp((sample.point - a).dot(ab) / length2, 0.0, 1.0) : 0.0;
      const double d = (a + t * ab - sample.point).squaredNorm();
      if (d < best) {
        best = d;
        best_s = s_at[i] + t * (s_at[i + 1] - s_at[i]);
        at_end = (i == 0 && t == 0.0) || (i + 2 == n && t == 1.0);
      }
    }
    if (at_end) continue;
    sample.s = best_s;
    kept.push_back(sample);
  }
  samples = std::move(kept);
}

std::vector<Eigen::Vector2d> trace_outline(std::vector<OutlineSample> samples, double s_from, double s_to,
                                           double spacing_px, double min_coverage) {
  std::vector<Eigen::Vector2d> curve;
  if (!(s_to > s_from) || !(spacing_px > 0.0)) return curve;
  std::erase_if(samples, [&](const OutlineSample& s) { return !(s.s >= s_from && s.s <= s_to); });
  if (samples.size() < 2) return curve;
  // Order by s; ties by image position, so the order is total and deterministic.
  std::sort(samples.begin(), samples.end(), [](const OutlineSample& a, const OutlineSample& b) {
    if (a.s != b.s) return a.s < b.s;
    if (a.pixel.x() != b.pixel.x()) return a.pixel.x() < b.pixel.x();
    return a.pixel.y() < b.pixel.y();
  });
  const double s_min = samples.front().s, s_max = samples.back().s;
  if ((s_max - s_min) / (s_to - s_from) < min_coverage || !(s_max > s_min)) return curve;
  // The outline's length in the image: through the mean sample of 64 coarse bins of s.
  constexpr int kCoarse = 64;
  std::vector<Eigen::Vector2d> sum(kCoarse, Eigen::Vector2d::Zero());
  std::vector<int> count(kCoarse, 0);
  auto bin_of = [&](double s, int bins) {
    return std::min(bins - 1, static_cast<int>((s - s_min) / (s_max - s_min) * bins));
  };
  for (const OutlineSample& s : samples) {
    const int b = bin_of(s.s, kCoarse);
    sum[static_cast<size_t>(b)] += s.pixel;
    ++count[static_cast<size_t>(b)];
  }
  double length = 0.0;
  Eigen::Vector2d previous(0, 0);
  bool have_previous = false;
  for (int b = 0; b < kCoarse; ++b) {
    if (!count[static_cast<size_t>(b)]) continue;
    const Eigen::Vector2d mean = sum[static_cast<size_t>(b)] / count[static_cast<size_t>(b)];
    if (have_previous) length += (mean - previous).norm();
    previous = mean;
    have_previous = true;
  }
  // One sample per fine bin: the first bin's lowest s, then each bin's sample nearest the last pick, the
  // last bin's highest s.
  const int bins = std::max(2, static_cast<int>(std::ceil(length / spacing_px)));
  size_t i = 0;
  for (int b = 0; b < bins && i < samples.size(); ++b) {
    size_t best = samples.size();
    double best_d = std::numeric_limits<double>::infinity();
    for (; i < samples.size() && bin_of(samples[i].s, bins) == b; ++i) {
      const double d = curve.empty() ? (best == samples.size() ? 0.0 : best_d) : (samples[i].pixel - curve.back()).norm();
      if (best == samples.size() || d < best_d) best = i, best_d = d;
    }
    if (b == bins - 1 && i > 0) best = i - 1;  // the last bin ends at the highest s: the outline's end
    if (best < samples.size()) curve.push_back(samples[best].pixel);
  }
  // A roto artist traces one continuous line: drop islands of at most 2 points that jumps of more than
  // 3 spacings cut off from the rest (label edges of another part whose s fell in between).
  const double jump = 3.0 * spacing_px;
  std::vector<std::pair<size_t, size_t>> runs;  // [first, last] of each run
  for (size_t k = 0; k < curve.size(); ++k)
    if (k == 0 || (curve[k] - curve[k - 1]).norm() > jump) runs.push_back({k, k});
    else runs.back().second = k;
  if (runs.size() > 1) {
    std::vector<Eigen::Vector2d> kept;
    for (const auto& [a, b] : runs)
      if (b - a + 1 >= 3) kept.insert(kept.end(), curve.begin() + static_cast<std::ptrdiff_t>(a), curve.begin() + static_cast<std::ptrdiff_t>(b) + 1);
    if (kept.size() >= 2) curve = std::move(kept);
  }
  if (curve.size() < 2) curve.clear();
  return curve;
}

}  // namespace oris::synth
