#include "oris/importer/calibrate/calibration_error.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "oris/importer/core/input_error.h"
#include "oris/importer/core/lens.h"

namespace oris::importer {

namespace {

const Camera& camera_named(const CamerasFile& file, const std::string& path, const std::string& name) {
  for (const Camera& c : file.cameras)
    if (c.name == name) {
      if (!c.intrinsics || !c.pose) throw InputError(path, "camera " + name, "expected intrinsics and a pose (a calibrated lens)");
      return c;
    }
  throw InputError(path, "cameras", "expected a camera named \"" + name + "\"");
}

// The first camera's frame to camera c's, in metres: x_c = R x_0 + t.
struct RelativePose {
  Eigen::Matrix3d R;
  Eigen::Vector3d t;
};

RelativePose relative_to(const Camera& first, const Camera& c, double unit_m) {
  const Eigen::Matrix3d R0 = first.pose->leftCols<3>(), R1 = c.pose->leftCols<3>();
  const Eigen::Vector3d t0 = first.pose->col(3), t1 = c.pose->col(3);
  return {R1 * R0.transpose(), unit_m * (t1 - R1 * R0.transpose() * t0)};
}

}  // namespace

std::vector<CameraCalibrationError> measure_calibration_error(const CamerasFile& calibrated, const std::string& calibrated_file,
                                                              const CamerasFile& truth, const std::string& truth_file) {
  if (calibrated.unit_m <= 0) throw InputError(calibrated_file, "unit_m", "expected the metres per unit of the poses");
  if (truth.unit_m <= 0) throw InputError(truth_file, "unit_m", "expected the metres per unit of the poses");
  std::vector<CameraCalibrationError> out;
  if (calibrated.cameras.empty()) return out;
  const Camera& first_cal = calibrated.cameras.front();
  const Camera& first_true = camera_named(truth, truth_file, first_cal.name);
  for (const Camera& cal : calibrated.cameras) {
    const Camera& tru = camera_named(truth, truth_file, cal.name);
    camera_named(calibrated, calibrated_file, cal.name);
    CameraCalibrationError e;
    e.camera = cal.name;
    const Intrinsics &kc = *cal.intrinsics, &kt = *tru.intrinsics;
    e.focal_x_rel = std::abs(kc.fx / kt.fx - 1.0);
    e.focal_y_rel = std::abs(kc.fy / kt.fy - 1.0);
    e.principal_point_px = std::hypot(kc.cx - kt.cx, kc.cy - kt.cy);
    const Lens lc = cal.lens(), lt = tru.lens();
    std::vector<double> errors;
    errors.reserve(size_t(tru.width) * size_t(tru.height));
    for (int j = 0; j < tru.height; ++j)
      for (int i = 0; i < tru.width; ++i) {
        const Eigen::Vector2d px(i + 0.5, j + 0.5);
        const auto nc = undistort_normalized(lc.distortion, {(px.x() - kc.cx) / kc.fx, (px.y() - kc.cy) / kc.fy});
        const auto nt = undistort_normalized(lt.distortion, {(px.x() - kt.cx) / kt.fx, (px.y() - kt.cy) / kt.fy});
        if (!nt) continue;  // outside the true lens's model: nothing to compare
        errors.push_back(nc ? std::hypot(kt.fx * (nc->x() - nt->x()), kt.fy * (nc->y() - nt->y())) : 1e9);
        if (4 * i >= tru.width && 4 * i < 3 * tru.width && 4 * j >= tru.height && 4 * j < 3 * tru.height)
          e.undistortion_centre_max_px = std::max(e.undistortion_centre_max_px, errors.back());
        if (errors.back() > e.undistortion_max_px) {
          e.undistortion_max_px = errors.back();
          e.worst_pixel_x = i;
          e.worst_pixel_y = j;
        }
      }
    if (!errors.empty()) {
      double sum = 0;
      for (double v : errors) sum += v;
      e.undistortion_mean_px = sum / double(errors.size());
      const size_t p99 = std::min(errors.size() - 1, size_t(0.99 * double(errors.size())));
      std::nth_element(errors.begin(), errors.begin() + long(p99), errors.end());
      e.undistortion_p99_px = errors[p99];
    }
    if (&cal != &first_cal) {
      const RelativePose rc = relative_to(first_cal, cal, calibrated.unit_m), rt = relative_to(first_true, tru, truth.unit_m);
      e.rotation_deg = Eigen::AngleAxisd(rc.R * rt.R.transpose()).angle() * 180.0 / std::numbers::pi;
      e.baseline_mm = 1000.0 * (rc.t.norm() - rt.t.norm());
    }
    out.push_back(e);
  }
  return out;
}

}  // namespace oris::importer
