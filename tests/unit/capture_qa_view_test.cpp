// The viewer's Solver QA view (samples/viewer/capture_qa_view.h) on a synthetic capture of the
// procedural rig made by `oris synth`, drawn on an OSMesa context with the ground-truth mesh and the
// neutral: where the dots, crosses and curves land in the read-back picture, and the reprojection
// summary; the footage backdrop behind them (footage_backdrop.h), undistorted through the camera's lens.
#include <gtest/gtest.h>

#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <vector>

#include "capture_qa_view.h"
#include "footage_backdrop.h"
#include "oris/importer/core/atomic_file.h"
#include "oris/importer/core/input_error.h"
#include "oris/importer/core/lens.h"
#include "oris/importer/footage/footage_image.h"
#include <opencv2/imgproc.hpp>
#include "oris/importer/core/camera_projection.h"
#include "oris/importer/formats/capture_io.h"
#include "oris/importer/formats/point_cache_io.h"
#include "oris/importer/formats/load_rig.h"
#include "oris/importer/formats/rig_description_io.h"
#include "oris/importer/formats/weights_csv_io.h"
#include "oris/render/camera.h"
#include "oris/render/image.h"
#include "oris/render/offscreen_context.h"
#include "oris/render/png.h"
#include "oris/synth/synth_script.h"
#include "procedural_shot.h"  // RemoveDirIfAllPassed
#include "run_oris.h"

using namespace oris::importer;

namespace {

namespace fs = std::filesystem;
using oris::test::run_oris;
using oris::viewer::CaptureQaFrame;
using oris::viewer::CaptureQaStyle;
using oris::viewer::CaptureQaView;
using oris::viewer::QaViewport;

constexpr int kFrame = 1001;  // row 140 of the scripted performance: the mouth opening wide

// The procedural rig and a 2-frame capture (script rows 140..141 as frames 1001..1002) with its truth,
// through `oris` itself (default marker noise 0.3 px, dropout 2 %).
struct QaShot {
  fs::path dir;
  oris::importer::LoadedRig rig;
  oris::importer::Capture capture;
  oris::importer::PointCache truth;
  std::vector<std::uint32_t> triangles;
  std::vector<float> truth_frame;    // #V x 3 rig units, frame kFrame
  std::vector<float> neutral_frame;  // #V x 3 rig units
};

const QaShot& shot() {
  static const QaShot s = [] {
    QaShot k;
    k.dir = oris::test::fresh_temp_dir("capture_qa_view");
    const fs::path glb = k.dir / "procedural.glb", rig = k.dir / "procedural.rig.json", weights = k.dir / "w.csv",
                   out = k.dir / "synth";
    EXPECT_EQ(run_oris({"rig", "procedural", "--out", glb.string()}).exit_code, 0);
    EXPECT_EQ(run_oris({"rig", "annotate", glb.string(), "--preset", "procedural", "--out", rig.string()}).exit_code, 0);
    const oris::importer::WeightsTable script = oris::synth::scripted_performance();
    oris::importer::WeightsTable slice;
    slice.names = script.names;
    slice.values = script.values.middleRows(140, 2);
    slice.frames = {kFrame, kFrame + 1};
    oris::importer::write_weights_csv(slice, weights.string());
    const auto synth = run_oris({"synth", "--rig", rig.string(), "--weights", weights.string(), "--out", out.string(),
                                 "--threads", "2", "--quiet"});
    EXPECT_EQ(synth.exit_code, 0) << synth.err;
    k.rig = oris::importer::load_rig(rig.string());
    k.capture = oris::importer::read_capture((out / "capture.json").string());
    k.truth = oris::importer::read_point_cache((out / "truth.pc2").string());
    const auto& mesh = k.rig.rig;
    for (int f = 0; f < mesh.triangles.rows(); ++f)
      for (int c = 0; c < 3; ++c) k.triangles.push_back(static_cast<std::uint32_t>(mesh.triangles(f, c)));
    const int sample = kFrame - static_cast<int>(k.truth.start_frame);
    const float* t = k.truth.sample(sample);
    for (int i = 0; i < k.truth.point_count * 3; ++i) k.truth_frame.push_back(static_cast<float>(t[i] / mesh.unit_m));
    for (int v = 0; v < mesh.vertex_count(); ++v)
      for (int c = 0; c < 3; ++c) k.neutral_frame.push_back(static_cast<float>(mesh.neutral(v, c)));
    return k;
  }();
  static const oris::test::RemoveDirIfAllPassed cleanup{s.dir};
  return s;
}

const oris::importer::Camera& first_camera() { return shot().capture.cameras.at(0); }

CaptureQaFrame qa_frame(const std::vector<float>& mesh, int frame = kFrame,
                        const std::string& camera = first_camera().name) {
  const QaShot& s = shot();
  return oris::viewer::make_capture_qa_frame(s.capture, s.rig.description, frame, camera, mesh.data(),
                                             static_cast<int>(mesh.size() / 3));
}

// The QA view of `frame` with `mesh`, drawn into a `width` x `height` framebuffer at `viewport`,
// read back top row first (image order).
oris::render::RgbaImage draw_qa(const std::vector<float>& mesh, const CaptureQaFrame& frame, int width, int height,
                                const QaViewport& viewport, const CaptureQaStyle& style,
                                const oris::viewer::QaBackdrop* backdrop = nullptr) {
  static oris::render::OffscreenContext gl(64, 64);
  gl.bind_framebuffer(width, height);
  glClearColor(0.0f, 0.0f, 0.0f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  {
    CaptureQaView view;
    view.draw(mesh.data(), static_cast<int>(mesh.size() / 3), shot().triangles.data(),
              static_cast<int>(shot().triangles.size() / 3), frame, viewport, style, backdrop);
  }
  oris::render::RgbaImage bottom_up(width, height);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, bottom_up.pixels.data());
  EXPECT_EQ(glGetError(), static_cast<GLenum>(GL_NO_ERROR));
  oris::render::RgbaImage image(width, height);
  for (int y = 0; y < height; ++y)
    std::copy_n(bottom_up.at(0, height - 1 - y), static_cast<size_t>(width) * 4, image.at(0, y));
  return image;
}

oris::render::RgbaImage draw_qa_full_size(const std::vector<float>& mesh, const CaptureQaFrame& frame,
                                          const CaptureQaStyle& style) {
  return draw_qa(mesh, frame, frame.camera.width, frame.camera.height,
                 {0, 0, frame.camera.width, frame.camera.height}, style);
}

bool has_color(const oris::render::RgbaImage& image, int x, int y, const std::array<float, 4>& c) {
  if (x < 0 || y < 0 || x >= image.width || y >= image.height) return false;
  const oris::render::Rgba8 p = image.pixel(x, y);
  auto near = [](std::uint8_t v, float f) { return std::abs(int{v} - static_cast<int>(std::lround(f * 255.0f))) <= 2; };
  return near(p.r, c[0]) && near(p.g, c[1]) && near(p.b, c[2]);
}

bool has_color_near(const oris::render::RgbaImage& image, const Eigen::Vector2d& px, int reach,
                    const std::array<float, 4>& c) {
  const int x0 = static_cast<int>(std::floor(px.x())), y0 = static_cast<int>(std::floor(px.y()));
  for (int dy = -reach; dy <= reach; ++dy)
    for (int dx = -reach; dx <= reach; ++dx)
      if (has_color(image, x0 + dx, y0 + dy, c)) return true;
  return false;
}

// The marker's skin point on `mesh` (rig units) projected through the camera: the test's own
// reference, through the importer's projection.
Eigen::Vector2d reference_projection(const std::string& marker, const std::vector<float>& mesh,
                                     const oris::importer::Camera& camera) {
  for (const oris::importer::MarkerPoint& m : shot().rig.description.markers) {
    if (m.name != marker) continue;
    Eigen::Vector3d x = Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k) {
      const size_t v = static_cast<size_t>(m.vertices[static_cast<size_t>(k)]);
      x += m.weights[static_cast<size_t>(k)] * Eigen::Vector3d(mesh[v * 3], mesh[v * 3 + 1], mesh[v * 3 + 2]);
    }
    return oris::importer::project(camera.projection, x);
  }
  ADD_FAILURE() << "no marker " << marker;
  return Eigen::Vector2d::Zero();
}

// The test's style: longer cross arms than the dots' radius, so each cross shows around its dot.
CaptureQaStyle test_style() {
  CaptureQaStyle style;
  style.tracked_radius_px = 2.0f;
  style.solved_cross_half_px = 7.0f;
  style.solved_cross_width_px = 1.5f;
  return style;
}

TEST(CaptureQaFrame, PairsTheTrackedMarkersOfTheCameraWithTheSolvedMeshsMarkers) {
  const CaptureQaFrame f = qa_frame(shot().truth_frame);
  EXPECT_TRUE(f.in_capture);
  EXPECT_EQ(f.frame, kFrame);
  EXPECT_EQ(f.camera.name, first_camera().name);
  const auto& frames = shot().capture.frames;
  const auto& tracked = frames.at(0).markers.at(first_camera().name);
  ASSERT_EQ(frames.at(0).frame, kFrame);
  EXPECT_EQ(f.markers.size(), shot().rig.description.markers.size());  // every tracked marker is described
  int tracked_count = 0;
  for (const auto& m : f.markers) {
    if (!m.tracked) continue;
    ++tracked_count;
    ASSERT_TRUE(tracked.count(m.name)) << m.name;
    EXPECT_EQ(m.tracked_px, tracked.at(m.name)) << m.name;
    ASSERT_TRUE(m.solved_in_front) << m.name;
    EXPECT_LT((m.solved_px - reference_projection(m.name, shot().truth_frame, f.camera)).norm(), 1e-6) << m.name;
    EXPECT_NEAR(m.error_px, (m.solved_px - m.tracked_px).norm(), 1e-12);
  }
  EXPECT_EQ(tracked_count, static_cast<int>(tracked.size()));
  EXPECT_GT(tracked_count, 20);
  size_t curves = 0;
  for (const auto& c : frames.at(0).curves) curves += c.camera == first_camera().name;
  EXPECT_EQ(f.curves.size(), curves);
  EXPECT_GT(curves, 0u);
}

TEST(CaptureQaFrame, ReprojectionErrorIsSmallOnTheTruthAndLargeOnTheNeutral) {
  for (const oris::importer::Camera& camera : shot().capture.cameras) {
    const auto truth = oris::viewer::summarize(qa_frame(shot().truth_frame, kFrame, camera.name));
    const auto neutral = oris::viewer::summarize(qa_frame(shot().neutral_frame, kFrame, camera.name));
    // Synth noise: 0.3 px per axis, so a mean distance of about 0.38 px.
    EXPECT_GT(truth.compared, 20) << camera.name;
    EXPECT_EQ(truth.compared, truth.tracked) << camera.name;
    EXPECT_LT(truth.mean_px, 0.7) << camera.name;
    EXPECT_LT(truth.max_px, 2.0) << camera.name;
    EXPECT_GE(truth.rms_px, truth.mean_px);
    EXPECT_GT(neutral.mean_px, 8.0 * truth.mean_px) << camera.name;
    EXPECT_GT(neutral.max_px, 20.0) << camera.name;
    const std::string line = oris::viewer::summary_text(qa_frame(shot().truth_frame, kFrame, camera.name), truth);
    EXPECT_NE(line.find(camera.name), std::string::npos) << line;
    EXPECT_NE(line.find("mean"), std::string::npos) << line;
  }
}

TEST(CaptureQaFrame, AFrameOutsideTheCaptureHasOnlySolvedMarkers) {
  const CaptureQaFrame f = qa_frame(shot().truth_frame, kFrame + 50);
  EXPECT_FALSE(f.in_capture);
  EXPECT_TRUE(f.curves.empty());
  for (const auto& m : f.markers) EXPECT_FALSE(m.tracked) << m.name;
  EXPECT_EQ(oris::viewer::summarize(f).compared, 0);
  EXPECT_NE(oris::viewer::summary_text(f).find("no tracking"), std::string::npos);
}

TEST(CaptureQaFrame, RefusesAnUnknownCameraAndAMeshTooSmallForTheMarkers) {
  EXPECT_THROW(qa_frame(shot().truth_frame, kFrame, "no_such_camera"), std::invalid_argument);
  const std::vector<float> tiny(9, 0.0f);
  EXPECT_THROW(qa_frame(tiny), std::invalid_argument);
}

TEST(CaptureQaFrame, FitsTheCameraImageInsideTheViewportKeepingItsAspect) {
  oris::importer::Camera c;
  c.width = 1920;
  c.height = 1080;
  const QaViewport wide = oris::viewer::fit_camera_image(c, {0, 0, 800, 800});
  EXPECT_EQ(wide.x, 0);
  EXPECT_EQ(wide.width, 800);
  EXPECT_EQ(wide.height, 450);
  EXPECT_EQ(wide.y, 175);
  const QaViewport tall = oris::viewer::fit_camera_image(c, {10, 20, 3840, 1080});
  EXPECT_EQ(tall.width, 1920);
  EXPECT_EQ(tall.height, 1080);
  EXPECT_EQ(tall.x, 10 + 960);
  EXPECT_EQ(tall.y, 20);
}

TEST(CaptureQaView, DrawsTheTrackedDotsWhereTheCaptureHasThem) {
  const CaptureQaStyle style = test_style();
  const CaptureQaFrame f = qa_frame(shot().truth_frame);
  const auto image = draw_qa_full_size(shot().truth_frame, f, style);
  int checked = 0;
  for (const auto& m : f.markers) {
    if (!m.tracked) continue;
    ++checked;
    const int x = static_cast<int>(std::floor(m.tracked_px.x())), y = static_cast<int>(std::floor(m.tracked_px.y()));
    EXPECT_TRUE(has_color(image, x, y, style.tracked_color)) << m.name << " at " << m.tracked_px.transpose();
    // The dot is about 2 px in radius: 5 px away along the diagonal (no cross arm there) is no dot.
    EXPECT_FALSE(has_color(image, x + 4, y + 4, style.tracked_color) && has_color(image, x - 4, y - 4, style.tracked_color))
        << m.name;
  }
  EXPECT_GT(checked, 20);
  // The mesh is drawn: a good part of the picture is neither background nor overlay.
  int surface = 0;
  for (int y = 0; y < image.height; y += 4)
    for (int x = 0; x < image.width; x += 4) {
      const auto p = image.pixel(x, y);
      const bool background = has_color(image, x, y, style.background);
      surface += !background && p.r > p.b;  // the skin colour is reddish, the overlays are not
    }
  EXPECT_GT(surface, (image.width / 4) * (image.height / 4) / 20);
}

TEST(CaptureQaView, DrawsTheMeshWhereTheRenderersOwnCameraSeesIt) {
  // The mesh alone (no overlays) against oris_render's depth render through the same camera: the same
  // pixels are covered, up to the silhouette's edge pixels.
  CaptureQaFrame f = qa_frame(shot().truth_frame);
  f.markers.clear();
  f.curves.clear();
  const CaptureQaStyle style;
  const auto image = draw_qa_full_size(shot().truth_frame, f, style);

  const auto& mesh = shot().rig.rig;
  oris::render::Vertices vertices(mesh.vertex_count(), 3);
  for (int v = 0; v < mesh.vertex_count(); ++v)
    for (int c = 0; c < 3; ++c) vertices(v, c) = shot().truth_frame[static_cast<size_t>(v) * 3 + c];
  oris::render::PinholeCamera camera;
  camera.projection = f.camera.projection;
  camera.width = f.camera.width;
  camera.height = f.camera.height;
  double lo = INFINITY, hi = 0.0;
  for (int v = 0; v < mesh.vertex_count(); ++v) {
    const double d = oris::render::camera_depth(camera.projection, vertices.row(v).transpose());
    lo = std::min(lo, d);
    hi = std::max(hi, d);
  }
  ASSERT_GT(lo, 0.0);
  camera.near_depth = 0.5 * lo;
  camera.far_depth = 2.0 * hi;
  oris::render::OffscreenContext gl(camera.width, camera.height);
  const oris::render::DepthImage depth = gl.render_depth(vertices, mesh.triangles, camera);

  long covered = 0, agree = 0, disagree = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const bool surface = std::isfinite(depth.at(x, y));
      const bool drawn = !has_color(image, x, y, style.background);
      covered += surface;
      if (surface == drawn) {
        agree += surface;
        continue;
      }
      bool edge = false;  // a pixel next to the silhouette may go either way
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int u = std::clamp(x + dx, 0, image.width - 1), w = std::clamp(y + dy, 0, image.height - 1);
          edge = edge || std::isfinite(depth.at(u, w)) != surface;
        }
      disagree += !edge;
    }
  EXPECT_GT(covered, static_cast<long>(image.width) * image.height / 10);
  EXPECT_GT(agree, covered * 98 / 100);
  EXPECT_EQ(disagree, 0);
}

// The centroid of the pixels of colour `c` within `reach` pixels of `centre`, and their count.
Eigen::Vector2d color_centroid(const oris::render::RgbaImage& image, const Eigen::Vector2d& centre, int reach,
                               const std::array<float, 4>& c, int* count) {
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  *count = 0;
  const int x0 = static_cast<int>(std::floor(centre.x())), y0 = static_cast<int>(std::floor(centre.y()));
  for (int dy = -reach; dy <= reach; ++dy)
    for (int dx = -reach; dx <= reach; ++dx)
      if (has_color(image, x0 + dx, y0 + dy, c)) {
        sum += Eigen::Vector2d(x0 + dx + 0.5, y0 + dy + 0.5);
        ++*count;
      }
  return *count ? Eigen::Vector2d(sum / *count) : Eigen::Vector2d(centre);
}

TEST(CaptureQaView, DrawsTheTruthMeshsSolvedCrossesOnTheTrackedDots) {
  const CaptureQaStyle style = test_style();
  const CaptureQaFrame f = qa_frame(shot().truth_frame);
  const auto image = draw_qa_full_size(shot().truth_frame, f, style);
  int checked = 0;
  for (const auto& m : f.markers) {
    if (!m.tracked) continue;
    bool isolated = true;  // no other marker's overlays within reach
    for (const auto& o : f.markers)
      if (&o != &m && o.tracked && (o.tracked_px - m.tracked_px).norm() < 24.0) isolated = false;
    if (!isolated) continue;
    int count = 0;
    const Eigen::Vector2d centroid = color_centroid(image, m.tracked_px, 11, style.solved_color, &count);
    ASSERT_GT(count, 12) << m.name << ": no cross around the tracked dot";
    EXPECT_LT((centroid - reference_projection(m.name, shot().truth_frame, f.camera)).norm(), 0.75) << m.name;
    // Synth noise aside: as far from the tracked dot as the truth's projection is (0.3 px noise per axis).
    EXPECT_LT((centroid - m.tracked_px).norm(), m.error_px + 0.75) << m.name;
    EXPECT_LT(m.error_px, 2.0) << m.name;
    ++checked;
  }
  EXPECT_GT(checked, 5);
}

TEST(CaptureQaView, DrawsTheNeutralsCrossesAwayFromTheTrackedDotsJoinedByErrorLines) {
  const CaptureQaStyle style = test_style();
  const CaptureQaFrame f = qa_frame(shot().neutral_frame);
  const auto image = draw_qa_full_size(shot().neutral_frame, f, style);
  const oris::viewer::QaMarker* worst = nullptr;
  for (const auto& m : f.markers)
    if (m.compared() && (!worst || m.error_px > worst->error_px)) worst = &m;
  ASSERT_NE(worst, nullptr);
  ASSERT_GT(worst->error_px, 20.0);
  int count = 0;
  const Eigen::Vector2d centroid = color_centroid(image, worst->solved_px, 8, style.solved_color, &count);
  EXPECT_GT(count, 12) << worst->name;
  EXPECT_LT((centroid - reference_projection(worst->name, shot().neutral_frame, f.camera)).norm(), 1.5) << worst->name;
  // The error line: its middle, away from both ends, is drawn in its colour (unless another overlay
  // covers it there).
  const Eigen::Vector2d middle = 0.5 * (worst->solved_px + worst->tracked_px);
  EXPECT_TRUE(has_color_near(image, middle, 1, style.error_line_color) ||
              has_color_near(image, middle, 1, style.tracked_color) || has_color_near(image, middle, 1, style.curve_color))
      << worst->name << " line middle " << middle.transpose();
}

TEST(CaptureQaView, DrawsTheTracedCurvesAlongTheirPoints) {
  const CaptureQaStyle style;  // the default style: 1.5 px curves
  const CaptureQaFrame f = qa_frame(shot().truth_frame);
  const auto image = draw_qa_full_size(shot().truth_frame, f, style);
  int on = 0, checked = 0, off_side = 0, off_checked = 0;
  for (const auto& c : f.curves)
    for (size_t i = 0; i < c.points.size(); ++i) {
      const Eigen::Vector2d& p = c.points[i];
      bool near_marker = false;  // dots, crosses and error lines are drawn over the curves
      for (const auto& m : f.markers)
        if ((m.tracked && (m.tracked_px - p).norm() < 10.0) || (m.solved_in_front && (m.solved_px - p).norm() < 10.0))
          near_marker = true;
      if (near_marker) continue;
      ++checked;
      on += has_color_near(image, p, 1, style.curve_color);
      // 6 px to the side of the curve is not on it (unless another curve passes there).
      const Eigen::Vector2d d = c.points[std::min(i + 1, c.points.size() - 1)] - c.points[i > 0 ? i - 1 : 0];
      if (d.norm() > 0.0) {
        const Eigen::Vector2d side = p + 6.0 * Eigen::Vector2d(-d.y(), d.x()).normalized();
        ++off_checked;
        off_side += has_color(image, static_cast<int>(std::floor(side.x())), static_cast<int>(std::floor(side.y())),
                              style.curve_color);
      }
    }
  ASSERT_GT(checked, 20);
  EXPECT_GE(on, checked * 97 / 100) << on << " of " << checked;
  EXPECT_LE(off_side, off_checked / 5) << off_side << " of " << off_checked;
}

TEST(CaptureQaView, ScalesThePictureIntoAViewportOfAnotherSize) {
  const CaptureQaStyle style = test_style();
  const CaptureQaFrame f = qa_frame(shot().truth_frame);
  // 1920 x 1080 into the viewport (20, 80, 960 x 600) of a 1000 x 700 window: 960 x 540 (scale 1/2) at
  // x 20, y 110 (GL, y up), the rest of the window untouched.
  const QaViewport viewport{20, 80, 960, 600};
  const auto image = draw_qa(shot().truth_frame, f, 1000, 700, viewport, style);
  const QaViewport fit = oris::viewer::fit_camera_image(f.camera, viewport);
  ASSERT_EQ(fit.width, 960);
  ASSERT_EQ(fit.height, 540);
  ASSERT_EQ(fit.x, 20);
  ASSERT_EQ(fit.y, 110);
  const int top = 700 - (fit.y + fit.height);  // image-order row of the picture's top
  int checked = 0;
  for (const auto& m : f.markers) {
    if (!m.tracked) continue;
    const Eigen::Vector2d window(fit.x + 0.5 * m.tracked_px.x(), top + 0.5 * m.tracked_px.y());
    EXPECT_TRUE(has_color_near(image, window, 1, style.tracked_color)) << m.name;
    ++checked;
    // At half size the overlays shrink to half (overlay_min_scale 0.5): a dot of radius 1 px covers
    // about 3 pixels, not the 12 or so of a 2 px one.
    int dot = 0;
    for (int dy = -3; dy <= 3; ++dy)
      for (int dx = -3; dx <= 3; ++dx)
        dot += has_color(image, static_cast<int>(window.x()) + dx, static_cast<int>(window.y()) + dy, style.tracked_color);
    bool isolated = true;
    for (const auto& o : f.markers)
      if (&o != &m && o.tracked && (o.tracked_px - m.tracked_px).norm() < 16.0) isolated = false;
    if (isolated) {
      EXPECT_LE(dot, 6) << m.name;
    }
  }
  EXPECT_GT(checked, 20);
  const std::array<float, 4> black{0.0f, 0.0f, 0.0f, 1.0f};
  EXPECT_TRUE(has_color(image, 10, 350, black));       // left of the picture: untouched
  EXPECT_TRUE(has_color(image, 990, 350, black));      // right of it
  EXPECT_TRUE(has_color(image, 500, top - 2, black));  // above it
  EXPECT_TRUE(has_color(image, 500, top + 542, black));  // below it
  EXPECT_TRUE(has_color(image, 22, top + 2, style.background));  // inside it, top-left corner
  if (const char* png = std::getenv("ORIS_QA_VIEW_PNG")) oris::render::write_png(image, png);
}

TEST(CaptureQaView, DrawsTheFootageBackdropInsteadOfTheMeshUnderTheOverlays) {
  const CaptureQaStyle style = test_style();
  const CaptureQaFrame f = qa_frame(shot().truth_frame);
  const int w = f.camera.width, h = f.camera.height;
  std::vector<std::uint8_t> rgb(size_t(w) * size_t(h) * 3);
  auto checker = [](int x, int y) { return std::uint8_t(((x / 16 + y / 16) % 2) ? 220 : 30); };
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c) rgb[(size_t(y) * size_t(w) + size_t(x)) * 3 + size_t(c)] = std::uint8_t(checker(x, y) + 5 * c);
  const oris::viewer::QaBackdrop backdrop{w, h, rgb.data()};
  const auto image = draw_qa(shot().truth_frame, f, w, h, {0, 0, w, h}, style, &backdrop);
  // Away from the overlays every pixel is the footage's (texel centres on pixel centres), the mesh not drawn.
  int checked = 0, same = 0;
  for (int y = 1; y < h; y += 7)
    for (int x = 1; x < w; x += 7) {
      if (has_color_near(image, Eigen::Vector2d(x + 0.5, y + 0.5), 2, style.tracked_color) ||
          has_color_near(image, Eigen::Vector2d(x + 0.5, y + 0.5), 2, style.solved_color) ||
          has_color_near(image, Eigen::Vector2d(x + 0.5, y + 0.5), 2, style.curve_color) ||
          has_color_near(image, Eigen::Vector2d(x + 0.5, y + 0.5), 2, style.error_line_color))
        continue;
      ++checked;
      const auto p = image.pixel(x, y);
      same += std::abs(int(p.r) - checker(x, y)) <= 1 && std::abs(int(p.b) - checker(x, y) - 10) <= 1;
    }
  EXPECT_GT(checked, 500);
  EXPECT_GE(same, checked - checked / 50) << "of " << checked << " pixels";
  // The overlays are still drawn over it.
  for (const auto& m : f.markers) {
    if (m.tracked) {
      EXPECT_TRUE(has_color_near(image, m.tracked_px, 1, style.tracked_color)) << m.name;
    }
  }
  const oris::viewer::QaBackdrop wrong{w / 2, h, rgb.data()};
  static oris::render::OffscreenContext gl(64, 64);
  gl.bind_framebuffer(64, 64);
  CaptureQaView view;
  EXPECT_THROW(view.draw(shot().truth_frame.data(), int(shot().truth_frame.size() / 3), shot().triangles.data(),
                         int(shot().triangles.size() / 3), f, {0, 0, 64, 64}, style, &wrong),
               std::invalid_argument);
}

TEST(FootageBackdrop, UndistortsTheFootageThroughTheCaptureCamerasLensAndAllowsDroppedFrames) {
  const fs::path dir = oris::test::fresh_temp_dir("footage_backdrop");
  Camera camera;
  camera.name = "hmc_left";
  camera.width = 320;
  camera.height = 180;
  camera.intrinsics = Intrinsics{150.0, 150.0, 161.0, 89.0};
  camera.distortion = Distortion{{-0.2, 0.03, 0.001, -0.0005, 0.0}};
  Pose pose = Pose::Zero();
  pose.leftCols<3>().setIdentity();
  camera.pose = pose;
  camera.projection = compose_projection(*camera.intrinsics, pose);
  // The sensor sees a bright 3 x 3 spot where the lens puts the ideal pixel (40.5, 30.5): near a corner, where
  // the barrel pulls it about 10 px towards the centre.
  const Eigen::Vector2d ideal(40.5, 30.5), sensor = distort_pixel(camera.lens(), ideal);
  ASSERT_GT((sensor - ideal).norm(), 5.0);
  cv::Mat footage(camera.height, camera.width, CV_8UC1, cv::Scalar(10));
  cv::rectangle(footage, cv::Rect(int(sensor.x()) - 1, int(sensor.y()) - 1, 3, 3), cv::Scalar(250), cv::FILLED);
  write_file_atomically((dir / "frame.0001.png").string(), encode_footage_png(footage));
  oris::viewer::FootageBackdrop backdrop(camera, (dir / "frame.%04d.png").string(), 1);
  const std::optional<oris::viewer::QaBackdrop> b = backdrop.frame(1);
  ASSERT_TRUE(b);
  ASSERT_EQ(b->width, 320);
  ASSERT_EQ(b->height, 180);
  double sum = 0.0;
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  for (int y = 0; y < b->height; ++y)
    for (int x = 0; x < b->width; ++x) {
      const double v = std::max(0, int(b->rgb[(size_t(y) * 320 + size_t(x)) * 3]) - 10);
      sum += v;
      centroid += v * Eigen::Vector2d(x + 0.5, y + 0.5);
    }
  ASSERT_GT(sum, 0.0);
  centroid /= sum;
  const Eigen::Vector2d spot_centre = Eigen::Vector2d(int(sensor.x()), int(sensor.y())) + Eigen::Vector2d(0.5, 0.5);
  const Eigen::Vector2d expected = undistort_pixel(camera.lens(), spot_centre).value();
  EXPECT_LT((centroid - expected).norm(), 0.35) << centroid.transpose() << " vs " << expected.transpose();
  EXPECT_FALSE(backdrop.frame(2)) << "frame 2 is not on disk: a dropped frame";
  write_file_atomically((dir / "frame.0003.png").string(), encode_footage_png(cv::Mat(90, 160, CV_8UC1, cv::Scalar(0))));
  try {
    (void)backdrop.frame(3);
    ADD_FAILURE() << "a frame of another size";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("frame.0003.png"), std::string::npos) << e.what();
  }
}

TEST(CaptureQaView, RefusesATriangleOutsideTheMesh) {
  static oris::render::OffscreenContext gl(64, 64);
  gl.bind_framebuffer(64, 64);
  CaptureQaView view;
  const std::vector<float> mesh(9, 0.0f);
  const std::vector<std::uint32_t> triangles = {0, 1, 3};
  CaptureQaFrame f;
  f.camera = first_camera();
  EXPECT_THROW(view.draw(mesh.data(), 3, triangles.data(), 1, f, {0, 0, 64, 64}), std::invalid_argument);
}

}  // namespace
