// oris synth on the procedural face: determinism, exact marker projections, traced curves against a
// 4x finer render, mouth corners, the mouth wide open and the lips pressed.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "oris/importer/formats/capture_io.h"
#include "oris/importer/rig/procedural_face.h"
#include "oris/importer/formats/weight_columns.h"
#include "oris/render/png.h"
#include "oris/synth/curve_tracing.h"
#include "oris/synth/helmet_cameras.h"
#include "oris/synth/synth_camera.h"
#include "oris/synth/synth_picture.h"
#include "oris/synth/synth_script.h"
#include "oris/synth/synthesize.h"

namespace {

using namespace oris;
using namespace oris::importer;
using namespace oris::synth;

struct Procedural {
  BlendshapeRig rig = make_procedural_face();
  RigDescription desc = annotate_procedural(rig);
  SynthScene scene = make_synth_scene(rig, desc, {}, "procedural");
  WeightsTable script = scripted_performance();
  Eigen::MatrixXd weights;
  Procedural() {
    const WeightColumnMap map = map_weight_columns(script.names, rig);
    weights = rig_weights_from_table(script, map, rig.shape_count());
  }
  Vertices frame_mesh(int row) const { return rig.evaluate(weights.row(row).transpose()); }
};

const Procedural& procedural() {
  static const Procedural p;
  return p;
}

SynthRenderers& renderers() {
  static SynthRenderers gl;
  return gl;
}

SynthOptions no_noise() {
  SynthOptions o;
  o.noise_px = 0.0;
  o.dropout = 0.0;
  return o;
}

// Writes pictures for docs/ when ORIS_SYNTH_PICTURES names a folder.
void maybe_write_picture(const Procedural& p, const Vertices& V, const CaptureFrame& frame, size_t camera,
                         const std::string& name, const std::string& caption) {
  const char* dir = std::getenv("ORIS_SYNTH_PICTURES");
  if (!dir) return;
  const SynthCamera& sc = p.scene.cameras[camera];
  const render::PinholeCamera pin = pinhole_of(sc.camera, V);
  std::vector<int> rows = sc.crop_vertices[0];
  rows.insert(rows.end(), sc.crop_vertices[1].begin(), sc.crop_vertices[1].end());
  const ImageCrop crop = crop_around(pin, V, rows, 60.0);
  render::write_png(synth_picture(p.scene, V, frame, camera, renderers().crop(0), crop, 1, caption),
                    (std::filesystem::path(dir) / name).string());
  render::write_png(synth_picture(p.scene, V, frame, camera, renderers().crop(0), {}, 1, caption),
                    (std::filesystem::path(dir) / ("full-" + name)).string());
}

const CurveTrack* find_curve(const CaptureFrame& f, const std::string& camera, const std::string& contour) {
  for (const CurveTrack& c : f.curves)
    if (c.camera == camera && c.contour == contour) return &c;
  return nullptr;
}

TEST(SynthFrame, SameSeedSameCaptureAnyThreadCount) {
  const Procedural& p = procedural();
  const std::vector<int> rows = {0, 1, 2, 3};
  Eigen::MatrixXd w(4, p.rig.shape_count());
  std::vector<int> frames;
  for (int i = 0; i < 4; ++i) {
    w.row(i) = p.weights.row(kScriptWideOpenFrame - 2 + i);
    frames.push_back(1001 + i);
  }
  SynthOptions a;
  a.threads = 1;
  SynthOptions b = a;
  b.threads = 3;
  const std::string one = format_capture(synthesize_capture(p.scene, w, frames, 30.0, a));
  const std::string three = format_capture(synthesize_capture(p.scene, w, frames, 30.0, b));
  EXPECT_EQ(one, three);
  SynthOptions c = a;
  c.seed = 2;
  EXPECT_NE(one, format_capture(synthesize_capture(p.scene, w, frames, 30.0, c)));
}

TEST(SynthFrame, NoiseFreeMarkersAreTheProjectionsOfTheirSkinPoints) {
  const Procedural& p = procedural();
  const Vertices V = p.frame_mesh(60);
  const CaptureFrame f = synthesize_frame(p.scene, V, 1, 0, no_noise(), renderers());
  size_t seen = 0;
  for (const SynthCamera& c : p.scene.cameras) {
    ASSERT_TRUE(f.markers.count(c.camera.name));
    for (const auto& [name, pixel] : f.markers.at(c.camera.name)) {
      const auto it = std::find_if(p.desc.markers.begin(), p.desc.markers.end(), [&](auto& m) { return m.name == name; });
      ASSERT_NE(it, p.desc.markers.end());
      Eigen::Vector3d x = Eigen::Vector3d::Zero();
      for (int k = 0; k < 3; ++k) x += it->weights[k] * V.row(it->vertices[k]).transpose();
      const Eigen::Vector3d h = c.camera.projection.leftCols<3>() * x + c.camera.projection.col(3);
      EXPECT_LT((pixel - h.head<2>() / h.z()).norm(), 1e-3) << name;
      ++seen;
    }
  }
  // Most of the ~100 dots on the front of the face are seen by each camera.
  EXPECT_GT(seen, 2 * 60u);
  // Bundles of noise-free dots are the skin points themselves.
  EXPECT_GT(f.bundles.size(), 40u);
  for (const auto& [name, X] : f.bundles) {
    const auto it = std::find_if(p.desc.markers.begin(), p.desc.markers.end(), [&](auto& m) { return m.name == name; });
    Eigen::Vector3d x = Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k) x += it->weights[k] * V.row(it->vertices[k]).transpose();
    EXPECT_LT((X - x).norm(), 1e-6) << name;
  }
}

// Distance from p to the nearest sample of `samples`.
double nearest(const std::vector<OutlineSample>& samples, const Eigen::Vector2d& p) {
  double best = 1e30;
  for (const OutlineSample& s : samples) best = std::min(best, (s.pixel - p).norm());
  return best;
}

// Every traced point of frame `row` lies within 0.5 px of the same label edge in a render 4x finer
// (16x supersampled) than the tracer's.
void expect_curves_on_fine_outline(int row, const std::string& picture) {
  const Procedural& p = procedural();
  const Vertices V = p.frame_mesh(row);
  const CaptureFrame f = synthesize_frame(p.scene, V, row, row, no_noise(), renderers());
  for (size_t ci = 0; ci < p.scene.cameras.size(); ++ci) {
    const SynthCamera& sc = p.scene.cameras[ci];
    const render::PinholeCamera pin = pinhole_of(sc.camera, V);
    maybe_write_picture(p, V, f, ci, picture + "-" + sc.camera.name + ".png", picture + " (" + sc.camera.name + ")");
    for (const CurveJob& job : sc.curves) {
      const CurveTrack* c = find_curve(f, sc.camera.name, job.contour);
      ASSERT_NE(c, nullptr) << sc.camera.name << " " << job.contour << " on frame " << row;
      EXPECT_EQ(c->span, job.span);
      // The fine render: 4 supersamples of a camera at 4x the resolution.
      const ImageCrop crop = crop_around(pin, V, sc.crop_vertices[static_cast<size_t>(job.crop)], 16.0);
      const render::PinholeCamera fine = render::scaled_camera(crop_camera(pin, crop), 4);
      render::LabelRender r = renderers().crop(5).render_labels(V, p.scene.labeling.rendered,
                                                                p.scene.labeling.rendered_labels, fine, 4);
      std::vector<OutlineSample> samples = outline_samples(r, {}, job.inside, job.outside);
      for (OutlineSample& s : samples) s.pixel = s.pixel / 4.0 + Eigen::Vector2d(crop.x0, crop.y0);
      ASSERT_FALSE(samples.empty());
      for (size_t k = 0; k < c->points.size(); ++k)
        EXPECT_LT(nearest(samples, c->points[k]), 0.5)
            << job.contour << " point " << k << " of " << c->points.size() << ": " << c->points[k].transpose();
    }
  }
}

TEST(SynthFrame, WideOpenCurvesLieOnTheFineOutline) { expect_curves_on_fine_outline(kScriptWideOpenFrame, "synth-wide-open"); }
TEST(SynthFrame, PressedCurvesLieOnTheFineOutline) { expect_curves_on_fine_outline(kScriptPressedFrame, "synth-pressed"); }

// The upper and lower inner lip meet at the middle when pressed and are far apart when wide open.
TEST(SynthFrame, WideOpenAndPressedLipsAreSensible) {
  const Procedural& p = procedural();
  for (const SynthCamera& sc : p.scene.cameras) {
    const bool left = sc.on_actor_left;
    auto middle_of = [&](const CaptureFrame& f, const std::string& contour) {
      const CurveTrack* c = find_curve(f, sc.camera.name, contour);
      EXPECT_NE(c, nullptr);
      return c ? (left ? c->points.front() : c->points.back()) : Eigen::Vector2d(0, 0);
    };
    const CaptureFrame open = synthesize_frame(p.scene, p.frame_mesh(kScriptWideOpenFrame), 0, 0, no_noise(), renderers());
    const CaptureFrame pressed = synthesize_frame(p.scene, p.frame_mesh(kScriptPressedFrame), 0, 0, no_noise(), renderers());
    const double open_gap = (middle_of(open, "lip_upper") - middle_of(open, "lip_lower")).norm();
    const double pressed_gap = (middle_of(pressed, "lip_upper") - middle_of(pressed, "lip_lower")).norm();
    EXPECT_GT(open_gap, 60.0) << sc.camera.name;    // ~2 cm apart at ~17 cm through an 850 px lens: ~100 px
    EXPECT_LT(pressed_gap, 3.0) << sc.camera.name;  // the same edge, traced from both lips
    // Upper above lower in the image (y down) where they are apart.
    EXPECT_LT(middle_of(open, "lip_upper").y(), middle_of(open, "lip_lower").y());
  }
}

// Each camera's lip curves reach the mouth corner on its side: the curve end is near the corner
// vertex's projection, on the neutral, when speaking and wide open.
TEST(SynthFrame, BothMouthCornersAreSeen) {
  const Procedural& p = procedural();
  for (int row : {0, 70, kScriptWideOpenFrame}) {
    const Vertices V = p.frame_mesh(row);
    const CaptureFrame f = synthesize_frame(p.scene, V, 0, 0, no_noise(), renderers());
    for (const SynthCamera& sc : p.scene.cameras) {
      for (const char* contour : {"lip_upper", "lip_lower"}) {
        const CurveTrack* c = find_curve(f, sc.camera.name, contour);
        ASSERT_NE(c, nullptr) << sc.camera.name << " " << contour << " frame " << row;
        const OutlineEnds& ends = p.scene.labeling.outlines.at(contour);
        const int corner = sc.on_actor_left ? ends.corner_plus_x : ends.corner_minus_x;
        const Eigen::Vector3d X = V.row(corner).transpose();
        const Eigen::Vector3d h = sc.camera.projection.leftCols<3>() * X + sc.camera.projection.col(3);
        const Eigen::Vector2d end = sc.on_actor_left ? c->points.back() : c->points.front();
        EXPECT_LT((end - h.head<2>() / h.z()).norm(), 8.0) << sc.camera.name << " " << contour << " frame " << row;
      }
    }
  }
}

// Noise moves curves by about --noise-px and leaves their span and order.
TEST(SynthFrame, CurveNoiseIsScaledByNoisePx) {
  const Procedural& p = procedural();
  const Vertices V = p.frame_mesh(kScriptWideOpenFrame);
  SynthOptions noisy = no_noise();
  noisy.noise_px = 1.0;
  const CaptureFrame clean = synthesize_frame(p.scene, V, 0, 0, no_noise(), renderers());
  const CaptureFrame moved = synthesize_frame(p.scene, V, 0, 0, noisy, renderers());
  ASSERT_EQ(clean.curves.size(), moved.curves.size());
  double sum2 = 0.0;
  size_t n = 0;
  for (size_t i = 0; i < clean.curves.size(); ++i) {
    ASSERT_EQ(clean.curves[i].points.size(), moved.curves[i].points.size());
    for (size_t k = 0; k < clean.curves[i].points.size(); ++k, ++n)
      sum2 += (clean.curves[i].points[k] - moved.curves[i].points[k]).squaredNorm();
  }
  const double rms = std::sqrt(sum2 / static_cast<double>(n));
  EXPECT_GT(rms, 0.3);
  EXPECT_LT(rms, 3.0);
}

}  // namespace
