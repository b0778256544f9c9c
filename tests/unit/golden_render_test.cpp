// Golden renders of the runtime's GPU path (GpuMorphRenderer, OSMesa): the procedural actor and its
// wide-mouth creature (tests/support/procedural_runtime_clip.h) at several frames and views, with and
// without correctives and with overrides, 256 x 256, against the PNGs in tests/golden/. A render
// matches when at least 99.9% of its pixels are within 5/255 of the golden's in every channel; on a
// mismatch the render and a diff image (the golden in grey, differing pixels red, brighter the larger)
// are written to golden_failures/ in the test's working directory and the message names them.
// ORIS_REGENERATE_GOLDENS=1 rewrites the goldens instead (scripts/regenerate-goldens.sh).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "golden_overrides.h"
#include "oris/render/clip_views.h"
#include "oris/render/gpu_morph_renderer.h"
#include "oris/render/png.h"
#include "oris/runtime/gpu_morph_frame.h"
#include "procedural_runtime_clip.h"

namespace {

namespace fs = std::filesystem;
using namespace oris;

constexpr int kSize = 256;
constexpr int kChannelTolerance = 5;      // of 255
constexpr double kMatchingFraction = 0.999;

struct GoldenCase {
  const char* node;
  int frame;
  const char* view;
  bool correctives;
  bool overrides;
  bool wireframe;
};

std::string golden_name(const GoldenCase& c) {
  return std::string(c.node) + "_" + std::to_string(c.frame) + "_" + c.view + (c.correctives ? "" : "_nocorr") +
         (c.overrides ? "_overrides" : "") + (c.wireframe ? "_wire" : "");
}

const std::vector<GoldenCase>& golden_cases() {
  static const std::vector<GoldenCase> cases = {
      {"actor", 100, "front", true, false, false},         {"actor", 106, "front", true, false, false},
      {"actor", 112, "three-quarter", true, false, false}, {"actor", 105, "mouth", true, false, false},
      {"actor", 105, "mouth", false, false, false},        {"actor", 118, "front", true, true, false},
      {"actor", 109, "left", true, false, true},           {"creature", 100, "front", true, false, false},
      {"creature", 106, "three-quarter", true, false, false}, {"creature", 105, "mouth", true, false, false},
      {"creature", 105, "mouth", false, false, false},     {"creature", 118, "front", true, true, false},
  };
  return cases;
}

render::RgbaImage render_case(const GoldenCase& c, render::OffscreenContext& gl) {
  const std::shared_ptr<const runtime::Clip> clip = test::procedural_runtime_clip();
  const int node = clip->find_node(c.node);
  EXPECT_GE(node, 0);
  runtime::GpuMorphFrame frame(clip, size_t(node));
  frame.set_correctives_enabled(c.correctives);
  if (c.overrides) {
    std::string error;
    EXPECT_TRUE(frame.set_overrides(test::golden_overrides("golden"), &error)) << error;
  }
  EXPECT_TRUE(frame.evaluate((c.frame - clip->time_origin_frame()) / clip->fps()));
  render::GpuMorphRenderer gpu(gl, clip->node(size_t(node)));
  gpu.morph(frame);
  render::ShadedStyle style;
  style.background = {34, 38, 46, 255};
  style.wireframe = c.wireframe;
  style.wireframe_width_px = 0.6f;
  return gpu.draw(render::clip_view_camera(clip->node(size_t(node)), c.view, kSize, kSize), style);
}

// The golden in grey, pixels outside the tolerance in red (brighter the larger the difference).
render::RgbaImage diff_image(const render::RgbaImage& golden, const render::RgbaImage& actual) {
  render::RgbaImage d(golden.width, golden.height);
  for (int y = 0; y < golden.height; ++y)
    for (int x = 0; x < golden.width; ++x) {
      const uint8_t* g = golden.at(x, y);
      const uint8_t* a = actual.at(x, y);
      int worst = 0;
      for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(int(g[c]) - int(a[c])));
      uint8_t* o = d.at(x, y);
      const uint8_t grey = uint8_t((g[0] + g[1] + g[2]) / 6);
      o[0] = worst > kChannelTolerance ? uint8_t(std::min(255, 128 + 8 * worst)) : grey;
      o[1] = o[2] = worst > kChannelTolerance ? 0 : grey;
    }
  return d;
}

fs::path golden_dir() { return fs::path(ORIS_SOURCE_DIR) / "tests" / "golden"; }

TEST(GoldenRender, ActorAndCreatureMatchTheGoldens) {
  const bool regenerate = std::getenv("ORIS_REGENERATE_GOLDENS") && std::string(std::getenv("ORIS_REGENERATE_GOLDENS")) == "1";
  render::OffscreenContext gl(kSize, kSize);
  for (const GoldenCase& c : golden_cases()) {
    const std::string name = golden_name(c);
    const render::RgbaImage actual = render_case(c, gl);
    const fs::path golden_path = golden_dir() / (name + ".png");
    if (regenerate) {
      render::write_png(actual, golden_path.string());
      std::printf("wrote %s (%ju bytes)\n", golden_path.c_str(), std::uintmax_t(fs::file_size(golden_path)));
      continue;
    }
    ASSERT_TRUE(fs::exists(golden_path)) << golden_path << " is missing: run scripts/regenerate-goldens.sh";
    const render::RgbaImage golden = render::read_png(golden_path.string());
    ASSERT_EQ(golden.width, actual.width) << name;
    ASSERT_EQ(golden.height, actual.height) << name;
    size_t matching = 0;
    int worst = 0;
    for (size_t i = 0; i < golden.pixels.size(); i += 4) {
      int d = 0;
      for (size_t k = 0; k < 3; ++k) d = std::max(d, std::abs(int(golden.pixels[i + k]) - int(actual.pixels[i + k])));
      matching += d <= kChannelTolerance;
      worst = std::max(worst, d);
    }
    const double fraction = double(matching) / (double(golden.width) * golden.height);
    if (fraction >= kMatchingFraction) continue;
    const fs::path failures = fs::current_path() / "golden_failures";
    fs::create_directories(failures);
    const fs::path actual_path = failures / (name + ".actual.png"), diff_path = failures / (name + ".diff.png");
    render::write_png(actual, actual_path.string());
    render::write_png(diff_image(golden, actual), diff_path.string());
    ADD_FAILURE() << name << ": " << 100.0 * fraction << "% of pixels within " << kChannelTolerance
                  << "/255 (at least " << 100.0 * kMatchingFraction << "% needed; worst difference " << worst
                  << "/255). Render: " << actual_path << ", diff: " << diff_path << ", golden: " << golden_path;
  }
}

// The goldens show what they claim: frames, correctives, overrides and nodes give other pictures.
TEST(GoldenRender, TheCasesDifferFromEachOther) {
  render::OffscreenContext gl(kSize, kSize);
  auto changed = [](const render::RgbaImage& a, const render::RgbaImage& b) {
    size_t n = 0;
    for (size_t i = 0; i < a.pixels.size(); i += 4)
      for (size_t k = 0; k < 3; ++k)
        if (std::abs(int(a.pixels[i + k]) - int(b.pixels[i + k])) > kChannelTolerance) {
          ++n;
          break;
        }
    return double(n) / (double(a.width) * a.height);
  };
  const auto& cases = golden_cases();
  std::vector<render::RgbaImage> images;
  for (const GoldenCase& c : cases) images.push_back(render_case(c, gl));
  for (size_t i = 0; i < cases.size(); ++i)
    for (size_t j = i + 1; j < cases.size(); ++j)
      EXPECT_GT(changed(images[i], images[j]), 1.0 - kMatchingFraction)
          << golden_name(cases[i]) << " and " << golden_name(cases[j]) << " should not pass for each other";
}

}  // namespace
