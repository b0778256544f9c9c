#include "opencv_charuco_board.h"

#include <map>
#include <stdexcept>

namespace oris::importer {

cv::Ptr<cv::aruco::CharucoBoard> opencv_charuco_board(const CalibrationBoard& board) {
  using namespace cv::aruco;
  static const std::map<std::string, PREDEFINED_DICTIONARY_NAME> kNames = {
      {"DICT_4X4_50", DICT_4X4_50},     {"DICT_4X4_100", DICT_4X4_100},   {"DICT_4X4_250", DICT_4X4_250},
      {"DICT_4X4_1000", DICT_4X4_1000}, {"DICT_5X5_50", DICT_5X5_50},     {"DICT_5X5_100", DICT_5X5_100},
      {"DICT_5X5_250", DICT_5X5_250},   {"DICT_5X5_1000", DICT_5X5_1000}, {"DICT_6X6_50", DICT_6X6_50},
      {"DICT_6X6_100", DICT_6X6_100},   {"DICT_6X6_250", DICT_6X6_250},   {"DICT_6X6_1000", DICT_6X6_1000},
      {"DICT_7X7_50", DICT_7X7_50},     {"DICT_7X7_100", DICT_7X7_100},   {"DICT_7X7_250", DICT_7X7_250},
      {"DICT_7X7_1000", DICT_7X7_1000}};
  const auto it = kNames.find(board.dictionary);
  if (it == kNames.end()) throw std::invalid_argument("no predefined ArUco dictionary " + board.dictionary);
  return CharucoBoard::create(board.columns + 1, board.rows + 1, float(board.square_m), float(board.marker_m),
                              getPredefinedDictionary(it->second));
}

}  // namespace oris::importer
