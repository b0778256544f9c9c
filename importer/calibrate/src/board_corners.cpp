#include "oris/importer/calibrate/board_corners.h"

#include <numeric>

#include "oris/importer/calibrate/charuco_corners.h"
#include "oris/importer/calibrate/chessboard_corners.h"

namespace oris::importer {

std::optional<BoardCorners> find_board_corners(const cv::Mat& grey, const CalibrationBoard& board) {
  if (board.type == BoardType::charuco) return find_charuco_corners(grey, board);
  std::optional<std::vector<Eigen::Vector2d>> corners = find_chessboard_corners(grey, board);
  if (!corners) return std::nullopt;
  BoardCorners out;
  out.ids.resize(corners->size());
  std::iota(out.ids.begin(), out.ids.end(), 0);
  out.pixels = std::move(*corners);
  return out;
}

}  // namespace oris::importer
