#include "oris/importer/calibrate/helmet_calibration.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <opencv2/calib3d.hpp>

#include "oris/importer/calibrate/charuco_corners.h"
#include "oris/importer/core/camera_projection.h"
#include "oris/importer/core/input_error.h"

namespace oris::importer {

namespace {

constexpr double kMillimetresPerMetre = 1000.0;

// The board points (mm) of the corners found, in their order.
std::vector<cv::Point3f> object_points(const CalibrationBoard& board, const BoardCorners& found) {
  std::vector<cv::Point3f> out;
  for (int id : found.ids) {
    const Eigen::Vector3d c = board.corner(id % board.columns, id / board.columns, kMillimetresPerMetre);
    out.emplace_back(float(c.x()), float(c.y()), 0.0f);
  }
  return out;
}

std::vector<cv::Point2f> image_points(const BoardCorners& found) {
  std::vector<cv::Point2f> out;
  for (const Eigen::Vector2d& c : found.pixels) out.emplace_back(float(c.x()), float(c.y()));
  return out;
}

// The corners both views found (ids ascending in both): each view's pixels of them, and their board points.
void common_corners(const CalibrationBoard& board, const BoardCorners& a, const BoardCorners& b,
                    std::vector<cv::Point3f>& objects, std::vector<cv::Point2f>& points_a, std::vector<cv::Point2f>& points_b) {
  BoardCorners ca, cb;
  for (size_t i = 0, j = 0; i < a.ids.size() && j < b.ids.size();) {
    if (a.ids[i] < b.ids[j]) {
      ++i;
    } else if (b.ids[j] < a.ids[i]) {
      ++j;
    } else {
      ca.ids.push_back(a.ids[i]);
      ca.pixels.push_back(a.pixels[i++]);
      cb.pixels.push_back(b.pixels[j++]);
    }
  }
  objects = object_points(board, ca);
  points_a = image_points(ca);
  cb.ids = ca.ids;
  points_b = image_points(cb);
}

std::string board_words(const CalibrationBoard& board, const std::string& board_file) {
  return board_file + " (" + std::string(board.type == BoardType::charuco ? "ChArUco, " : "") + std::to_string(board.columns) +
         " x " + std::to_string(board.rows) + " inner corners)";
}

const cv::TermCriteria kCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 200, 1e-12);

struct LensFit {
  cv::Mat K, dist;
  double rms = 0;
  std::vector<double> view_rms;
};

LensFit fit_lens(const std::vector<std::vector<cv::Point3f>>& objects, const std::vector<std::vector<cv::Point2f>>& images,
                 cv::Size size) {
  LensFit fit;
  std::vector<cv::Mat> rvecs, tvecs;
  cv::Mat std_intrinsics, std_extrinsics, per_view;
  fit.K = cv::Mat::eye(3, 3, CV_64F);
  fit.dist = cv::Mat::zeros(5, 1, CV_64F);
  fit.rms = cv::calibrateCamera(objects, images, size, fit.K, fit.dist, rvecs, tvecs, std_intrinsics, std_extrinsics, per_view,
                                0, kCriteria);
  for (int i = 0; i < per_view.rows; ++i) fit.view_rms.push_back(per_view.at<double>(i));
  return fit;
}

CalibratedCamera calibrate_one(const CameraBoardImages& in, const CalibrationBoard& board, const std::string& board_file,
                               std::vector<int>& used_frames) {
  CalibratedCamera out;
  out.camera.name = in.camera;
  out.camera.width = in.width;
  out.camera.height = in.height;
  std::vector<size_t> found;
  for (size_t i = 0; i < in.images.size(); ++i) {
    out.images.push_back({in.images[i].frame, in.images[i].file, BoardImageUse::kNotFound, 0.0, {}});
    if (in.images[i].corners) found.push_back(i);
  }
  if (int(found.size()) < kMinCalibrationViews)
    throw InputError(in.footage, "camera " + in.camera,
                     "expected the board of " + board_words(board, board_file) +
                         (board.type == BoardType::chessboard ? " whole" : "") + " in at least " +
                         std::to_string(kMinCalibrationViews) + " images; it is found in " + std::to_string(found.size()) +
                         " of " + std::to_string(in.images.size()) + " (does the board file match the board filmed?)");
  std::vector<size_t> use = found;
  LensFit fit;
  for (int round = 0; round < 2; ++round) {
    std::vector<std::vector<cv::Point3f>> objects;
    std::vector<std::vector<cv::Point2f>> images;
    for (size_t i : use) {
      objects.push_back(object_points(board, *in.images[i].corners));
      images.push_back(image_points(*in.images[i].corners));
    }
    fit = fit_lens(objects, images, cv::Size(in.width, in.height));
    if (round == 1) break;
    std::vector<double> sorted = fit.view_rms;
    std::nth_element(sorted.begin(), sorted.begin() + long(sorted.size() / 2), sorted.end());
    const double limit = std::max(2.0 * sorted[sorted.size() / 2], 0.1);
    std::vector<size_t> kept;
    for (size_t k = 0; k < use.size(); ++k)
      if (fit.view_rms[k] <= limit) kept.push_back(use[k]);
      else out.images[use[k]].use = BoardImageUse::kRejected;
    if (kept.size() == use.size()) break;
    if (int(kept.size()) < kMinCalibrationViews) {
      for (size_t k : use) out.images[k].use = BoardImageUse::kNotFound;
      break;  // too few would be left: keep them all
    }
    use = kept;
  }
  // Per-image RMS of every found image against the final lens (rejected ones too, for the report).
  for (size_t i : found) {
    std::vector<cv::Point2f> projected;
    cv::Mat rvec, tvec;
    const std::vector<cv::Point2f> pts = image_points(*in.images[i].corners);
    const std::vector<cv::Point3f> board_points = object_points(board, *in.images[i].corners);
    cv::solvePnP(board_points, pts, fit.K, fit.dist, rvec, tvec, false, cv::SOLVEPNP_ITERATIVE);
    cv::projectPoints(board_points, rvec, tvec, fit.K, fit.dist, projected);
    double sum = 0;
    for (size_t k = 0; k < pts.size(); ++k) {
      sum += std::pow(cv::norm(projected[k] - pts[k]), 2);
      out.images[i].reprojected.emplace_back(projected[k].x, projected[k].y);
    }
    out.images[i].rms_px = std::sqrt(sum / double(pts.size()));
    if (out.images[i].use != BoardImageUse::kRejected) out.images[i].use = BoardImageUse::kUsed;
  }
  for (size_t i : use) used_frames.push_back(in.images[i].frame);
  out.rms_px = fit.rms;
  Intrinsics k;
  k.fx = fit.K.at<double>(0, 0);
  k.fy = fit.K.at<double>(1, 1);
  k.cx = fit.K.at<double>(0, 2);
  k.cy = fit.K.at<double>(1, 2);
  Distortion d;
  for (int i = 0; i < 5; ++i) d.k[size_t(i)] = fit.dist.at<double>(i);
  out.camera.intrinsics = k;
  out.camera.distortion = d;
  return out;
}

cv::Mat camera_matrix(const Intrinsics& k) {
  cv::Mat m = cv::Mat::eye(3, 3, CV_64F);
  m.at<double>(0, 0) = k.fx;
  m.at<double>(1, 1) = k.fy;
  m.at<double>(0, 2) = k.cx;
  m.at<double>(1, 2) = k.cy;
  return m;
}

cv::Mat distortion_vector(const Distortion& d) {
  cv::Mat m(5, 1, CV_64F);
  for (int i = 0; i < 5; ++i) m.at<double>(i) = d.k[size_t(i)];
  return m;
}

}  // namespace

CamerasFile HelmetCalibration::cameras_file() const {
  CamerasFile file;
  for (const CalibratedCamera& c : cameras) file.cameras.push_back(c.camera);
  file.unit_m = 1.0 / kMillimetresPerMetre;
  file.space = "helmet";
  return file;
}

HelmetCalibration calibrate_helmet(const std::vector<CameraBoardImages>& cameras, const CalibrationBoard& board,
                                   const std::string& board_file) {
  HelmetCalibration result;
  std::vector<std::vector<int>> used(cameras.size());
  for (size_t c = 0; c < cameras.size(); ++c) result.cameras.push_back(calibrate_one(cameras[c], board, board_file, used[c]));

  Pose identity = Pose::Zero();
  identity.leftCols<3>().setIdentity();
  result.cameras[0].camera.pose = identity;
  for (size_t c = 1; c < cameras.size(); ++c) {
    std::map<int, const BoardImage*> first;
    for (const BoardImage& image : cameras[0].images)
      if (image.corners && std::count(used[0].begin(), used[0].end(), image.frame)) first[image.frame] = &image;
    std::vector<std::vector<cv::Point3f>> objects;
    std::vector<std::vector<cv::Point2f>> points0, points1;
    for (const BoardImage& image : cameras[c].images) {
      if (!image.corners || !std::count(used[c].begin(), used[c].end(), image.frame)) continue;
      const auto it = first.find(image.frame);
      if (it == first.end()) continue;
      std::vector<cv::Point3f> common;
      std::vector<cv::Point2f> p0, p1;
      common_corners(board, *it->second->corners, *image.corners, common, p0, p1);
      if (board.type == BoardType::charuco && int(common.size()) < kMinCharucoCorners) continue;
      objects.push_back(std::move(common));
      points0.push_back(std::move(p0));
      points1.push_back(std::move(p1));
    }
    CalibratedCamera& out = result.cameras[c];
    out.shared_views = int(objects.size());
    if (out.shared_views < kMinSharedViews)
      throw InputError(cameras[c].footage, "camera " + cameras[c].camera,
                       "expected the board of " + board_words(board, board_file) + " seen at the same instant (frame number) by " +
                           cameras[0].camera + " and " + cameras[c].camera + " in at least " + std::to_string(kMinSharedViews) +
                           " images, to place the cameras; they share " + std::to_string(out.shared_views) + " (" +
                           cameras[0].footage + ")");
    cv::Mat K0 = camera_matrix(*result.cameras[0].camera.intrinsics), D0 = distortion_vector(*result.cameras[0].camera.distortion);
    cv::Mat K1 = camera_matrix(*out.camera.intrinsics), D1 = distortion_vector(*out.camera.distortion);
    cv::Mat R, T, E, F;
    out.stereo_rms_px = cv::stereoCalibrate(objects, points0, points1, K0, D0, K1, D1, cv::Size(cameras[0].width, cameras[0].height),
                                            R, T, E, F, cv::CALIB_FIX_INTRINSIC, kCriteria);
    Pose pose;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) pose(i, j) = R.at<double>(i, j);
      pose(i, 3) = T.at<double>(i);
    }
    out.camera.pose = pose;
  }
  for (CalibratedCamera& c : result.cameras) c.camera.projection = compose_projection(*c.camera.intrinsics, *c.camera.pose);
  return result;
}

}  // namespace oris::importer
