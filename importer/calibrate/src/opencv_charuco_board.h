// OpenCV's ChArUco board for a CalibrationBoard of type charuco (private to importer/calibrate): the one
// place that turns oris's board into cv::aruco's, so that what synth prints (CharucoPattern) and what
// calibrate detects (find_charuco_corners) are the same board. Board coordinates in metres, which are
// OpenCV's too (x along the columns, y along the rows, origin at the outer corner of square (0, 0)).
// Errors: std::invalid_argument for a dictionary OpenCV does not predefine (the board reader refuses
// those first). Safe from any thread.
#pragma once

#include <opencv2/aruco/charuco.hpp>

#include "oris/importer/formats/calibration_board.h"

namespace oris::importer {

cv::Ptr<cv::aruco::CharucoBoard> opencv_charuco_board(const CalibrationBoard& board);

}  // namespace oris::importer
