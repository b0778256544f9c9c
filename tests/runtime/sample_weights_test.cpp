// SampleWeightsJob against hand-computed glTF 2.0 answers for STEP, LINEAR and CUBICSPLINE.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "oris/runtime/sample_weights_job.h"

namespace oris::runtime {
namespace {

std::vector<float> sample(const WeightTrack& track, size_t targets, double t) {
  std::vector<float> out(targets, -99.0f);
  const SampleWeightsJob job{&track, t, targets, Span<float>(out)};
  EXPECT_TRUE(job.Run());
  return out;
}

// Keys at 1, 2, 4 s of two weights: {0, 1}, {1, 0.5}, {0.5, 0}.
WeightTrack three_keys(Interpolation interpolation) {
  WeightTrack t;
  t.interpolation = interpolation;
  t.times = {1, 2, 4};
  t.values = {0, 1, 1, 0.5f, 0.5f, 0};
  return t;
}

TEST(RuntimeSampleWeights, LinearInterpolatesBetweenKeysAndClampsOutside) {
  const WeightTrack t = three_keys(Interpolation::kLinear);
  EXPECT_EQ(sample(t, 2, 0.5), (std::vector<float>{0, 1}));    // before the first key
  EXPECT_EQ(sample(t, 2, 1.0), (std::vector<float>{0, 1}));
  EXPECT_EQ(sample(t, 2, 1.5), (std::vector<float>{0.5f, 0.75f}));
  EXPECT_EQ(sample(t, 2, 2.0), (std::vector<float>{1, 0.5f}));
  EXPECT_EQ(sample(t, 2, 3.0), (std::vector<float>{0.75f, 0.25f}));  // halfway through a 2 s interval
  EXPECT_EQ(sample(t, 2, 3.5), (std::vector<float>{0.625f, 0.125f}));
  EXPECT_EQ(sample(t, 2, 4.0), (std::vector<float>{0.5f, 0}));
  EXPECT_EQ(sample(t, 2, 9.0), (std::vector<float>{0.5f, 0}));  // after the last key
}

TEST(RuntimeSampleWeights, StepHoldsEachKeyUntilTheNext) {
  const WeightTrack t = three_keys(Interpolation::kStep);
  EXPECT_EQ(sample(t, 2, -3.0), (std::vector<float>{0, 1}));
  EXPECT_EQ(sample(t, 2, 1.5), (std::vector<float>{0, 1}));
  EXPECT_EQ(sample(t, 2, 1.9999999), (std::vector<float>{0, 1}));
  EXPECT_EQ(sample(t, 2, 2.0), (std::vector<float>{1, 0.5f}));
  EXPECT_EQ(sample(t, 2, 3.99), (std::vector<float>{1, 0.5f}));
  EXPECT_EQ(sample(t, 2, 4.0), (std::vector<float>{0.5f, 0}));
  EXPECT_EQ(sample(t, 2, 100.0), (std::vector<float>{0.5f, 0}));
}

TEST(RuntimeSampleWeights, CubicSplineUsesTheGltfTangentLayoutScaledByTheInterval) {
  // Two keys at t = 0 and t = 2 (interval d = 2), two weights; per key: in-tangents, values, out-tangents.
  // Weight 0: v0 = 0, out-tangent b0 = 1, v1 = 1, in-tangent a1 = 3, so p(0) = 0, p'(0) = d b0 = 2,
  // p(1) = 1, p'(1) = d a1 = 6 in s = t / 2: the cubic 2s - 7s^2 + 6s^3.
  // Weight 1: v0 = 2, b0 = -2, v1 = 0, a1 = 0: p(0) = 2, p'(0) = -4, p(1) = 0, p'(1) = 0: 2 (1 - s)^2.
  // The in-tangents of key 0 and out-tangents of key 1 (9, -5, 9, 7) must not matter.
  WeightTrack t;
  t.interpolation = Interpolation::kCubicSpline;
  t.times = {0, 2};
  t.values = {9, -5, /*v*/ 0, 2, /*b*/ 1, -2,
              /*a*/ 3, 0, /*v*/ 1, 0, /*b*/ 9, 7};
  const auto cubic0 = [](double s) { return 2 * s - 7 * s * s + 6 * s * s * s; };
  const auto cubic1 = [](double s) { return 2 * (1 - s) * (1 - s); };
  for (double time : {0.25, 0.5, 1.0, 1.5, 1.9}) {
    const std::vector<float> w = sample(t, 2, time);
    EXPECT_NEAR(w[0], cubic0(time / 2), 1e-6) << time;
    EXPECT_NEAR(w[1], cubic1(time / 2), 1e-6) << time;
  }
  EXPECT_NEAR(sample(t, 2, 1.0)[0], 0.0, 1e-7);  // 1 - 1.75 + 0.75
  EXPECT_NEAR(sample(t, 2, 0.5)[0], 0.15625, 1e-7);
  // Before the first and after the last key: the values (never a tangent).
  EXPECT_EQ(sample(t, 2, -1.0), (std::vector<float>{0, 2}));
  EXPECT_EQ(sample(t, 2, 0.0), (std::vector<float>{0, 2}));
  EXPECT_EQ(sample(t, 2, 2.0), (std::vector<float>{1, 0}));
  EXPECT_EQ(sample(t, 2, 5.0), (std::vector<float>{1, 0}));
}

TEST(RuntimeSampleWeights, OneKeyIsConstant) {
  WeightTrack t;
  t.times = {0.5f};
  t.values = {0.25f};
  for (double time : {-1.0, 0.5, 7.0}) EXPECT_EQ(sample(t, 1, time), (std::vector<float>{0.25f}));
}

TEST(RuntimeSampleWeights, ValidateRefusesMismatchedSizesAndBadTimes) {
  const WeightTrack t = three_keys(Interpolation::kLinear);
  std::vector<float> out(2), small(1);
  EXPECT_TRUE((SampleWeightsJob{&t, 1.0, 2, Span<float>(out)}.Validate()));
  EXPECT_FALSE((SampleWeightsJob{nullptr, 1.0, 2, Span<float>(out)}.Validate()));
  EXPECT_FALSE((SampleWeightsJob{&t, 1.0, 2, Span<float>(small)}.Validate()));
  EXPECT_FALSE((SampleWeightsJob{&t, 1.0, 3, Span<float>(out)}.Validate()));  // 6 values are not 3 keys x 3
  EXPECT_FALSE((SampleWeightsJob{&t, std::nan(""), 2, Span<float>(out)}.Validate()));
  WeightTrack cubic = t;
  cubic.interpolation = Interpolation::kCubicSpline;  // needs 3 x 3 x 2 values
  EXPECT_FALSE((SampleWeightsJob{&cubic, 1.0, 2, Span<float>(out)}.Run()));
  EXPECT_EQ(out, (std::vector<float>{0, 0}));  // untouched
}

}  // namespace
}  // namespace oris::runtime
