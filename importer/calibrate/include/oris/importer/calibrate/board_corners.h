// The inner corners of a calibration board found in one footage image (OpenCV): a chessboard's
// (chessboard_corners.h: every corner or none) or a ChArUco board's (charuco_corners.h: the corners its
// markers name, part of the board allowed). Corner ids are the board's order (calibration_board.h:
// corner (a, b) is id b * columns + a), ascending; pixels in oris's convention (a pixel's centre at
// i + 0.5), distorted (footage). Safe from any thread.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "oris/importer/formats/calibration_board.h"

namespace oris::importer {

struct BoardCorners {
  std::vector<int> ids;                 // ascending
  std::vector<Eigen::Vector2d> pixels;  // one per id
};

// `grey` is CV_8UC1. nullopt where the board is not found (for a ChArUco board: fewer than
// kMinCharucoCorners corners).
std::optional<BoardCorners> find_board_corners(const cv::Mat& grey, const CalibrationBoard& board);

}  // namespace oris::importer
