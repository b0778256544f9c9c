// The calibration board file (spec/formats.md, "Calibration board"): the spec's example, a round trip,
// and each rule a named error.
#include <gtest/gtest.h>

#include "oris/importer/core/input_error.h"
#include "oris/importer/formats/calibration_board_io.h"

using namespace oris::importer;

namespace {

std::string error_of(const std::string& json) {
  try {
    parse_calibration_board(json, "b.board.json");
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "b.board.json");
    return e.path() + ": " + e.expected();
  }
  return "";
}

TEST(CalibrationBoardFormat, SpecExampleAndRoundTrip) {
  const CalibrationBoard b = parse_calibration_board(
      R"({"format": "oris.board", "version": 1, "type": "chessboard", "inner_corners": [9, 6], "square_m": 0.01})", "b.board.json");
  EXPECT_EQ(b.columns, 9);
  EXPECT_EQ(b.rows, 6);
  EXPECT_DOUBLE_EQ(b.square_m, 0.01);
  EXPECT_EQ(b.corners().size(), 54u);
  EXPECT_EQ(b.corners()[9], Eigen::Vector3d(0.01, 0.02, 0.0));  // corner (0, 1): row-major, one square in
  const CalibrationBoard back = parse_calibration_board(format_calibration_board(b), "round trip");
  EXPECT_EQ(back.columns, 9);
  EXPECT_EQ(back.rows, 6);
  EXPECT_DOUBLE_EQ(back.square_m, 0.01);
}

TEST(CalibrationBoardFormat, CharucoBoardReadsWritesAndHasTheChessboardsCorners) {
  const CalibrationBoard b = parse_calibration_board(
      R"({"format": "oris.board", "version": 1, "type": "charuco", "squares": [12, 9], "square_m": 0.014, "marker_m": 0.01,
          "dictionary": "DICT_4X4_100"})",
      "b.board.json");
  EXPECT_EQ(b.type, BoardType::charuco);
  EXPECT_EQ(b.columns, 11);  // inner corners: one fewer than the squares
  EXPECT_EQ(b.rows, 8);
  EXPECT_DOUBLE_EQ(b.marker_m, 0.01);
  EXPECT_EQ(b.dictionary, "DICT_4X4_100");
  EXPECT_EQ(b.corners()[11], Eigen::Vector3d(0.014, 0.028, 0.0));  // corner (0, 1)
  const std::string text = format_calibration_board(b);
  EXPECT_NE(text.find("\"type\": \"charuco\""), std::string::npos) << text;
  EXPECT_EQ(text.find("inner_corners"), std::string::npos) << text;  // a ChArUco board is given by its squares
  const CalibrationBoard back = parse_calibration_board(text, "round trip");
  EXPECT_EQ(back.type, BoardType::charuco);
  EXPECT_EQ(back.columns, 11);
  EXPECT_EQ(back.rows, 8);
  EXPECT_DOUBLE_EQ(back.square_m, 0.014);
  EXPECT_DOUBLE_EQ(back.marker_m, 0.01);
  EXPECT_EQ(back.dictionary, "DICT_4X4_100");
  // OpenCV's enumeration (opencv2/aruco/dictionary.hpp): DICT_4X4_50 = 0 ... DICT_7X7_1000 = 15.
  EXPECT_EQ(predefined_aruco_dictionary("DICT_4X4_50")->opencv_index, 0);
  EXPECT_EQ(predefined_aruco_dictionary("DICT_5X5_250")->opencv_index, 6);
  EXPECT_EQ(predefined_aruco_dictionary("DICT_7X7_1000")->opencv_index, 15);
  EXPECT_EQ(predefined_aruco_dictionary("DICT_6X6_100")->markers, 100);
  EXPECT_FALSE(predefined_aruco_dictionary("DICT_ARUCO_ORIGINAL").has_value());
  EXPECT_FALSE(predefined_aruco_dictionary("DICT_4X5_50").has_value());
  const CalibrationBoard standard = CalibrationBoard::default_charuco();
  EXPECT_EQ(parse_calibration_board(format_calibration_board(standard), "default").dictionary, "DICT_4X4_100");
}

TEST(CalibrationBoardFormat, EachRuleIsANamedError) {
  const std::string head = R"({"format": "oris.board", "version": 1, )";
  EXPECT_NE(error_of(head + R"("type": "circles", "inner_corners": [9, 6], "square_m": 0.01})").find("type"), std::string::npos);
  const std::string charuco = head + R"("type": "charuco", "square_m": 0.014, )";
  EXPECT_NE(error_of(charuco + R"("squares": [12, 8], "marker_m": 0.01, "dictionary": "DICT_4X4_100"})").find("odd number of rows"),
            std::string::npos);
  EXPECT_NE(error_of(charuco + R"("squares": [12, 9], "marker_m": 0.01, "dictionary": "DICT_4X4_50"})").find("dictionary: DICT_4X4_50 has 50"),
            std::string::npos);
  EXPECT_NE(error_of(charuco + R"("squares": [12, 9], "marker_m": 0.01, "dictionary": "4x4"})").find("dictionary"), std::string::npos);
  EXPECT_NE(error_of(charuco + R"("squares": [12, 9], "marker_m": 0.014, "dictionary": "DICT_4X4_100"})").find("marker_m"),
            std::string::npos);
  EXPECT_NE(error_of(charuco + R"("squares": [12, 9], "dictionary": "DICT_4X4_100"})").find("marker_m"), std::string::npos);
  EXPECT_NE(error_of(charuco + R"("squares": [2, 9], "marker_m": 0.01, "dictionary": "DICT_4X4_100"})").find("squares"),
            std::string::npos);
  EXPECT_NE(error_of(head + R"("type": "chessboard", "inner_corners": [8, 6], "square_m": 0.01})").find("one even and one odd"),
            std::string::npos);
  EXPECT_NE(error_of(head + R"("type": "chessboard", "inner_corners": [1, 6], "square_m": 0.01})").find("inner_corners"),
            std::string::npos);
  EXPECT_NE(error_of(head + R"("type": "chessboard", "inner_corners": [9, 6], "square_m": 0})").find("square_m"), std::string::npos);
  EXPECT_NE(error_of(head + R"("type": "chessboard", "inner_corners": [9], "square_m": 0.01})").find("inner_corners"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"format": "oris.cameras", "version": 1})").find("format"), std::string::npos);
}

}  // namespace
