#include "oris/importer/calibrate/charuco_pattern.h"

#include <cmath>
#include <stdexcept>

#include "opencv_charuco_board.h"

namespace oris::importer {

namespace {
constexpr int kCodesPerSquare = 128;  // the square's own paint, then up to 127 marker cells (7 x 7 bits + border: 81)
}

CharucoPattern::CharucoPattern(const CalibrationBoard& board) : board_(board) {
  if (board.type != BoardType::charuco) throw std::invalid_argument("CharucoPattern: the board is not a ChArUco board");
  const cv::Ptr<cv::aruco::CharucoBoard> cv_board = opencv_charuco_board(board);
  const cv::Ptr<cv::aruco::Dictionary>& dictionary = cv_board->dictionary;
  cells_ = dictionary->markerSize + 2;
  square_marker_.assign(size_t((board.columns + 1) * (board.rows + 1)), -1);
  for (size_t k = 0; k < cv_board->objPoints.size(); ++k) {
    const std::vector<cv::Point3f>& corners = cv_board->objPoints[k];
    Marker m;
    m.origin = Eigen::Vector2d(corners[0].x, corners[0].y);
    m.side = double(corners[1].x - corners[0].x);
    const cv::Mat inner = cv::aruco::Dictionary::getBitsFromByteList(
        dictionary->bytesList.rowRange(cv_board->ids[k], cv_board->ids[k] + 1), dictionary->markerSize);
    m.bits.assign(size_t(cells_ * cells_), 0);
    for (int r = 0; r < dictionary->markerSize; ++r)
      for (int c = 0; c < dictionary->markerSize; ++c) m.bits[size_t((r + 1) * cells_ + c + 1)] = inner.at<unsigned char>(r, c);
    const Eigen::Vector2d centre = m.origin + Eigen::Vector2d::Constant(0.5 * m.side);
    const int i = int(std::floor(centre.x() / board.square_m)), j = int(std::floor(centre.y() / board.square_m));
    square_marker_[size_t(i + (board.columns + 1) * j)] = int(markers_.size());
    markers_.push_back(std::move(m));
  }
}

int CharucoPattern::code(const Eigen::Vector2d& b) const {
  const int i = int(std::floor(b.x() / board_.square_m)), j = int(std::floor(b.y() / board_.square_m));
  if (i < 0 || j < 0 || i > board_.columns || j > board_.rows) return -1;
  const int square = i + (board_.columns + 1) * j;
  const int marker = square_marker_[size_t(square)];
  if (marker < 0) return square * kCodesPerSquare;
  const Marker& m = markers_[size_t(marker)];
  const Eigen::Vector2d local = (b - m.origin) / m.side * double(cells_);
  const int c = int(std::floor(local.x())), r = int(std::floor(local.y()));
  if (c < 0 || r < 0 || c >= cells_ || r >= cells_) return square * kCodesPerSquare;
  return square * kCodesPerSquare + 1 + r * cells_ + c;
}

bool CharucoPattern::dark(int code) const {
  const int square = code / kCodesPerSquare, cell = code % kCodesPerSquare;
  const int marker = square_marker_[size_t(square)];
  if (marker < 0) return true;
  if (cell == 0) return false;
  return markers_[size_t(marker)].bits[size_t(cell - 1)] == 0;
}

}  // namespace oris::importer
