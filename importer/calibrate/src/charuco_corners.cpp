#include "oris/importer/calibrate/charuco_corners.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <opencv2/aruco.hpp>
#include <opencv2/imgproc.hpp>
#include <Eigen/Dense>

#include "opencv_charuco_board.h"

namespace oris::importer {

std::optional<BoardCorners> find_charuco_corners(const cv::Mat& grey, const CalibrationBoard& board) {
  CV_Assert(grey.type() == CV_8UC1);
  const cv::Ptr<cv::aruco::CharucoBoard> cv_board = opencv_charuco_board(board);
  const cv::Ptr<cv::aruco::DetectorParameters> parameters = cv::aruco::DetectorParameters::create();
  // Small markers count: a helmet camera sees the board's far side and the image's corners (where the
  // lens squeezes it) at 2 to 3 px a marker cell.
  parameters->minMarkerPerimeterRate = 0.01;
  parameters->perspectiveRemovePixelPerCell = 8;
  parameters->perspectiveRemoveIgnoredMarginPerCell = 0.25;
  parameters->adaptiveThreshWinSizeMax = 33;
  std::vector<std::vector<cv::Point2f>> marker_corners;
  std::vector<int> marker_ids;
  cv::aruco::detectMarkers(grey, cv_board->dictionary, marker_corners, marker_ids, parameters);
  if (marker_ids.size() < 2) return std::nullopt;
  std::vector<cv::Point2f> corners;
  std::vector<int> ids;
  cv::aruco::interpolateCornersCharuco(marker_corners, marker_ids, grey, cv_board, corners, ids, cv::noArray(), cv::noArray(), 2);
  if (int(ids.size()) < kMinCharucoCorners) return std::nullopt;

  // Each corner refined on the image's gradients (as cornerSubPix: the corner is where every edge
  // through it points, q = (sum g g^T)^-1 sum g g^T p), but over a window of a third of the local square
  // from which the markers (their detected outlines, 2 px wider for the blur) are masked out, so that only
  // the chessboard's own edges pull it.
  cv::Mat mask(grey.size(), CV_8UC1, cv::Scalar(255));
  for (const auto& m : marker_corners) {
    std::vector<cv::Point> outline;
    for (const cv::Point2f& p : m) outline.emplace_back(int(std::lround(p.x * 16)), int(std::lround(p.y * 16)));
    cv::fillConvexPoly(mask, outline, cv::Scalar(0), cv::LINE_8, 4);
  }
  cv::erode(mask, mask, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(5, 5)));
  cv::Mat gx, gy;
  cv::Sobel(grey, gx, CV_32F, 1, 0, 3, 1.0 / 8.0);
  cv::Sobel(grey, gy, CV_32F, 0, 1, 3, 1.0 / 8.0);
  BoardCorners out;
  std::vector<size_t> order(ids.size());  // the corners by id
  std::iota(order.begin(), order.end(), size_t(0));
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return ids[a] < ids[b]; });
  for (size_t k : order) {
    double spacing = 1e9;  // the local square size: the nearest other corner found
    for (size_t j = 0; j < corners.size(); ++j)
      if (j != k) spacing = std::min(spacing, double(cv::norm(corners[j] - corners[k])));
    const int half = std::clamp(int(spacing / 3.0), 3, 12);
    Eigen::Vector2d q(corners[k].x, corners[k].y);
    bool ok = true;
    for (int iteration = 0; iteration < 30 && ok; ++iteration) {
      const int ci = int(std::lround(q.x())), cj = int(std::lround(q.y()));
      if (ci - half < 1 || cj - half < 1 || ci + half > grey.cols - 2 || cj + half > grey.rows - 2) {
        ok = false;
        break;
      }
      Eigen::Matrix2d A = Eigen::Matrix2d::Zero();
      Eigen::Vector2d rhs = Eigen::Vector2d::Zero();
      const double sigma2 = 0.5 * half * half;
      for (int j = cj - half; j <= cj + half; ++j)
        for (int i = ci - half; i <= ci + half; ++i) {
          if (!mask.at<unsigned char>(j, i)) continue;
          const Eigen::Vector2d g(gx.at<float>(j, i), gy.at<float>(j, i));
          const Eigen::Vector2d p(i, j);
          const double w = std::exp(-(p - q).squaredNorm() / sigma2);
          const Eigen::Matrix2d G = w * g * g.transpose();
          A += G;
          rhs += G * p;
        }
      if (A.determinant() <= 1e-9 * A.squaredNorm()) {
        ok = false;
        break;
      }
      const Eigen::Vector2d next = A.ldlt().solve(rhs);
      const double step = (next - q).norm();
      q = next;
      if ((q - Eigen::Vector2d(corners[k].x, corners[k].y)).norm() > 0.5 * half) ok = false;  // wandered off
      if (step < 1e-4) break;
    }
    if (!ok) continue;
    out.ids.push_back(ids[k]);
    out.pixels.emplace_back(q.x() + 0.5, q.y() + 0.5);  // OpenCV centres to oris's
  }
  if (int(out.ids.size()) < kMinCharucoCorners) return std::nullopt;
  return out;
}

}  // namespace oris::importer
