#include "oris/importer/calibrate/chessboard_corners.h"

#include <algorithm>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

namespace oris::importer {

namespace {

// Mean grey level around point p (OpenCV pixel coordinates), a 5 x 5 patch clipped to the image.
double patch_mean(const cv::Mat& grey, const cv::Point2f& p) {
  const int x0 = std::clamp(int(std::lround(p.x)) - 2, 0, grey.cols - 1), y0 = std::clamp(int(std::lround(p.y)) - 2, 0, grey.rows - 1);
  const int x1 = std::min(x0 + 5, grey.cols), y1 = std::min(y0 + 5, grey.rows);
  return cv::mean(grey(cv::Rect(x0, y0, x1 - x0, y1 - y0)))[0];
}

cv::Point2f quad_centre(const std::vector<cv::Point2f>& c, int columns, int a, int b) {
  const int i = b * columns + a;
  return 0.25f * (c[size_t(i)] + c[size_t(i + 1)] + c[size_t(i + columns)] + c[size_t(i + columns + 1)]);
}

// Whether the grid found is the whole board and not a part of a bigger one (a board file with too few
// corners): a quarter square beyond the outer row of squares on each side is the print's white margin,
// where a part of a bigger board has another row of squares, dark and light in turn.
bool grid_is_whole(const cv::Mat& grey, const std::vector<cv::Point2f>& c, const CalibrationBoard& board) {
  auto at = [&](int a, int b) { return c[size_t(b * board.columns + a)]; };
  const double dark = patch_mean(grey, quad_centre(c, board.columns, 0, 0)), light = patch_mean(grey, quad_centre(c, board.columns, 1, 0));
  const double contrast = std::abs(light - dark);
  // side: the corners along it (edge) and the row next to it inwards (inner), as functions of k.
  auto side_alternates = [&](int count, auto edge, auto inner) {
    std::vector<double> samples;
    for (int k = 0; k + 1 < count; ++k) {
      const cv::Point2f m = 0.5f * (edge(k) + edge(k + 1)), n = 0.5f * (inner(k) + inner(k + 1));
      const cv::Point2f q = m + 1.25f * (m - n);
      if (q.x < 2 || q.y < 2 || q.x > grey.cols - 3 || q.y > grey.rows - 3) return false;  // off the image: no evidence
      samples.push_back(patch_mean(grey, q));
    }
    double swing = 0;
    for (size_t k = 1; k < samples.size(); ++k) swing += std::abs(samples[k] - samples[k - 1]);
    return samples.size() > 1 && swing / double(samples.size() - 1) > 0.5 * contrast;
  };
  const int A = board.columns - 1, B = board.rows - 1;
  return !side_alternates(board.columns, [&](int k) { return at(k, 0); }, [&](int k) { return at(k, 1); }) &&
         !side_alternates(board.columns, [&](int k) { return at(k, B); }, [&](int k) { return at(k, B - 1); }) &&
         !side_alternates(board.rows, [&](int k) { return at(0, k); }, [&](int k) { return at(1, k); }) &&
         !side_alternates(board.rows, [&](int k) { return at(A, k); }, [&](int k) { return at(A - 1, k); });
}

}  // namespace

std::optional<std::vector<Eigen::Vector2d>> find_chessboard_corners(const cv::Mat& grey, const CalibrationBoard& board) {
  CV_Assert(grey.type() == CV_8UC1);
  const cv::Size pattern(board.columns, board.rows);
  const int flags = cv::CALIB_CB_NORMALIZE_IMAGE | cv::CALIB_CB_EXHAUSTIVE;
  std::vector<cv::Point2f> corners;
  bool found = false;
  if (grey.cols > 1280) {  // the sector detector on a half-size copy first: a few times faster
    cv::Mat small;
    cv::resize(grey, small, cv::Size(grey.cols / 2, grey.rows / 2), 0, 0, cv::INTER_AREA);
    found = cv::findChessboardCornersSB(small, pattern, corners, flags);
    if (found)
      for (cv::Point2f& p : corners) p = 2.0f * p + cv::Point2f(0.5f, 0.5f);  // half-size centres to full-size
  }
  if (!found && !cv::findChessboardCornersSB(grey, pattern, corners, flags)) return std::nullopt;
  if (corners.size() != size_t(board.corner_count()) || !grid_is_whole(grey, corners, board)) return std::nullopt;

  // The refinement window: under a third of the closest corner spacing, 3 to 10 px each side. (The sector
  // detector's own corners are ten times worse: 0.4 px RMS against 0.04 on the synthetic sequence.)
  double spacing = 1e9;
  for (int b = 0; b < board.rows; ++b)
    for (int a = 0; a < board.columns; ++a) {
      const cv::Point2f& p = corners[size_t(b * board.columns + a)];
      if (a + 1 < board.columns) spacing = std::min(spacing, double(cv::norm(corners[size_t(b * board.columns + a + 1)] - p)));
      if (b + 1 < board.rows) spacing = std::min(spacing, double(cv::norm(corners[size_t((b + 1) * board.columns + a)] - p)));
    }
  const int half_window = std::clamp(int(spacing / 3.0), 3, 10);
  cv::cornerSubPix(grey, corners, cv::Size(half_window, half_window), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 60, 1e-4));

  // Handedness: along a then along b turns clockwise on screen (y down) for the printed side.
  const cv::Point2f da = corners[1] - corners[0], db = corners[size_t(board.columns)] - corners[0];
  if (da.x * db.y - da.y * db.x < 0)
    for (int b = 0; b < board.rows; ++b)
      std::reverse(corners.begin() + b * board.columns, corners.begin() + (b + 1) * board.columns);
  // Square (1, 1), between corners (0, 0) and (1, 1), is black; square (2, 1) beside it white.
  if (patch_mean(grey, quad_centre(corners, board.columns, 0, 0)) > patch_mean(grey, quad_centre(corners, board.columns, 1, 0)))
    std::reverse(corners.begin(), corners.end());

  std::vector<Eigen::Vector2d> out;
  out.reserve(corners.size());
  for (const cv::Point2f& p : corners) out.emplace_back(p.x + 0.5, p.y + 0.5);  // OpenCV centres to oris's
  return out;
}

}  // namespace oris::importer
