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

#include "golden_compare.h"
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
    test::expect_matches_golden(actual, golden_path, name, name);
  }
}

// The goldens show what they claim: frames, correctives, overrides and nodes give other pictures.
TEST(GoldenRender, TheCasesDifferFromEachOther) {
  render::OffscreenContext gl(kSize, kSize);

  const auto& cases = golden_cases();
  std::vector<render::RgbaImage> images;
  for (const GoldenCase& c : cases) images.push_back(render_case(c, gl));
  for (size_t i = 0; i < cases.size(); ++i)
    for (size_t j = i + 1; j < cases.size(); ++j)
      EXPECT_GT(test::changed_fraction(images[i], images[j]), 1.0 - test::kGoldenMatchingFraction)
          << golden_name(cases[i]) << " and " << golden_name(cases[j]) << " should not pass for each other";
}

}  // namespace
