// Finding a calibration chessboard in one footage image (OpenCV): the board's inner corners detected by
// the sector-based detector (findChessboardCornersSB, on a half-size copy first when the image is wider
// than 1280 px; the classic detector takes seconds to give up on an image without the board), refined
// to sub-pixel positions on the full image (cornerSubPix), and put in the board's own order (calibration_board.h: corner (a, b) at
// index b * columns + a), whatever way round the detector listed them: a mirrored listing is flipped by
// the board's handedness, a half-turned one by the colour of square (1, 1), which is black. Pixels in
// oris's convention (a pixel's centre at i + 0.5), distorted (footage). Safe from any thread.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "oris/importer/formats/calibration_board.h"

namespace oris::importer {

// `grey` is CV_8UC1. nullopt unless every inner corner is found, and when the grid found is part of a
// bigger chessboard (its outer squares are not bordered by the print's white margin).
std::optional<std::vector<Eigen::Vector2d>> find_chessboard_corners(const cv::Mat& grey, const CalibrationBoard& board);

}  // namespace oris::importer
