// What a ChArUco board (calibration_board.h, type charuco) has printed where, in OpenCV's layout: black
// squares, and in each white square a marker (a black border cell around marker-size x marker-size bits,
// a 1 bit white) of the board's dictionary, ids row by row. For rendering the board (oris synth); the
// detector reads the same layout. Board coordinates in metres. Immutable after construction; safe from
// any thread.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "oris/importer/formats/calibration_board.h"

namespace oris::importer {

class CharucoPattern {
 public:
  explicit CharucoPattern(const CalibrationBoard& board);  // requires type charuco and a valid board

  // The paint at board point b: a code shared by every point of one uniformly painted cell (a square
  // around its marker, one cell of a marker), -1 outside the squares.
  int code(const Eigen::Vector2d& b) const;
  bool dark(int code) const;  // black paint; code >= 0

 private:
  struct Marker {
    Eigen::Vector2d origin;  // its first corner (top left as printed)
    double side = 0;
    std::vector<unsigned char> bits;  // cells x cells, row-major, border included; 1 white
  };
  CalibrationBoard board_;
  int cells_ = 0;                  // marker bits + 2 border cells along a side
  std::vector<int> square_marker_;  // per square (i + (columns + 1) j): index into markers_, or -1 (a black square)
  std::vector<Marker> markers_;
};

}  // namespace oris::importer
