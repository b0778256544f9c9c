// A ChArUco board (calibration_board.h) as oris synth films it and oris calibrate finds it: the printed
// pattern is OpenCV's layout (black square (0, 0), markers in the white squares), and the corners found
// in a rendered image, whole board or hanging over the image's corner, are where the true lens puts the
// board's corners, each with its right id.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "oris/importer/calibrate/board_corners.h"
#include "oris/importer/calibrate/charuco_corners.h"
#include "oris/importer/calibrate/charuco_pattern.h"
#include "oris/importer/core/camera_projection.h"
#include "oris/importer/core/lens.h"
#include "oris/synth/calibration_sequence.h"
#include "oris/synth/helmet_cameras.h"

using namespace oris::importer;

namespace {

// A camera at the origin looking down +z (mm), 960x540, with oris's default HMC lens.
Camera test_camera() {
  Camera c;
  c.name = "cam";
  c.width = 960;
  c.height = 540;
  Pose pose = Pose::Zero();
  pose.leftCols<3>().setIdentity();
  c.pose = pose;
  const Lens lens = oris::synth::default_hmc_lens(0, c.width, c.height);
  c.projection = compose_projection(lens.intrinsics, pose);
  return oris::synth::with_lens(c, lens);
}

// The board `distance_mm` ahead, its centre at ideal normalized offset `offset`, tilted `tilt_deg` about y.
oris::synth::BoardPose pose_at(const CalibrationBoard& board, double distance_mm, const Eigen::Vector2d& offset, double tilt_deg) {
  oris::synth::BoardPose pose;
  pose.rotation = Eigen::AngleAxisd(tilt_deg * M_PI / 180.0, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Vector3d centre_m(0.5 * (board.columns + 1) * board.square_m, 0.5 * (board.rows + 1) * board.square_m, 0.0);
  pose.translation = distance_mm * Eigen::Vector3d(offset.x(), offset.y(), 1.0) - pose.rotation * (1000.0 * centre_m);
  return pose;
}

// Where camera c's lens puts board point b (metres) at `pose`: distorted pixels.
Eigen::Vector2d true_pixel(const Camera& c, const oris::synth::BoardPose& pose, const Eigen::Vector3d& b) {
  const Eigen::Vector3d p = pose.rotation * (1000.0 * b) + pose.translation;  // camera at the origin, identity pose
  return distort_pixel(c.lens(), c.lens().intrinsics.matrix().topRows<2>() * (p / p.z()));
}

TEST(CharucoPattern, IsOpenCvsLayout) {
  const CalibrationBoard board = CalibrationBoard::default_charuco();
  const CharucoPattern pattern(board);
  const double s = board.square_m, inset = 0.5 * (board.square_m - board.marker_m), cell = board.marker_m / 6.0;
  auto dark = [&](double u, double v) { return pattern.dark(pattern.code(Eigen::Vector2d(u, v))); };
  EXPECT_TRUE(dark(0.5 * s, 0.5 * s));                 // square (0, 0) is black, no marker
  EXPECT_FALSE(dark(1.0 * s + 0.5 * inset, 0.5 * s));  // square (1, 0) is white around its marker
  EXPECT_TRUE(dark(1.0 * s + inset + 0.5 * cell, 0.5 * s));  // the marker's black border cell
  EXPECT_EQ(pattern.code(Eigen::Vector2d(-0.001, 0.5 * s)), -1);  // off the squares: the margin
  EXPECT_EQ(pattern.code(Eigen::Vector2d(0.5 * s, (board.rows + 1.2) * s)), -1);
  // Marker 0's bits (DICT_4X4_100 id 0, first row 1 0 1 1): the first bit row is one cell below the border.
  const double u0 = 1.0 * s + inset + 1.5 * cell, v0 = inset + 1.5 * cell;
  EXPECT_FALSE(dark(u0, v0));
  EXPECT_TRUE(dark(u0 + cell, v0));
  EXPECT_FALSE(dark(u0 + 2 * cell, v0));
  EXPECT_FALSE(dark(u0 + 3 * cell, v0));
  // One code per cell: two points of one cell agree, neighbouring cells differ.
  EXPECT_EQ(pattern.code(Eigen::Vector2d(u0, v0)), pattern.code(Eigen::Vector2d(u0 + 0.3 * cell, v0 - 0.3 * cell)));
  EXPECT_NE(pattern.code(Eigen::Vector2d(u0, v0)), pattern.code(Eigen::Vector2d(u0 + cell, v0)));
}

// Renders the board at `pose`, finds it, and checks every corner found against the truth.
void expect_found_where_the_lens_puts_them(const oris::synth::BoardPose& pose, int min_corners, bool whole) {
  const CalibrationBoard board = CalibrationBoard::default_charuco();
  const Camera camera = test_camera();
  const oris::synth::SensorRays rays(camera);
  oris::synth::SynthRandom random = oris::synth::SynthRandom::for_stream(7, 0, 0, oris::synth::RandomStream::sensor_noise);
  const cv::Mat image =
      oris::synth::render_board_image(rays, board, 1000.0, pose, Eigen::Vector3d(0, -30, 0), oris::synth::SensorModel{}, random);
  const std::optional<BoardCorners> found = find_board_corners(image, board);
  ASSERT_TRUE(found.has_value());
  EXPECT_GE(int(found->ids.size()), min_corners);
  if (whole) {
    EXPECT_EQ(int(found->ids.size()), board.corner_count());
  } else {
    EXPECT_LT(int(found->ids.size()), board.corner_count());
  }
  double worst = 0, sum = 0;
  for (size_t k = 0; k < found->ids.size(); ++k) {
    if (k > 0) {
      EXPECT_LT(found->ids[k - 1], found->ids[k]);
    }
    const int id = found->ids[k];
    const Eigen::Vector2d truth = true_pixel(camera, pose, board.corner(id % board.columns, id / board.columns));
    const double e = (found->pixels[k] - truth).norm();
    worst = std::max(worst, e);
    sum += e * e;
  }
  EXPECT_LT(worst, 0.25) << "px";
  EXPECT_LT(std::sqrt(sum / double(found->ids.size())), 0.1) << "px RMS";
}

TEST(CharucoCorners, WholeBoardEveryCornerWithItsId) {
  expect_found_where_the_lens_puts_them(pose_at(CalibrationBoard::default_charuco(), 170.0, {0.05, 0.0}, 25.0), 88, true);
}

TEST(CharucoCorners, BoardOverTheImagesCornerGivesThePartSeen) {
  // The board's centre near the top-left corner of the image: a quarter or so of it is in view.
  expect_found_where_the_lens_puts_them(pose_at(CalibrationBoard::default_charuco(), 150.0, {-0.95, -0.5}, -20.0), 12, false);
}

TEST(CharucoCorners, NoBoardOrAnotherDictionaryIsNotFound) {
  const Camera camera = test_camera();
  const oris::synth::SensorRays rays(camera);
  CalibrationBoard board = CalibrationBoard::default_charuco();
  oris::synth::SynthRandom random = oris::synth::SynthRandom::for_stream(7, 0, 0, oris::synth::RandomStream::sensor_noise);
  const cv::Mat image = oris::synth::render_board_image(rays, board, 1000.0, pose_at(board, 200.0, {0.0, 0.0}, 20.0),
                                                        Eigen::Vector3d(0, -30, 0), oris::synth::SensorModel{}, random);
  board.dictionary = "DICT_5X5_100";
  EXPECT_FALSE(find_charuco_corners(image, board).has_value());
  const cv::Mat blank(540, 960, CV_8UC1, cv::Scalar(120));
  EXPECT_FALSE(find_charuco_corners(blank, CalibrationBoard::default_charuco()).has_value());
}

}  // namespace
