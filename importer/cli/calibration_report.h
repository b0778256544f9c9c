// What `oris calibrate --report` writes (format "oris.calibration_report", version 1) and the summary it
// prints: the board, and per camera its footage, image size, lens, reprojection RMS over the images used,
// every image with its use (used, not_found, rejected) and RMS, and for the cameras after the first the
// views shared with the first, the stereo RMS and the baseline (mm) and angle (degrees) to the first.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "oris/importer/calibrate/helmet_calibration.h"

namespace oris::cli {

nlohmann::ordered_json calibration_report_json(const importer::HelmetCalibration& calibration,
                                               const std::vector<importer::CameraBoardImages>& inputs,
                                               const importer::CalibrationBoard& board, const std::string& board_file);

void print_calibration_summary(const importer::HelmetCalibration& calibration, const std::string& out_path);

}  // namespace oris::cli
