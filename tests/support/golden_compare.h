// Comparing a picture with its golden PNG (tests/golden; docs/render.md): at least 99.9% of pixels
// within 5/255 on every channel. On a failure the render and a diff image (red where a pixel is out of
// tolerance, the golden in grey elsewhere) are written to ./golden_failures. Used by the render and
// the viewer golden tests.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "oris/render/png.h"

namespace oris::test {

constexpr int kGoldenChannelTolerance = 5;  // of 255
constexpr double kGoldenMatchingFraction = 0.999;

// Largest channel difference (R, G, B) of pixel i (a byte offset, multiple of 4).
inline int pixel_difference(const render::RgbaImage& a, const render::RgbaImage& b, size_t i) {
  int d = 0;
  for (size_t k = 0; k < 3; ++k) d = std::max(d, std::abs(int(a.pixels[i + k]) - int(b.pixels[i + k])));
  return d;
}

// Fraction of pixels differing by more than the tolerance (same sizes).
inline double changed_fraction(const render::RgbaImage& a, const render::RgbaImage& b) {
  size_t n = 0;
  for (size_t i = 0; i < a.pixels.size(); i += 4) n += pixel_difference(a, b, i) > kGoldenChannelTolerance;
  return double(n) / (double(a.width) * a.height);
}

// Expects `actual` to match the golden at golden_path; failure files are named file_prefix + ".actual.png"
// and ".diff.png".
inline void expect_matches_golden(const render::RgbaImage& actual, const std::filesystem::path& golden_path,
                                  const std::string& name, const std::string& file_prefix) {
  ASSERT_TRUE(std::filesystem::exists(golden_path)) << golden_path << " is missing: run scripts/regenerate-goldens.sh";
  const render::RgbaImage golden = render::read_png(golden_path.string());
  ASSERT_EQ(golden.width, actual.width) << name;
  ASSERT_EQ(golden.height, actual.height) << name;
  size_t matching = 0;
  int worst = 0;
  render::RgbaImage diff(golden.width, golden.height);
  for (size_t i = 0; i < golden.pixels.size(); i += 4) {
    const int d = pixel_difference(golden, actual, i);
    matching += d <= kGoldenChannelTolerance;
    worst = std::max(worst, d);
    const uint8_t grey = uint8_t((golden.pixels[i] + golden.pixels[i + 1] + golden.pixels[i + 2]) / 6);
    diff.pixels[i] = d > kGoldenChannelTolerance ? uint8_t(std::min(255, 128 + 8 * d)) : grey;
    diff.pixels[i + 1] = diff.pixels[i + 2] = d > kGoldenChannelTolerance ? 0 : grey;
    diff.pixels[i + 3] = 255;
  }
  const double fraction = double(matching) / (double(golden.width) * golden.height);
  if (fraction >= kGoldenMatchingFraction) return;
  const std::filesystem::path failures = std::filesystem::current_path() / "golden_failures";
  std::filesystem::create_directories(failures);
  const std::filesystem::path actual_path = failures / (file_prefix + ".actual.png");
  const std::filesystem::path diff_path = failures / (file_prefix + ".diff.png");
  render::write_png(actual, actual_path.string());
  render::write_png(diff, diff_path.string());
  ADD_FAILURE() << name << ": " << 100.0 * fraction << "% of pixels within " << kGoldenChannelTolerance
                << "/255 (at least " << 100.0 * kGoldenMatchingFraction << "% needed; worst difference " << worst
                << "/255). Render: " << actual_path << ", diff: " << diff_path << ", golden: " << golden_path;
}

}  // namespace oris::test
