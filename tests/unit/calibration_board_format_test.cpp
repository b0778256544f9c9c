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

TEST(CalibrationBoardFormat, EachRuleIsANamedError) {
  const std::string head = R"({"format": "oris.board", "version": 1, )";
  EXPECT_NE(error_of(head + R"("type": "charuco", "inner_corners": [9, 6], "square_m": 0.01})").find("type"), std::string::npos);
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
