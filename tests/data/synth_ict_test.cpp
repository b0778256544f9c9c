// oris synth on ICT-FaceKit driven by the facecap performance: labels, helmet cameras that see the
// whole face, markers equal to their projections without noise, traced curves on a 4x finer outline.
#include <gtest/gtest.h>

#include <filesystem>

#include "oris/importer/formats/load_rig.h"
#include "oris/importer/formats/rig_description_io.h"
#include "oris/importer/formats/weight_columns.h"
#include "oris/importer/formats/weights_csv_io.h"
#include "oris/render/camera.h"
#include "oris/synth/curve_tracing.h"
#include "oris/synth/helmet_cameras.h"
#include "oris/render/png.h"
#include "oris/synth/synth_camera.h"
#include "oris/synth/synth_picture.h"
#include "oris/synth/synthesize.h"
#include "test_data.h"

namespace {

using namespace oris;
using namespace oris::importer;
using namespace oris::synth;
using render::FaceLabel;

std::string ict_rig_path() { return oris::test::build_data_dir() + "/ict/ict.rig.json"; }
std::string facecap_path() { return oris::test::shared_data_dir() + "/facecap/derived/facecap_weights_frames.csv"; }

struct Ict {
  LoadedRig loaded = load_rig(ict_rig_path());
  SynthScene scene = make_synth_scene(loaded.rig, loaded.description, {}, ict_rig_path());
};
const Ict& ict() {
  static const Ict i;
  return i;
}

TEST(SynthIct, LabelsAndCamerasSeeTheWholeFace) {
  ORIS_REQUIRE_PATH(ict_rig_path());
  const Ict& s = ict();
  const BlendshapeRig& rig = s.loaded.rig;
  EXPECT_EQ(s.scene.labeling.preset, "ict");
  std::map<int, int> count;
  for (Eigen::Index t = 0; t < s.scene.labeling.labels.size(); ++t) ++count[s.scene.labeling.labels[t]];
  for (FaceLabel f : {FaceLabel::skin, FaceLabel::upper_lip, FaceLabel::lower_lip, FaceLabel::upper_lid,
                      FaceLabel::lower_lid, FaceLabel::eyeball, FaceLabel::mouth_interior, FaceLabel::teeth})
    EXPECT_GT(count[render::label_value(f)], 20) << static_cast<int>(f);
  EXPECT_GT(count[kNotRendered], 0);  // the eyelashes and the transparent eye overlays
  for (const SynthCamera& sc : s.scene.cameras) {
    const Camera& c = sc.camera;
    std::vector<int> vertices;
    for (const auto& [name, contour] : s.loaded.description.contours)
      for (const ContourCandidate& cand : contour.candidates) vertices.insert(vertices.end(), cand.vertices.begin(), cand.vertices.end());
    for (int v : vertices) {
      const Eigen::Vector2d uv = render::project(c.projection, rig.neutral.row(v).transpose());
      EXPECT_TRUE(uv.x() > 0 && uv.x() < c.width && uv.y() > 0 && uv.y() < c.height) << c.name << " vertex " << v;
    }
  }
}

TEST(SynthIct, FacecapFramesGiveExactMarkersAndCurvesOnTheFineOutline) {
  ORIS_REQUIRE_PATH(ict_rig_path());
  ORIS_REQUIRE_PATH(facecap_path());
  const Ict& s = ict();
  const WeightsTable table = read_weights_csv(facecap_path());
  const WeightColumnMap map = map_weight_columns(table.names, s.loaded.rig);
  for (const std::string& c : map.unknown_columns) EXPECT_EQ(c, "tongueOut");  // ICT-FaceKit has no tongue shape
  const Eigen::MatrixXd w = rig_weights_from_table(table, map, s.loaded.rig.shape_count());
  // The frame with the mouth most open and the one with it most closed.
  const int jaw = s.loaded.rig.find_shape("jawOpen");
  ASSERT_GE(jaw, 0);
  Eigen::Index open_row, closed_row;
  w.col(jaw).maxCoeff(&open_row);
  w.col(jaw).minCoeff(&closed_row);
  SynthOptions options;
  options.noise_px = 0.0;
  options.dropout = 0.0;
  SynthRenderers gl;
  for (Eigen::Index row : {open_row, closed_row}) {
    const Vertices V = s.loaded.rig.evaluate(w.row(row).transpose());
    const CaptureFrame f = synthesize_frame(s.scene, V, table.frames[static_cast<size_t>(row)], static_cast<int>(row), options, gl);
    size_t markers = 0;
    if (const char* dir = std::getenv("ORIS_SYNTH_PICTURES")) {
      for (size_t ci = 0; ci < s.scene.cameras.size(); ++ci) {
        const SynthCamera& sc = s.scene.cameras[ci];
        std::vector<int> rows = sc.crop_vertices[0];
        rows.insert(rows.end(), sc.crop_vertices[1].begin(), sc.crop_vertices[1].end());
        const ImageCrop crop = crop_around(pinhole_of(sc.camera, V), V, rows, 60.0);
        const std::string name = std::string(row == open_row ? "synth-ict-open-" : "synth-ict-closed-") + sc.camera.name + ".png";
        render::write_png(synth_picture(s.scene, V, f, ci, gl.crop(0), crop, 1, name),
                          (std::filesystem::path(dir) / name).string());
        const render::LabelRender lr = gl.crop(0).render_labels(V, s.scene.labeling.rendered, s.scene.labeling.rendered_labels,
                                                                crop_camera(pinhole_of(sc.camera, V), crop), 1);
        render::RgbaImage li(lr.labels.width, lr.labels.height);
        const render::Rgba8 pal[9] = {{0, 0, 0, 255}, {200, 170, 150, 255}, {255, 0, 0, 255}, {0, 0, 255, 255}, {255, 255, 0, 255},
                                      {0, 255, 0, 255}, {255, 255, 255, 255}, {80, 0, 80, 255}, {0, 255, 255, 255}};
        for (int y = 0; y < li.height; ++y)
          for (int x = 0; x < li.width; ++x) {
            const auto l = lr.labels.at(x, y);
            const render::Rgba8 c = l < 9 ? pal[l] : render::Rgba8{128, 128, 128, 255};
            std::uint8_t* px = li.at(x, y);
            px[0] = c.r, px[1] = c.g, px[2] = c.b, px[3] = 255;
          }
        render::write_png(li, (std::filesystem::path(dir) / ("labels-" + name)).string());
      }
    }
    for (const SynthCamera& sc : s.scene.cameras) {
      for (const auto& [name, pixel] : f.markers.count(sc.camera.name) ? f.markers.at(sc.camera.name)
                                                                        : std::map<std::string, Eigen::Vector2d>{}) {
        const auto it = std::find_if(s.scene.markers.begin(), s.scene.markers.end(), [&](auto& m) { return m.name == name; });
        EXPECT_LT((pixel - render::project(sc.camera.projection, skin_point(V, *it))).norm(), 1e-3);
        ++markers;
      }
      const render::PinholeCamera pin = pinhole_of(sc.camera, V);
      for (const CurveJob& job : sc.curves) {
        const CurveTrack* c = nullptr;
        for (const CurveTrack& t : f.curves)
          if (t.camera == sc.camera.name && t.contour == job.contour) c = &t;
        // The open mouth shows both lips' inner outlines (the closed lips run into each other on ICT:
        // where neither lip's edge is its occluding contour, a curve may be absent).
        if (job.contour.rfind("lip", 0) == 0 && row == open_row) {
          ASSERT_NE(c, nullptr) << sc.camera.name << " " << job.contour << " row " << row;
        }
        if (!c) continue;
        // The fine outline on the mesh the tracer sees (eyeballs pressed onto their sclera spheres),
        // at 16x. Every label edge counts here: the tracer keeps a subset of them (the hidden-edge
        // rule, outline_hidden_depth, is a threshold that the finer render crosses elsewhere).
        const Vertices seen = curve_render_vertices(s.scene, V);
        const ImageCrop crop = crop_around(pin, V, sc.crop_vertices[static_cast<size_t>(job.crop)], 16.0);
        const render::LabelRender r = gl.crop(5).render_labels(seen, s.scene.labeling.rendered, s.scene.labeling.rendered_labels,
                                                               render::scaled_camera(crop_camera(pin, crop), 4), 4);
        std::vector<OutlineSample> fine = outline_samples(r, {}, job.inside, job.outside);
        for (OutlineSample& o : fine) o.pixel = o.pixel / 4.0 + Eigen::Vector2d(crop.x0, crop.y0);
        for (size_t i = 0; i < c->points.size(); ++i) {
          const Eigen::Vector2d& q = c->points[i];
          double best = 1e30;
          for (const OutlineSample& o : fine) best = std::min(best, (o.pixel - q).norm());
          // At a lid's ends (the canthi) the upper and lower lids are parted by a strip of skin one
          // triangle wide (synth_labels), thinner than a pixel there: the 4x render can miss it
          // where the 16x one does not, moving the end sample by up to a pixel.
          const bool lid_end = job.contour.rfind("lid", 0) == 0 && (i == 0 || i + 1 == c->points.size());
          EXPECT_LT(best, lid_end ? 1.0 : 0.5) << job.contour << " " << sc.camera.name << " point " << i << " of " << c->points.size()
                               << " at " << q.transpose();
        }
      }
    }
    EXPECT_GT(markers, 100u);  // of ICT's ~100 dots in two cameras
  }
}

}  // namespace
