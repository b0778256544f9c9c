// The viewer's Solver QA view (samples/viewer/capture_qa_view.h) on ICT-FaceKit: a frame of the facecap
// performance (the mouth most open) synthesized by `oris synth`, solved by `oris solve` (the blendshape
// fit alone, --no-correctives, to keep the test fast), and drawn on an OSMesa context through both
// helmet cameras. With ORIS_QA_VIEW_PNG_DIR set, the whole solve, and the pictures are written there
// (docs/images/solver-qa-ict-mouth.png is solver-qa-ict-mouth-hmc_left.png).
#include <gtest/gtest.h>

#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <vector>

#include "capture_qa_view.h"
#include "oris/importer/formats/capture_io.h"
#include "oris/importer/formats/point_cache_io.h"
#include "oris/importer/formats/load_rig.h"
#include "oris/importer/formats/rig_description_io.h"
#include "oris/importer/formats/weights_csv_io.h"
#include "oris/render/image.h"
#include "oris/render/offscreen_context.h"
#include "oris/render/png.h"
#include "run_oris.h"
#include "test_data.h"

using namespace oris::importer;

namespace {

namespace fs = std::filesystem;
using oris::test::run_oris;

std::string ict_rig_path() { return oris::test::build_data_dir() + "/ict/ict.rig.json"; }
std::string facecap_path() { return oris::test::shared_data_dir() + "/facecap/derived/facecap_weights_frames.csv"; }

std::vector<float> rig_units(const oris::importer::PointCache& cache, int frame, double unit_m) {
  const float* p = cache.sample(frame - static_cast<int>(cache.start_frame));
  std::vector<float> out(static_cast<size_t>(cache.point_count) * 3);
  for (size_t i = 0; i < out.size(); ++i) out[i] = static_cast<float>(p[i] / unit_m);
  return out;
}

TEST(CaptureQaViewIct, TheSolvedFrameReprojectsOntoTheTrackedMarkers) {
  ORIS_REQUIRE_PATH(ict_rig_path());
  ORIS_REQUIRE_PATH(facecap_path());
  const fs::path dir = oris::test::fresh_temp_dir("capture_qa_view_ict");
  // The facecap frame with the mouth most open, alone.
  const oris::importer::WeightsTable table = oris::importer::read_weights_csv(facecap_path());
  const auto jaw = std::find(table.names.begin(), table.names.end(), "jawOpen");
  ASSERT_NE(jaw, table.names.end());
  Eigen::Index row = 0;
  table.values.col(jaw - table.names.begin()).maxCoeff(&row);
  oris::importer::WeightsTable one;
  one.names = table.names;
  one.values = table.values.middleRows(row, 1);
  one.frames = {table.frames[static_cast<size_t>(row)]};
  const int frame = one.frames[0];
  oris::importer::write_weights_csv(one, (dir / "w.csv").string());
  const auto synth = run_oris({"synth", "--rig", ict_rig_path(), "--weights", (dir / "w.csv").string(), "--out",
                               (dir / "synth").string(), "--threads", "2", "--quiet"});
  ASSERT_EQ(synth.exit_code, 0) << synth.err;
  const char* png_dir = std::getenv("ORIS_QA_VIEW_PNG_DIR");
  std::vector<std::string> solve_args = {"solve", "--rig", ict_rig_path(), "--capture",
                                         (dir / "synth/capture.json").string(), "--out", (dir / "solved.glb").string(),
                                         "--pc2", (dir / "solved.pc2").string(), "--threads", "2", "--quiet"};
  // The blendshape fit alone (much faster), unless the pictures are wanted: those show the whole solve.
  if (!png_dir) solve_args.insert(solve_args.end(), {"--no-correctives", "--no-portable"});
  const auto solve = run_oris(solve_args);
  ASSERT_EQ(solve.exit_code, 0) << solve.err;

  const oris::importer::LoadedRig rig = oris::importer::load_rig(ict_rig_path());
  const oris::importer::Capture capture = oris::importer::read_capture((dir / "synth/capture.json").string());
  oris::importer::validate_capture_against_rig(capture, rig.description, "capture.json");
  const double unit_m = rig.rig.unit_m;
  const std::vector<float> truth = rig_units(oris::importer::read_point_cache((dir / "synth/truth.pc2").string()), frame, unit_m);
  const std::vector<float> solved = rig_units(oris::importer::read_point_cache((dir / "solved.pc2").string()), frame, unit_m);
  std::vector<float> neutral;
  for (int v = 0; v < rig.rig.vertex_count(); ++v)
    for (int c = 0; c < 3; ++c) neutral.push_back(static_cast<float>(rig.rig.neutral(v, c)));
  std::vector<std::uint32_t> triangles;
  for (int f = 0; f < rig.rig.triangles.rows(); ++f)
    for (int c = 0; c < 3; ++c) triangles.push_back(static_cast<std::uint32_t>(rig.rig.triangles(f, c)));
  const int nv = rig.rig.vertex_count(), nf = static_cast<int>(rig.rig.triangles.rows());

  oris::render::OffscreenContext gl(64, 64);
  const oris::viewer::CaptureQaStyle style;
  for (const oris::importer::Camera& camera : capture.cameras) {
    auto qa = [&](const std::vector<float>& mesh) {
      return oris::viewer::make_capture_qa_frame(capture, rig.description, frame, camera.name, mesh.data(), nv);
    };
    const auto f = qa(solved);
    const auto on_solved = oris::viewer::summarize(f);
    const auto on_truth = oris::viewer::summarize(qa(truth));
    const auto on_neutral = oris::viewer::summarize(qa(neutral));
    std::printf("%s\n  truth: %s\n  neutral: %s\n", oris::viewer::summary_text(f, on_solved).c_str(),
                oris::viewer::summary_text(f, on_truth).c_str(), oris::viewer::summary_text(f, on_neutral).c_str());
    EXPECT_GT(on_truth.compared, 30) << camera.name;
    EXPECT_LT(on_truth.mean_px, 0.7) << camera.name;  // synth noise: 0.3 px per axis
    EXPECT_LT(on_solved.mean_px, 1.5) << camera.name;
    EXPECT_GT(on_neutral.mean_px, 4.0 * on_solved.mean_px) << camera.name;
    EXPECT_GT(on_neutral.max_px, 20.0) << camera.name;

    // The QA view of `mesh` at the camera's size, read back top row first.
    auto draw = [&](const std::vector<float>& mesh, const oris::viewer::CaptureQaFrame& frame_data) {
      gl.bind_framebuffer(camera.width, camera.height);
      {
        oris::viewer::CaptureQaView view;
        view.draw(mesh.data(), nv, triangles.data(), nf, frame_data, {0, 0, camera.width, camera.height}, style);
      }
      oris::render::RgbaImage bottom_up(camera.width, camera.height), image(camera.width, camera.height);
      glPixelStorei(GL_PACK_ALIGNMENT, 1);
      glReadPixels(0, 0, camera.width, camera.height, GL_RGBA, GL_UNSIGNED_BYTE, bottom_up.pixels.data());
      EXPECT_EQ(glGetError(), static_cast<GLenum>(GL_NO_ERROR));
      for (int y = 0; y < camera.height; ++y)
        std::copy_n(bottom_up.at(0, camera.height - 1 - y), static_cast<size_t>(camera.width) * 4, image.at(0, y));
      return image;
    };
    const oris::render::RgbaImage image = draw(solved, f);
    // Every tracked dot is drawn where the capture has it (the dots are drawn last, over everything).
    for (const auto& m : f.markers) {
      if (!m.tracked) continue;
      const auto p = image.pixel(static_cast<int>(std::floor(m.tracked_px.x())), static_cast<int>(std::floor(m.tracked_px.y())));
      EXPECT_NEAR(p.r, std::lround(style.tracked_color[0] * 255.0f), 2) << m.name;
      EXPECT_NEAR(p.g, std::lround(style.tracked_color[1] * 255.0f), 2) << m.name;
      EXPECT_NEAR(p.b, std::lround(style.tracked_color[2] * 255.0f), 2) << m.name;
    }
    if (const char* out = png_dir) {
      oris::render::write_png(image, (fs::path(out) / ("solver-qa-ict-" + camera.name + ".png")).string());
      // The neutral against the same capture: what a failed solve looks like.
      const oris::render::RgbaImage failed = draw(neutral, qa(neutral));
      oris::render::write_png(failed, (fs::path(out) / ("solver-qa-ict-neutral-" + camera.name + ".png")).string());
      // The mouth at full size, the solve beside the neutral: the lip curves' box and 90 px around it.
      Eigen::Vector2d lo(camera.width, camera.height), hi(0.0, 0.0);
      for (const auto& c : f.curves)
        if (c.contour.rfind("lip", 0) == 0)
          for (const auto& p : c.points) {
            lo = lo.cwiseMin(p);
            hi = hi.cwiseMax(p);
          }
      if (hi.x() > lo.x()) {
        const int x0 = std::max(0, static_cast<int>(lo.x()) - 90), y0 = std::max(0, static_cast<int>(lo.y()) - 90);
        const int w = std::min(camera.width, static_cast<int>(hi.x()) + 90) - x0;
        const int h = std::min(camera.height, static_cast<int>(hi.y()) + 90) - y0;
        oris::render::RgbaImage pair(2 * w + 8, h, {255, 255, 255, 255});
        for (int y = 0; y < h; ++y) {
          std::copy_n(image.at(x0, y0 + y), static_cast<size_t>(w) * 4, pair.at(0, y));
          std::copy_n(failed.at(x0, y0 + y), static_cast<size_t>(w) * 4, pair.at(w + 8, y));
        }
        oris::render::write_png(pair, (fs::path(out) / ("solver-qa-ict-mouth-" + camera.name + ".png")).string());
      }
    }
  }
  std::error_code ec;
  if (!::testing::Test::HasFailure()) fs::remove_all(dir, ec);
}

}  // namespace
