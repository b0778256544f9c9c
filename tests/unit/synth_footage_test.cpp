// The synthetic helmet footage (synth/helmet_footage.h) on the procedural face at 960x540: every painted
// dot is where the truth says, through the lens (its dark centroid within a fraction of a pixel of the
// distorted marker pixel); the stipple's extra dots and smudges; the pupils dark; the same images from any
// renderer; motion blur an average over the shutter.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <opencv2/core.hpp>

#include "oris/importer/formats/weight_columns.h"
#include "oris/importer/rig/procedural_face.h"
#include "oris/synth/footage_surface.h"
#include "oris/synth/helmet_cameras.h"
#include "oris/synth/helmet_footage.h"
#include "oris/synth/synth_camera.h"
#include "oris/synth/synth_script.h"
#include "oris/synth/synthesize.h"
#include "oris/importer/core/camera_projection.h"

namespace {

using namespace oris;
using namespace oris::importer;
using namespace oris::synth;

constexpr int kWidth = 960, kHeight = 540;

std::vector<Camera> small_lensed_cameras(const BlendshapeRig& rig, const RigDescription& desc) {
  std::vector<Camera> cameras = default_helmet_cameras(rig, desc);
  for (size_t i = 0; i < cameras.size(); ++i) {
    cameras[i].width = kWidth;
    cameras[i].height = kHeight;
    cameras[i] = with_lens(cameras[i], default_hmc_lens(int(i), kWidth, kHeight));
  }
  return cameras;
}

struct Shot {
  BlendshapeRig rig = make_procedural_face();
  RigDescription desc = annotate_procedural(rig);
  SynthScene scene = make_synth_scene(rig, desc, small_lensed_cameras(rig, desc), "procedural");
  FootageScene footage = make_footage_scene(scene, 7);
  Eigen::MatrixXd weights;
  Shot() {
    const WeightsTable script = scripted_performance();
    weights = rig_weights_from_table(script, map_weight_columns(script.names, rig), rig.shape_count());
  }
  Vertices mesh(int row) const { return rig.evaluate(weights.row(row).transpose()); }
};

const Shot& shot() {
  static const Shot s;
  return s;
}

FootageOptions noiseless() {
  FootageOptions o;
  o.sensor.read_noise_dn = 0.0;
  o.sensor.full_well_e = 1e12;  // no shot noise
  o.sensor.blur_sigma_px = 0.0;
  o.sensor.vignetting = 0.0;
  return o;
}

double pixel(const cv::Mat& image, int x, int y) { return image.at<std::uint8_t>(std::clamp(y, 0, image.rows - 1), std::clamp(x, 0, image.cols - 1)); }

TEST(SynthFootage, StippleHasADotPerMarkerAboutAFifthMoreAndSmudges) {
  const Stipple& s = shot().footage.stipple;
  EXPECT_EQ(s.marker_dots, int(shot().scene.markers.size()));
  EXPECT_EQ(s.extra_dots, int(std::lround(kExtraDotFraction * s.marker_dots)));
  EXPECT_EQ(s.smudges, kSmudgeCount);
  const double mm = 0.1 * shot().scene.cm;
  for (int i = s.marker_dots; i < s.marker_dots + s.extra_dots; ++i)
    for (int j = 0; j < i; ++j)
      EXPECT_GE((s.spots[size_t(i)].centre - s.spots[size_t(j)].centre).norm(), 4.0 * mm - 1e-9) << "extra dot " << i;
  for (int i = 0; i < s.marker_dots; ++i) EXPECT_NEAR(s.spots[size_t(i)].radius, 1.0 * mm, 1e-12);
  EXPECT_EQ(shot().footage.surface.eyes.size(), 2u);
}

// The darkness-weighted centroid of the dot around `at`: darkness below the background, a plane fitted to
// a ring around the dot (the shading's gradient would pull a flat background's centroid to the bright side).
std::optional<Eigen::Vector2d> dot_centroid(const cv::Mat& image, const Eigen::Vector2d& at, double radius_px) {
  const int x0 = int(at.x()), y0 = int(at.y());
  Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();
  Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
  const int r = int(std::ceil(2.6 * radius_px));
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = -r; dx <= r; ++dx) {
      const double d = std::hypot(dx, dy);
      if (d <= 2.0 * radius_px || d > 2.6 * radius_px) continue;
      const Eigen::Vector3d row(1.0, dx, dy);
      normal += row * row.transpose();
      rhs += row * pixel(image, x0 + dx, y0 + dy);
    }
  const Eigen::Vector3d plane = normal.ldlt().solve(rhs);
  double sum = 0.0;
  Eigen::Vector2d weighted = Eigen::Vector2d::Zero();
  const int w = int(std::ceil(1.6 * radius_px));
  for (int dy = -w; dy <= w; ++dy)
    for (int dx = -w; dx <= w; ++dx) {
      const int x = x0 + dx, y = y0 + dy;
      if (x < 0 || y < 0 || x >= image.cols || y >= image.rows) return std::nullopt;
      const double dark = std::max(0.0, plane.dot(Eigen::Vector3d(1.0, dx, dy)) - pixel(image, x, y));
      sum += dark;
      weighted += dark * Eigen::Vector2d(x + 0.5, y + 0.5);
    }
  if (!(sum > 0.0) || pixel(image, x0, y0) > 0.5 * plane[0]) return std::nullopt;
  return Eigen::Vector2d(weighted / sum);
}

TEST(SynthFootage, EveryVisibleDotIsDarkAndCentredOnTheDistortedMarkerPixel) {
  const Shot& s = shot();
  const Vertices V = s.mesh(0);
  SynthRenderers synth_gl;
  SynthOptions exact;
  exact.noise_px = 0.0;
  exact.dropout = 0.0;
  std::vector<CameraFrameDebug> debug;
  (void)synthesize_frame(s.scene, V, 1, 0, exact, synth_gl, &debug);
  FootageThread gl;
  const std::vector<cv::Mat> images = render_footage_frame(s.footage, V, nullptr, 0, noiseless(), 7, gl);
  ASSERT_EQ(images.size(), s.scene.cameras.size());
  for (size_t c = 0; c < images.size(); ++c) {
    const Camera& camera = s.footage.cameras[c].camera;
    ASSERT_EQ(images[c].cols, kWidth);
    ASSERT_EQ(images[c].rows, kHeight);
    ASSERT_EQ(images[c].type(), CV_8UC1);
    std::vector<double> errors;
    int dark = 0, total = 0;
    const Eigen::Vector3d centre = camera_centre(camera.projection);
    for (const auto& [name, ideal] : debug[c].markers) {
      // Dots that face the camera (within 50 degrees): a dot seen edge-on is a sliver, its centroid not its centre.
      const SkinMarker& m = *std::find_if(s.scene.markers.begin(), s.scene.markers.end(), [&](const SkinMarker& k) { return k.name == name; });
      const Eigen::Vector3d a = V.row(m.vertices[0]), b = V.row(m.vertices[1]), d = V.row(m.vertices[2]);
      const Eigen::Vector3d X = skin_point(V, m);
      if ((b - a).cross(d - a).normalized().dot((centre - X).normalized()) < std::cos(50.0 * std::numbers::pi / 180.0)) continue;
      const Eigen::Vector2d sensor = distort_pixel(camera.lens(), ideal);
      // The dot's radius in pixels here: 1 mm at the marker's depth, through the local magnification.
      const double depth = render::camera_depth(camera.projection, X);
      const double radius_px = 0.1 * s.scene.cm * camera.intrinsics->fx / depth;
      ++total;
      const auto centroid = dot_centroid(images[c], sensor, std::max(radius_px, 1.5));
      if (!centroid) continue;
      ++dark;
      errors.push_back((*centroid - sensor).norm());
    }
    ASSERT_GT(total, 20) << camera.name;
    EXPECT_GE(dark, int(0.9 * total)) << camera.name << ": dots dark at their marker pixel";
    std::sort(errors.begin(), errors.end());
    const double median = errors[errors.size() / 2], p90 = errors[size_t(0.9 * double(errors.size() - 1))];
    EXPECT_LT(median, 0.2) << camera.name;
    EXPECT_LT(p90, 0.4) << camera.name;
  }
}

TEST(SynthFootage, PupilsAreDarkerThanTheSclera) {
  const Shot& s = shot();
  const Vertices V = s.mesh(0);
  FootageThread gl;
  const std::vector<cv::Mat> images = render_footage_frame(s.footage, V, nullptr, 0, noiseless(), 7, gl);
  for (size_t c = 0; c < images.size(); ++c) {
    const Camera& camera = s.footage.cameras[c].camera;
    for (const render::FootageEye& eye : s.footage.surface.eyes) {
      const Eigen::Vector3d front = eye.centre + eye.radius * eye.gaze;
      const Eigen::Vector3d side = eye.centre + eye.radius * (eye.gaze * std::cos(0.9) + Eigen::Vector3d::UnitY() * std::sin(0.9));
      auto sensor_of = [&](const Eigen::Vector3d& X) {
        const Eigen::Vector3d p = camera.projection * X.homogeneous();
        return distort_pixel(camera.lens(), p.head<2>() / p.z());
      };
      const Eigen::Vector2d pupil = sensor_of(front), sclera = sensor_of(side);
      EXPECT_LT(pixel(images[c], int(pupil.x()), int(pupil.y())) + 20, pixel(images[c], int(sclera.x()), int(sclera.y())))
          << camera.name << " eye at x " << eye.centre.x();
    }
  }
}

TEST(SynthFootage, SameImagesFromAnyRendererAndFrameIndexSeedsTheNoise) {
  const Shot& s = shot();
  const Vertices V = s.mesh(30);
  FootageThread a, b;
  const auto first = render_footage_frame(s.footage, V, nullptr, 3, FootageOptions{}, 7, a);
  const auto again = render_footage_frame(s.footage, V, nullptr, 3, FootageOptions{}, 7, b);
  const auto other = render_footage_frame(s.footage, V, nullptr, 4, FootageOptions{}, 7, a);
  for (size_t c = 0; c < first.size(); ++c) {
    EXPECT_EQ(cv::norm(first[c], again[c], cv::NORM_INF), 0.0);
    EXPECT_GT(cv::norm(first[c], other[c], cv::NORM_L1), 0.0) << "another frame index draws other noise";
  }
}

TEST(SynthFootage, MotionBlurAveragesTheShutterAndVanishesForAStillFace) {
  const Shot& s = shot();
  FootageOptions blur = noiseless();
  blur.shutter_samples = 3;
  FootageThread gl;
  const Vertices still = s.mesh(40), moving = s.mesh(44);
  const auto sharp = render_footage_frame(s.footage, still, nullptr, 0, noiseless(), 7, gl);
  const auto same = render_footage_frame(s.footage, still, &still, 0, blur, 7, gl);
  const auto blurred = render_footage_frame(s.footage, still, &moving, 0, blur, 7, gl);
  for (size_t c = 0; c < sharp.size(); ++c) {
    EXPECT_EQ(cv::norm(sharp[c], same[c], cv::NORM_INF), 0.0);
    EXPECT_GT(cv::norm(sharp[c], blurred[c], cv::NORM_L1), 0.0);
  }
}

TEST(SynthFootage, ColourOnRequest) {
  const Shot& s = shot();
  FootageOptions rgb = noiseless();
  rgb.rgb = true;
  FootageThread gl;
  const auto images = render_footage_frame(s.footage, s.mesh(0), nullptr, 0, rgb, 7, gl);
  ASSERT_EQ(images[0].type(), CV_8UC3);
  const cv::Scalar mean = cv::mean(images[0]);
  EXPECT_GT(mean[2], mean[0]) << "skin is redder than it is blue (BGR order)";
}

}  // namespace
