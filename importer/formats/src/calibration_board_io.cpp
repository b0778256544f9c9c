#include "oris/importer/formats/calibration_board_io.h"

#include <cmath>

#include "oris/importer/core/atomic_file.h"
#include "oris/importer/core/input_error.h"
#include "oris/importer/core/json_fields.h"

namespace oris::importer {

namespace {

constexpr const char* kBoardFormat = "oris.board";
constexpr int kBoardVersion = 1;

// The board's own rules; `fail(field, expected)` reports against the file being read or written.
template <typename Fail>
void check_board(const CalibrationBoard& b, Fail fail) {
  if (b.type == BoardType::chessboard) {
    for (int n : {b.columns, b.rows})
      if (n < 2 || n > 64) fail("inner_corners", "expected 2..64 inner corners along each side, got " + std::to_string(n));
    if ((b.columns + b.rows) % 2 == 0)
      fail("inner_corners", "expected one even and one odd count (such as [9, 6]) so that the board has one orientation; got [" +
                                std::to_string(b.columns) + ", " + std::to_string(b.rows) + "]");
  } else {
    for (int n : {b.columns + 1, b.rows + 1})
      if (n < 3 || n > 65) fail("squares", "expected 3..65 squares along each side, got " + std::to_string(n));
    if (b.rows % 2 != 0)
      fail("squares", "expected an odd number of rows of squares (OpenCV's ChArUco layouts differ for even ones), got " +
                          std::to_string(b.rows + 1));
    const std::optional<ArucoDictionary> dictionary = predefined_aruco_dictionary(b.dictionary);
    if (!dictionary)
      fail("dictionary", "expected one of OpenCV's predefined ArUco dictionaries (DICT_4X4_50 ... DICT_7X7_1000), got \"" +
                             b.dictionary + "\"");
    else if ((b.columns + 1) * (b.rows + 1) / 2 > dictionary->markers)
      fail("dictionary", b.dictionary + " has " + std::to_string(dictionary->markers) + " markers; the board needs " +
                             std::to_string((b.columns + 1) * (b.rows + 1) / 2));
  }
  if (!(b.square_m > 0.0 && b.square_m <= 1.0))
    fail("square_m", "expected a square side in metres, in (0, 1], got " + message_number(b.square_m));
  if (b.type == BoardType::charuco && !(b.marker_m > 0.0 && b.marker_m <= 0.9 * b.square_m))
    fail("marker_m", "expected a marker side in metres, in (0, 0.9 square_m], got " + message_number(b.marker_m));
}

}  // namespace

CalibrationBoard parse_calibration_board(const std::string& json_text, const std::string& path_for_errors) {
  const nlohmann::json doc = json::parse_json(json_text, path_for_errors);
  const json::JsonField root(doc, path_for_errors, "");
  json::check_header(root, kBoardFormat, kBoardVersion);
  const json::JsonField type = root.required("type");
  CalibrationBoard board;
  if (type.as_string() == "chessboard") {
    const json::JsonField corners = root.required("inner_corners");
    corners.expect_array_size(2);
    board.columns = corners.element(0).as_int();
    board.rows = corners.element(1).as_int();
  } else if (type.as_string() == "charuco") {
    board.type = BoardType::charuco;
    const json::JsonField squares = root.required("squares");
    squares.expect_array_size(2);
    board.columns = squares.element(0).as_int() - 1;
    board.rows = squares.element(1).as_int() - 1;
    board.marker_m = root.required("marker_m").as_double();
    board.dictionary = root.required("dictionary").as_string();
  } else {
    type.fail("expected \"chessboard\" or \"charuco\"");
  }
  board.square_m = root.required("square_m").as_double();
  check_board(board, [&](const char* field, const std::string& expected) {
    throw InputError(path_for_errors, field, expected);
  });
  return board;
}

CalibrationBoard read_calibration_board(const std::string& path) { return parse_calibration_board(read_file(path), path); }

std::string format_calibration_board(const CalibrationBoard& board) {
  check_board(board, [](const char* field, const std::string& expected) {
    throw InputError("(value being written)", field, expected);
  });
  nlohmann::ordered_json doc = json::document_header(kBoardFormat, kBoardVersion);
  if (board.type == BoardType::chessboard) {
    doc["type"] = "chessboard";
    doc["inner_corners"] = {board.columns, board.rows};
    doc["square_m"] = board.square_m;
  } else {
    doc["type"] = "charuco";
    doc["squares"] = {board.columns + 1, board.rows + 1};
    doc["square_m"] = board.square_m;
    doc["marker_m"] = board.marker_m;
    doc["dictionary"] = board.dictionary;
  }
  return json::format_json(doc);
}

void write_calibration_board(const CalibrationBoard& board, const std::string& path) {
  write_file_atomically(path, format_for_file(path, [&] { return format_calibration_board(board); }));
}

}  // namespace oris::importer
