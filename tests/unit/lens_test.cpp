// The lens (core/lens.h) against OpenCV's own model: distortion equal to cv::projectPoints to 1e-9 px,
// undistortion within 1e-3 px of cv::undistortPoints (iterated to 1e-15) over the whole image of a wide HMC lens, round
// trips to 1e-9 px, and nullopt where the model folds over instead of a wrong answer.
#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "oris/importer/core/lens.h"

using namespace oris::importer;

namespace {

// A wide helmet lens like formats.md's example: 1920x1080, f = 850 px, k1 about -0.2.
Lens wide_hmc_lens() {
  Lens lens;
  lens.intrinsics = {850.0, 852.0, 962.5, 538.0};
  lens.distortion.k = {-0.21, 0.05, 0.0004, -0.0002, -0.004};
  return lens;
}

cv::Mat camera_matrix(const Intrinsics& k) {
  return (cv::Mat_<double>(3, 3) << k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1);
}

cv::Mat coefficients(const Distortion& d) {
  return (cv::Mat_<double>(1, 5) << d.k[0], d.k[1], d.k[2], d.k[3], d.k[4]);
}

// Every `step` pixels over a width x height image, pixel centres.
std::vector<cv::Point2d> pixel_grid(int width, int height, int step) {
  std::vector<cv::Point2d> points;
  for (int y = 0; y < height; y += step)
    for (int x = 0; x < width; x += step) points.emplace_back(x + 0.5, y + 0.5);
  points.emplace_back(width - 0.5, height - 0.5);  // the far corner
  return points;
}

}  // namespace

TEST(Lens, DistortionEqualsOpenCvProjectPoints) {
  const Lens lens = wide_hmc_lens();
  // Ideal pixels over the undistorted image of the sensor (a barrel lens sees further than its image).
  std::vector<cv::Point3d> rays;
  std::vector<Eigen::Vector2d> ideal;
  for (const cv::Point2d& p : pixel_grid(2400, 1400, 50)) {
    const Eigen::Vector2d px(p.x - 240.0, p.y - 160.0);
    ideal.push_back(px);
    rays.emplace_back((px.x() - lens.intrinsics.cx) / lens.intrinsics.fx, (px.y() - lens.intrinsics.cy) / lens.intrinsics.fy, 1.0);
  }
  std::vector<cv::Point2d> projected;
  cv::projectPoints(rays, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), camera_matrix(lens.intrinsics),
                    coefficients(lens.distortion), projected);
  double worst = 0;
  for (size_t i = 0; i < ideal.size(); ++i) {
    const Eigen::Vector2d ours = distort_pixel(lens, ideal[i]);
    worst = std::max(worst, (ours - Eigen::Vector2d(projected[i].x, projected[i].y)).norm());
  }
  RecordProperty("worst_px", ::testing::PrintToString(worst));
  EXPECT_LT(worst, 1e-9) << "px, over " << ideal.size() << " points";
}

TEST(Lens, UndistortionMatchesOpenCvOverTheWholeImage) {
  const Lens lens = wide_hmc_lens();
  const std::vector<cv::Point2d> distorted = pixel_grid(1920, 1080, 16);
  std::vector<cv::Point2d> opencv;
  cv::undistortPoints(distorted, opencv, camera_matrix(lens.intrinsics), coefficients(lens.distortion), cv::noArray(),
                          camera_matrix(lens.intrinsics),
                          cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 500, 1e-15));
  double worst_vs_opencv = 0, worst_round_trip = 0;
  for (size_t i = 0; i < distorted.size(); ++i) {
    const Eigen::Vector2d d(distorted[i].x, distorted[i].y);
    const std::optional<Eigen::Vector2d> ours = undistort_pixel(lens, d);
    ASSERT_TRUE(ours.has_value()) << "pixel " << d.transpose();
    worst_vs_opencv = std::max(worst_vs_opencv, (*ours - Eigen::Vector2d(opencv[i].x, opencv[i].y)).norm());
    worst_round_trip = std::max(worst_round_trip, (distort_pixel(lens, *ours) - d).norm());
  }
  RecordProperty("worst_vs_opencv_px", ::testing::PrintToString(worst_vs_opencv));
  RecordProperty("worst_round_trip_px", ::testing::PrintToString(worst_round_trip));
  EXPECT_LT(worst_vs_opencv, 1e-3) << "px, over " << distorted.size() << " pixels";
  EXPECT_LT(worst_round_trip, 1e-9) << "px";
  // The lens is strong: the corners move tens of pixels, so agreement is not the identity's.
  const Eigen::Vector2d corner(0.5, 0.5);
  EXPECT_GT((*undistort_pixel(lens, corner) - corner).norm(), 50.0);
}

TEST(Lens, ZeroDistortionIsTheIdentity) {
  Lens lens;
  lens.intrinsics = {1000.0, 1000.0, 640.0, 360.0};
  const Eigen::Vector2d p(12.25, 700.5);
  EXPECT_EQ(distort_pixel(lens, p), p);
  EXPECT_EQ(*undistort_pixel(lens, p), p);
}

TEST(Lens, WhereTheModelFoldsOverUndistortionIsRefused) {
  Distortion d;
  d.k = {-0.5, 0.0, 0.0, 0.0, 0.0};  // r (1 - 0.5 r^2) peaks at r = 0.816, distorted radius 0.544
  EXPECT_TRUE(undistort_normalized(d, Eigen::Vector2d(0.5, 0.0)).has_value());
  EXPECT_FALSE(undistort_normalized(d, Eigen::Vector2d(0.7, 0.0)).has_value());
  EXPECT_FALSE(undistort_normalized(d, Eigen::Vector2d(std::nan(""), 0.0)).has_value());
  // Beyond the fold a distorted position has preimages only past it, where the Jacobian is negative.
  const Eigen::Vector2d inside = *undistort_normalized(d, Eigen::Vector2d(0.5, 0.0));
  EXPECT_NEAR(distort_normalized(d, inside).x(), 0.5, 1e-14);
  EXPECT_LT(inside.norm(), 0.816);
}
