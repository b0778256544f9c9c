// `oris rig preview` on the real ICT-FaceKit rig (26,719 vertices) of the data fixtures: every view
// renders, and the front view sees most of the painted markers.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include "oris/render/png.h"
#include "run_oris.h"
#include "test_data.h"

namespace {

using oris::test::run_oris;

TEST(RigPreviewData, RendersTheIctAnnotationFromEveryView) {
  const std::string json = oris::test::build_data_dir() + "/ict/ict.rig.json";
  ORIS_REQUIRE_PATH(json);
  const auto dir = oris::test::fresh_temp_dir("rig_preview_ict");
  for (const char* view : {"front", "three-quarter", "left", "mouth", "eye_L", "eye_R"}) {
    const std::string png = (dir / (std::string(view) + ".png")).string();
    const auto run = run_oris({"rig", "preview", json, "--out", png, "--size", "512x512", "--view", view});
    ASSERT_EQ(run.exit_code, 0) << view << ": " << run.err;
    const oris::render::RgbaImage im = oris::render::read_png(png);
    EXPECT_EQ(im.width, 512);
    EXPECT_EQ(im.height, 512);
    if (std::string(view) == "front") {
      // "<out>: 512x512, view front, N of M markers visible, ..."
      int visible = 0, total = 0;
      const size_t at = run.out.find("view front, ");
      ASSERT_NE(at, std::string::npos) << run.out;
      ASSERT_EQ(std::sscanf(run.out.c_str() + at, "view front, %d of %d markers visible", &visible, &total), 2) << run.out;
      EXPECT_GE(total, 50);
      EXPECT_GE(visible, total * 8 / 10) << run.out;  // markers are painted on the face, which faces the camera
    }
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
