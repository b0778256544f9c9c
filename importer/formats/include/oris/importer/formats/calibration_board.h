// CalibrationBoard: the printed board of a lens calibration (spec/formats.md, "Calibration board"), a
// chessboard of (columns + 1) x (rows + 1) squares with columns x rows inner corners. Board coordinates
// are metres, origin at the outer corner of square (0, 0) (a black one), x along the columns, y along the
// rows, z into the board (a right-handed frame that a camera facing the printed side sees unmirrored).
// Inner corner (a, b) is at ((a + 1) s, (b + 1) s, 0). One count even and the other odd (checked by the
// reader), so no rotation maps the board onto itself and every view orders its corners the same way.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace oris::importer {

struct CalibrationBoard {
  int columns = 9, rows = 6;  // inner corners along x and y
  double square_m = 0.01;     // side of a square, metres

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
