// `oris eval calibration --helmet H.cameras.json --truth T.cameras.json [--out METRICS.json]`: how far
// a calibrated helmet (oris calibrate) is from a synthetic helmet's truth, per camera: focal lengths,
// principal point, the undistortion of every pixel, the rotation and baseline to the first camera
// (calibration_error.h).
#include <cstdio>
#include <nlohmann/json.hpp>

#include "arg_parser.h"
#include "command_files.h"
#include "commands.h"
#include "oris/importer/calibrate/calibration_error.h"
#include "oris/importer/core/atomic_file.h"
#include "oris/importer/core/json_fields.h"
#include "oris/importer/formats/capture_io.h"

using namespace oris::importer;

namespace oris::cli {

int run_eval_calibration(int argc, char** argv) {
  ArgParser args("oris eval calibration",
                 "How far a calibrated helmet is from the truth: focal lengths, principal point, the undistortion of every "
                 "pixel (ray error in pixels), rotation and baseline to the first camera.");
  args.option("helmet", "H.cameras.json", "the calibrated helmet (oris calibrate)", true);
  args.option("truth", "T.cameras.json", "the true cameras (a synthetic helmet's truth.cameras.json)", true);
  args.option("out", "METRICS.json", "write the errors as JSON");
  if (!args.parse(argc, argv)) return 0;
  CommandFiles files("oris eval calibration");
  files.input("--helmet", args.get("helmet"));
  files.input("--truth", args.get("truth"));
  if (args.has("out")) files.output("--out", args.get("out"));
  files.check();
  const std::vector<CameraCalibrationError> errors = measure_calibration_error(
      read_cameras_file(args.get("helmet")), args.get("helmet"), read_cameras_file(args.get("truth")), args.get("truth"));
  std::printf("%-12s %9s %9s %8s %31s %11s %9s %12s\n", "camera", "fx err %", "fy err %", "pp px",
              "undistortion max/p99/centre px", "worst at", "rot deg", "baseline mm");
  nlohmann::ordered_json cameras = nlohmann::ordered_json::array();
  for (const CameraCalibrationError& e : errors) {
    std::printf("%-12s %9.4f %9.4f %8.3f %9.4f / %7.4f / %7.4f %5d,%-5d %9.4f %12.4f\n", e.camera.c_str(), 100 * e.focal_x_rel,
                100 * e.focal_y_rel, e.principal_point_px, e.undistortion_max_px, e.undistortion_p99_px,
                e.undistortion_centre_max_px, e.worst_pixel_x, e.worst_pixel_y, e.rotation_deg, e.baseline_mm);
    cameras.push_back({{"camera", e.camera},
                       {"focal_x_rel", e.focal_x_rel},
                       {"focal_y_rel", e.focal_y_rel},
                       {"principal_point_px", e.principal_point_px},
                       {"undistortion_max_px", e.undistortion_max_px},
                       {"undistortion_p99_px", e.undistortion_p99_px},
                       {"undistortion_mean_px", e.undistortion_mean_px},
                       {"worst_pixel", {e.worst_pixel_x, e.worst_pixel_y}},
                       {"undistortion_centre_max_px", e.undistortion_centre_max_px},
                       {"rotation_deg", e.rotation_deg},
                       {"baseline_mm", e.baseline_mm}});
  }
  if (args.has("out")) {
    nlohmann::ordered_json doc = json::document_header("oris.calibration_error", 1);
    doc["cameras"] = cameras;
    write_file_atomically(args.get("out"), json::format_json(doc));
  }
  files.commit();
  return 0;
}

}  // namespace oris::cli
