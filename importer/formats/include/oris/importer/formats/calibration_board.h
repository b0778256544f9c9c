// CalibrationBoard: the printed board of a lens calibration (spec/formats.md, "Calibration board"), a
// chessboard of (columns + 1) x (rows + 1) squares with columns x rows inner corners. Board coordinates
// are metres, origin at the outer corner of square (0, 0) (a black one), x along the columns, y along the
// rows, z into the board (a right-handed frame that a camera facing the printed side sees unmirrored).
// Inner corner (a, b) is at ((a + 1) s, (b + 1) s, 0).
//   chessboard: one count even and the other odd (checked by the reader), so no rotation maps the board
//     onto itself and every view orders its corners the same way; a view must see every corner.
//   charuco: a ChArUco board (OpenCV's aruco module): an ArUco marker of side marker_m in every white
//     square, ids 0, 1, ... row by row, from one of OpenCV's predefined dictionaries; the markers name the
//     corners, so a view may see part of the board (the image's corners included). The layout is OpenCV
//     4.6's, which later versions call the legacy one where the square rows are even: the reader asks for
//     an odd number of square rows (an even count of inner-corner rows), where both agree.
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <vector>

namespace oris::importer {

enum class BoardType { chessboard, charuco };

// One of OpenCV's predefined ArUco dictionaries: its place in cv::aruco::PREDEFINED_DICTIONARY_NAME
// (DICT_4X4_50 = 0, DICT_4X4_100, DICT_4X4_250, DICT_4X4_1000, DICT_5X5_50 = 4, ... DICT_7X7_1000 = 15)
// and how many markers it has.
struct ArucoDictionary {
  int opencv_index = 0;
  int markers = 0;
};

// The dictionary named "DICT_<n>X<n>_<count>" (n 4..7, count 50, 100, 250 or 1000); nullopt for another name.
inline std::optional<ArucoDictionary> predefined_aruco_dictionary(const std::string& name) {
  constexpr std::array<int, 4> kCounts = {50, 100, 250, 1000};
  for (int n = 4; n <= 7; ++n)
    for (int k = 0; k < 4; ++k)
      if (name == "DICT_" + std::to_string(n) + "X" + std::to_string(n) + "_" + std::to_string(kCounts[size_t(k)]))
        return ArucoDictionary{4 * (n - 4) + k, kCounts[size_t(k)]};
  return std::nullopt;
}

struct CalibrationBoard {
  BoardType type = BoardType::chessboard;
  int columns = 9, rows = 6;  // inner corners along x and y (a ChArUco board has columns + 1 x rows + 1 squares)
  double square_m = 0.01;     // side of a square, metres
  double marker_m = 0.0;      // charuco: side of a marker, metres, under square_m
  std::string dictionary;     // charuco: OpenCV's predefined dictionary, e.g. "DICT_4X4_100"

  // The ChArUco board oris synth films by default: 12 x 9 squares of 14 mm (11 x 8 inner corners),
  // 10 mm markers of DICT_4X4_100 (16.8 x 12.6 cm).
  static CalibrationBoard default_charuco() {
    CalibrationBoard b;
    b.type = BoardType::charuco;
    b.columns = 11;
    b.rows = 8;
    b.square_m = 0.014;
    b.marker_m = 0.010;
    b.dictionary = "DICT_4X4_100";
    return b;
  }

  int corner_count() const { return columns * rows; }
  // Inner corner (a, b), row-major (index b * columns + a), in board coordinates scaled by `unit_per_m`.
  Eigen::Vector3d corner(int a, int b, double unit_per_m = 1.0) const {
    return Eigen::Vector3d((a + 1) * square_m, (b + 1) * square_m, 0.0) * unit_per_m;
  }
  std::vector<Eigen::Vector3d> corners(double unit_per_m = 1.0) const {
    std::vector<Eigen::Vector3d> out;
    out.reserve(size_t(corner_count()));
    for (int b = 0; b < rows; ++b)
      for (int a = 0; a < columns; ++a) out.push_back(corner(a, b, unit_per_m));
    return out;
  }
  // Square (i, j), i in 0..columns, j in 0..rows, is black when i + j is even.
  static bool square_is_black(int i, int j) { return ((i + j) & 1) == 0; }
};

}  // namespace oris::importer
