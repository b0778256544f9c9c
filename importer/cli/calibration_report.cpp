#include "calibration_report.h"

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <numbers>

namespace oris::cli {

using namespace oris::importer;

namespace {

const char* use_name(BoardImageUse use) {
  switch (use) {
    case BoardImageUse::kUsed: return "used";
    case BoardImageUse::kNotFound: return "not_found";
    case BoardImageUse::kRejected: return "rejected";
  }
  return "?";
}

// Distance (mm) and rotation angle (degrees) from the first camera to `pose` (helmet space).
std::pair<double, double> baseline_and_angle(const Pose& pose) {
  const Eigen::Matrix3d R = pose.leftCols<3>();
  const Eigen::Vector3d centre = -R.transpose() * pose.col(3);
  return {centre.norm(), Eigen::AngleAxisd(R).angle() * 180.0 / std::numbers::pi};
}

int count_use(const CalibratedCamera& c, BoardImageUse use) {
  int n = 0;
  for (const CalibratedImage& image : c.images) n += image.use == use;
  return n;
}

}  // namespace

nlohmann::ordered_json calibration_report_json(const HelmetCalibration& calibration, const std::vector<CameraBoardImages>& inputs,
                                               const CalibrationBoard& board, const std::string& board_file) {
  nlohmann::ordered_json doc;
  doc["format"] = "oris.calibration_report";
  doc["version"] = 1;
  doc["board"] = {{"file", board_file},
                  {"type", board.type == BoardType::charuco ? "charuco" : "chessboard"},
                  {"inner_corners", {board.columns, board.rows}},
                  {"square_m", board.square_m}};
  nlohmann::ordered_json cameras = nlohmann::ordered_json::array();
  for (size_t c = 0; c < calibration.cameras.size(); ++c) {
    const CalibratedCamera& cam = calibration.cameras[c];
    const Intrinsics& k = *cam.camera.intrinsics;
    nlohmann::ordered_json j;
    j["name"] = cam.camera.name;
    j["footage"] = inputs[c].footage;
    j["width"] = cam.camera.width;
    j["height"] = cam.camera.height;
    j["images"] = cam.images.size();
    j["images_used"] = count_use(cam, BoardImageUse::kUsed);
    j["images_not_found"] = count_use(cam, BoardImageUse::kNotFound);
    j["images_rejected"] = count_use(cam, BoardImageUse::kRejected);
    j["rms_px"] = cam.rms_px;
    j["intrinsics"] = {{"fx", k.fx}, {"fy", k.fy}, {"cx", k.cx}, {"cy", k.cy}};
    j["distortion"] = cam.camera.distortion->k;
    if (c > 0) {
      const auto [baseline, angle] = baseline_and_angle(*cam.camera.pose);
      j["shared_views"] = cam.shared_views;
      j["stereo_rms_px"] = cam.stereo_rms_px;
      j["baseline_mm"] = baseline;
      j["angle_deg"] = angle;
    }
    nlohmann::ordered_json images = nlohmann::ordered_json::array();
    for (const CalibratedImage& image : cam.images) {
      nlohmann::ordered_json i = {{"frame", image.frame}, {"file", image.file}, {"use", use_name(image.use)}};
      if (image.use != BoardImageUse::kNotFound) {
        i["corners"] = image.reprojected.size();
        i["rms_px"] = image.rms_px;
      }
      images.push_back(i);
    }
    j["per_image"] = images;
    cameras.push_back(j);
  }
  doc["cameras"] = cameras;
  return doc;
}

void print_calibration_summary(const HelmetCalibration& calibration, const std::string& out_path) {
  std::printf("%s: %zu cameras, helmet space (the first camera's frame), millimetres\n", out_path.c_str(),
              calibration.cameras.size());
  for (size_t c = 0; c < calibration.cameras.size(); ++c) {
    const CalibratedCamera& cam = calibration.cameras[c];
    const Intrinsics& k = *cam.camera.intrinsics;
    const auto& d = cam.camera.distortion->k;
    std::printf("  %s %dx%d: %d of %zu images used (%d board not found, %d rejected), RMS %.3f px\n", cam.camera.name.c_str(),
                cam.camera.width, cam.camera.height, count_use(cam, BoardImageUse::kUsed), cam.images.size(),
                count_use(cam, BoardImageUse::kNotFound), count_use(cam, BoardImageUse::kRejected), cam.rms_px);
    std::printf("    f %.2f %.2f px, centre %.2f %.2f px, k [%.4f %.4f %.5f %.5f %.4f]\n", k.fx, k.fy, k.cx, k.cy, d[0], d[1], d[2],
                d[3], d[4]);
    if (c > 0) {
      const auto [baseline, angle] = baseline_and_angle(*cam.camera.pose);
      std::printf("    to %s: baseline %.2f mm, angle %.2f deg, %d shared views, stereo RMS %.3f px\n",
                  calibration.cameras[0].camera.name.c_str(), baseline, angle, cam.shared_views, cam.stereo_rms_px);
    }
  }
}

}  // namespace oris::cli
