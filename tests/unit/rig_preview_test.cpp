// `oris rig preview` (spec/cli.md): renders the procedural rig's annotation headless into a PNG of the
// asked size, from every view; bad usage exits 2, bad input 1, and neither leaves a picture behind.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "oris/render/png.h"
#include "run_oris.h"

namespace {

using oris::test::run_oris;
namespace fs = std::filesystem;

// The procedural rig and its description, made once by the `oris` commands themselves.
const fs::path& procedural_rig_json() {
  static const fs::path dir = oris::test::fresh_temp_dir("rig_preview");
  static const fs::path json = [] {
    const auto made = run_oris({"rig", "procedural", "--out", (dir / "face.glb").string()});
    EXPECT_EQ(made.exit_code, 0) << made.err;
    const auto annotated = run_oris({"rig", "annotate", (dir / "face.glb").string(), "--preset", "procedural", "--out",
                                     (dir / "face.rig.json").string()});
    EXPECT_EQ(annotated.exit_code, 0) << annotated.err;
    return dir / "face.rig.json";
  }();
  return json;
}

// Pixels whose colour is close to `r, g, b`.
int count_near(const oris::render::RgbaImage& im, int r, int g, int b, int tolerance) {
  int n = 0;
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x) {
      const auto p = im.pixel(x, y);
      n += std::abs(p.r - r) <= tolerance && std::abs(p.g - g) <= tolerance && std::abs(p.b - b) <= tolerance;
    }
  return n;
}

TEST(RigPreview, RendersEveryViewAtTheAskedSize) {
  const fs::path json = procedural_rig_json();
  ASSERT_TRUE(fs::exists(json));
  for (const char* view : {"front", "left", "right", "three-quarter", "mouth", "eye_L", "eye_R"}) {
    const fs::path png = json.parent_path() / (std::string(view) + ".png");
    const auto run = run_oris({"rig", "preview", json.string(), "--out", png.string(), "--size", "240x180", "--view", view});
    ASSERT_EQ(run.exit_code, 0) << view << ": " << run.err;
    const oris::render::RgbaImage im = oris::render::read_png(png.string());
    EXPECT_EQ(im.width, 240) << view;
    EXPECT_EQ(im.height, 180) << view;
  }
}

TEST(RigPreview, DrawsTheAnnotationOverTheFace) {
  const fs::path json = procedural_rig_json();
  const fs::path png = json.parent_path() / "annotated.png";
  ASSERT_EQ(run_oris({"rig", "preview", json.string(), "--out", png.string(), "--size", "640x640", "--no-legend"}).exit_code, 0);
  const oris::render::RgbaImage im = oris::render::read_png(png.string());
  // White marker dots, the upper lip's orange and the lids' cyan chains, the corneas' green rings.
  EXPECT_GT(count_near(im, 245, 245, 245, 12), 100);
  EXPECT_GT(count_near(im, 255, 150, 30, 40), 50);
  EXPECT_GT(count_near(im, 40, 210, 255, 40), 50);
  EXPECT_GT(count_near(im, 90, 255, 140, 40), 50);
  // The face fills the middle: the centre is not the background of the corners.
  const auto corner = im.pixel(2, 2), centre = im.pixel(320, 320);
  EXPECT_NE(std::abs(corner.r - centre.r) + std::abs(corner.g - centre.g) + std::abs(corner.b - centre.b), 0);
}

TEST(RigPreview, WeightsPoseTheRig) {
  const fs::path json = procedural_rig_json();
  const fs::path neutral = json.parent_path() / "neutral.png", open = json.parent_path() / "open.png";
  ASSERT_EQ(run_oris({"rig", "preview", json.string(), "--out", neutral.string(), "--size", "200x200", "--view", "mouth"}).exit_code, 0);
  const auto run = run_oris({"rig", "preview", json.string(), "--out", open.string(), "--size", "200x200", "--view", "mouth",
                             "--weights", "jawOpen=1"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(oris::render::read_png(neutral.string()).pixels, oris::render::read_png(open.string()).pixels);
}

TEST(RigPreview, BadUsageExitsTwoAndBadInputOneWithoutWritingAPicture) {
  const fs::path json = procedural_rig_json();
  const fs::path png = json.parent_path() / "never.png";
  struct Case {
    std::vector<std::string> extra;
    const char* mentions;
  };
  for (const Case& c : {Case{{"--view", "top"}, "--view"}, Case{{"--size", "12x9"}, "--size"},
                        Case{{"--size", "wide"}, "--size"}, Case{{"--weights", "notAShape=1"}, "notAShape"},
                        Case{{"--weights", "jawOpen=lots"}, "jawOpen"}, Case{{"--bogus"}, "--bogus"}}) {
    std::vector<std::string> args = {"rig", "preview", json.string(), "--out", png.string()};
    args.insert(args.end(), c.extra.begin(), c.extra.end());
    const auto run = run_oris(args);
    EXPECT_EQ(run.exit_code, 2) << c.mentions << ": " << run.err;
    EXPECT_NE(run.err.find(c.mentions), std::string::npos) << run.err;
  }
  const auto missing = run_oris({"rig", "preview", (json.parent_path() / "absent.rig.json").string(), "--out", png.string()});
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.err.find("absent.rig.json"), std::string::npos) << missing.err;
  EXPECT_FALSE(fs::exists(png));
}

}  // namespace
