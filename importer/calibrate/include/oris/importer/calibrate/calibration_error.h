// How far a calibrated helmet is from the truth (a synthetic helmet's truth.cameras.json), in the terms
// of the calibration goals (docs/calibration.md): per camera the focal lengths' relative error, the
// principal point's error, and the undistortion error at every pixel centre of the image, measured as
// the angle between the calibrated and the true ray expressed in pixels at the true focal length
// (fx (x_cal - x_true), fy (y_cal - y_true) in normalized coordinates: a focal error that the
// distortion compensates is no error of the ray); per camera after the first, the error of its rotation
// relative to the first (degrees) and of the baseline (mm). Cameras are matched by name; both files
// need intrinsics, poses and unit_m. Errors: InputError naming the file whose camera is missing a field.
// Pure; safe from any thread.
#pragma once

#include <string>
#include <vector>

#include "oris/importer/formats/capture_io.h"

namespace oris::importer {

struct CameraCalibrationError {
  std::string camera;
  double focal_x_rel = 0, focal_y_rel = 0;      // |f_cal / f_true - 1|
  double principal_point_px = 0;                // |c_cal - c_true|
  double undistortion_max_px = 0, undistortion_p99_px = 0, undistortion_mean_px = 0;  // over every pixel
  int worst_pixel_x = 0, worst_pixel_y = 0;     // where the undistortion error is largest
  double undistortion_centre_max_px = 0;        // over the central half of the image (a quarter of its area)
  double rotation_deg = 0;                      // relative to the first camera (0 for the first)
  double baseline_mm = 0;                       // |b_cal| - |b_true|, signed, mm (0 for the first)
};

std::vector<CameraCalibrationError> measure_calibration_error(const CamerasFile& calibrated, const std::string& calibrated_file,
                                                              const CamerasFile& truth, const std::string& truth_file);

}  // namespace oris::importer
