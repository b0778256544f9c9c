// Outline tracing on a synthetic label image with a known outline, and the curve noise.
#include <gtest/gtest.h>

#include <cmath>

#include "oris/render/face_labels.h"
#include "oris/synth/curve_noise.h"
#include "oris/synth/curve_tracing.h"
#include "oris/synth/synth_labels.h"

namespace {

using namespace oris;
using namespace oris::synth;
using render::FaceLabel;

// The known outline, original pixels: y = 60 + 12 sin(x / 25).
double outline_y(double x) { return 60.0 + 12.0 * std::sin(x / 25.0); }

// A 4x supersampled label render of a 200 x 120 crop at (100, 300) of an image: upper lip above the
// outline, mouth interior below, depth 10 everywhere, seen by a camera at the origin looking down +Z
// whose pixels map to rig x = (u - 960) / 100 (rig x grows with image x).
render::LabelRender synthetic_render(const ImageCrop& crop) {
  render::LabelRender r;
  r.supersample = 4;
  const int w = crop.width * 4, h = crop.height * 4;
  r.labels.width = r.depth.width = w;
  r.labels.height = r.depth.height = h;
  r.labels.labels.resize(static_cast<size_t>(w) * h);
  r.depth.depth.assign(static_cast<size_t>(w) * h, 10.0f);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double u = (x + 0.5) / 4.0 + crop.x0, v = (y + 0.5) / 4.0 + crop.y0;
      r.labels.labels[static_cast<size_t>(y) * w + x] =
          render::label_value(v < outline_y(u) + crop.y0 ? FaceLabel::upper_lip : FaceLabel::mouth_interior);
    }
  // P for the crop at 4x: u_big = 4 (1000 X / Z + 960 - x0), v_big = 4 (1000 Y / Z + 540 - y0).
  render::Projection P = render::Projection::Zero();
  P << 1000, 0, 960 - crop.x0, 0, 0, 1000, 540 - crop.y0, 0, 0, 0, 1, 0;
  P.topRows<2>() *= 4.0;
  r.camera.projection = P;
  r.camera.width = w;
  r.camera.height = h;
  return r;
}

TEST(SynthTracing, TracesAKnownOutlineSubPixelInOrder) {
  const ImageCrop crop{100, 300, 200, 120};
  const render::LabelRender r = synthetic_render(crop);
  const std::vector<OutlineSample> samples = outline_samples(r, crop, label_bit(FaceLabel::upper_lip),
                                                             label_bit(FaceLabel::mouth_interior));
  ASSERT_GT(samples.size(), 700u);  // about one per supersampled column, more where it is steep
  // Rig x of image x: X = (u - 960) Z / 1000, Z = 10.
  auto rig_x = [](double u) { return (u - 960.0) * 10.0 / 1000.0; };
  const std::vector<Eigen::Vector2d> curve = trace_outline(samples, rig_x(120), rig_x(280), 4.0);
  ASSERT_GT(curve.size(), 30u);
  ASSERT_LT(curve.size(), 60u);
  for (size_t i = 0; i < curve.size(); ++i) {
    const Eigen::Vector2d& p = curve[i];
    // Within an eighth of a pixel (half a supersampled pixel) plus the slope's share, of the outline.
    EXPECT_NEAR(p.y(), outline_y(p.x()) + crop.y0, 0.2) << p.transpose();
    EXPECT_GE(p.x(), 120.0 - 0.2);
    EXPECT_LE(p.x(), 280.0 + 0.2);
    if (i > 0) {
      EXPECT_GT(p.x(), curve[i - 1].x());  // ordered by increasing x (s)
      EXPECT_GT((p - curve[i - 1]).norm(), 1.5);  // about one every 4 px
      EXPECT_LT((p - curve[i - 1]).norm(), 8.0);
    }
  }
  EXPECT_NEAR(curve.front().x(), 120.0, 0.5);
  EXPECT_NEAR(curve.back().x(), 280.0, 0.5);
  // A span the outline does not cover is not traced.
  EXPECT_TRUE(trace_outline(samples, rig_x(350), rig_x(500), 4.0).empty());
  // Labels not asked for give nothing.
  EXPECT_TRUE(outline_samples(r, crop, label_bit(FaceLabel::lower_lip), label_bit(FaceLabel::mouth_interior)).empty());
}

TEST(SynthTracing, EdgesWhereTheOtherPartIsInFrontGiveNoSamples) {
  // The upper lip (depth 10) above the outline; below it the lower lip, nearer (depth 9.9: it hides
  // the upper lip's edge) left of x = 200 and farther (10.1: the upper lip's own contour) right of it.
  const ImageCrop crop{100, 300, 200, 120};
  render::LabelRender r = synthetic_render(crop);
  for (int y = 0; y < r.labels.height; ++y)
    for (int x = 0; x < r.labels.width; ++x) {
      const size_t i = static_cast<size_t>(y) * r.labels.width + x;
      if (r.labels.labels[i] != render::label_value(FaceLabel::mouth_interior)) continue;
      r.labels.labels[i] = render::label_value(FaceLabel::lower_lip);
      r.depth.depth[i] = (x + 0.5) / 4.0 + crop.x0 < 200.0 ? 9.9f : 10.1f;
    }
  const std::uint32_t upper = label_bit(FaceLabel::upper_lip), lower = label_bit(FaceLabel::lower_lip);
  const std::vector<OutlineSample> all = outline_samples(r, crop, upper, lower);
  const std::vector<OutlineSample> own = outline_samples(r, crop, upper, lower, 0.05);
  // Required in front by 0.05: only where the lower lip is 0.1 behind.
  const std::vector<OutlineSample> in_front = outline_samples(r, crop, upper, lower, -0.05);
  ASSERT_GT(all.size(), 700u);
  auto count = [](const std::vector<OutlineSample>& samples, double from, double to) {
    size_t n = 0;
    for (const OutlineSample& s : samples) n += s.pixel.x() > from && s.pixel.x() < to;
    return n;
  };
  EXPECT_GT(count(all, 0.0, 199.5), 300u);
  EXPECT_EQ(count(own, 0.0, 199.5), 0u);                              // hidden: dropped
  EXPECT_EQ(count(own, 200.5, 1e9), count(all, 200.5, 1e9));          // its own contour: kept
  EXPECT_EQ(count(in_front, 0.0, 199.5), 0u);
  EXPECT_EQ(count(in_front, 200.5, 1e9), count(all, 200.5, 1e9));
  EXPECT_TRUE(outline_samples(r, crop, upper, lower, -0.2).empty());  // nowhere 0.2 behind
}

TEST(SynthTracing, CurveNoiseIsSmoothPlusJitterAndScaled) {
  std::vector<Eigen::Vector2d> line;
  for (int i = 0; i <= 100; ++i) line.push_back({4.0 * i, 0.0});
  std::vector<Eigen::Vector2d> a = line, b = line, zero = line;
  SynthRandom r1(3), r2(3), r3(3);
  add_curve_noise(a, 1.0, r1);
  add_curve_noise(b, 1.0, r2);
  add_curve_noise(zero, 0.0, r3);
  EXPECT_EQ(a, b);
  EXPECT_EQ(zero, line);
  double rms = 0.0, step = 0.0;
  for (size_t i = 0; i < a.size(); ++i) {
    rms += (a[i] - line[i]).squaredNorm();
    if (i > 0) step += std::abs((a[i].y() - a[i - 1].y()));
  }
  rms = std::sqrt(rms / a.size());
  EXPECT_GT(rms, 0.3);
  EXPECT_LT(rms, 3.0);
  // An empty curve draws the same count of numbers: the next draw matches a generator that noised a curve.
  SynthRandom r4(3);
  std::vector<Eigen::Vector2d> none;
  add_curve_noise(none, 1.0, r4);
  SynthRandom r5(3);
  std::vector<Eigen::Vector2d> some = line;
  add_curve_noise(some, 1.0, r5);
  EXPECT_EQ(r4.next(), r5.next());
}

}  // namespace
