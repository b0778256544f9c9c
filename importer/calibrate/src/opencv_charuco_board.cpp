#include "opencv_charuco_board.h"

#include <stdexcept>

namespace oris::importer {

cv::Ptr<cv::aruco::CharucoBoard> opencv_charuco_board(const CalibrationBoard& board) {
  const std::optional<ArucoDictionary> dictionary = predefined_aruco_dictionary(board.dictionary);
  if (!dictionary) throw std::invalid_argument("no predefined ArUco dictionary " + board.dictionary);
  return cv::aruco::CharucoBoard::create(
      board.columns + 1, board.rows + 1, float(board.square_m), float(board.marker_m),
      cv::aruco::getPredefinedDictionary(cv::aruco::PREDEFINED_DICTIONARY_NAME(dictionary->opencv_index)));
}

}  // namespace oris::importer
