// Finding a ChArUco board (calibration_board.h) in one footage image (OpenCV's aruco module): its
// markers (detectMarkers, tuned for marker cells down to about 2.5 px), the chessboard corners between
// them (interpolateCornersCharuco, a local homography of the markers around each corner), each refined to
// sub-pixel on the image's gradients as cornerSubPix does, over a window of a third of the local corner
// spacing (3 to 12 px each side) from which the detected markers are masked out (2 px wider), so that
// only the chessboard's own edges pull it. A corner is dropped where its window leaves the image or it
// wanders over half a window. Part of the board may be off the image: the markers name the corners seen.
// Pixels in oris's convention, distorted. Safe from any thread.
#pragma once

#include <optional>

#include "oris/importer/calibrate/board_corners.h"

namespace oris::importer {

inline constexpr int kMinCharucoCorners = 12;  // fewer: not found (a view too small to constrain the lens)

std::optional<BoardCorners> find_charuco_corners(const cv::Mat& grey, const CalibrationBoard& board);

}  // namespace oris::importer
