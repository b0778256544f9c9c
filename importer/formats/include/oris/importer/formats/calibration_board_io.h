// The calibration board file `NAME.board.json` (spec/formats.md): {"format": "oris.board", "version": 1,
// "type": "chessboard", "inner_corners": [9, 6], "square_m": 0.01}, or an extension of it, a ChArUco
// board: {..., "type": "charuco", "squares": [12, 9], "square_m": 0.012, "marker_m": 0.009,
// "dictionary": "DICT_4X4_100"} (calibration_board.h). Errors: InputError naming the file and the field
// (another type; chessboard counts outside 2..64 or both even or both odd; charuco squares outside 3..65
// or an even number of rows, a dictionary OpenCV does not predefine or too small for the board, a marker
// over 0.9 of the square; a square outside (0, 1] m).
#pragma once

#include <string>

#include "oris/importer/formats/calibration_board.h"

namespace oris::importer {

CalibrationBoard read_calibration_board(const std::string& path);
CalibrationBoard parse_calibration_board(const std::string& json_text, const std::string& path_for_errors);
std::string format_calibration_board(const CalibrationBoard& board);
void write_calibration_board(const CalibrationBoard& board, const std::string& path);

}  // namespace oris::importer
