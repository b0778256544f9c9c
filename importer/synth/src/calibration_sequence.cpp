#include "oris/synth/calibration_sequence.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>

#include "oris/importer/calibrate/charuco_pattern.h"
#include "oris/importer/core/lens.h"

using namespace oris::importer;

namespace oris::synth {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kDegree = std::numbers::pi / 180.0;

struct CameraFrame {
  Eigen::Matrix3d R;  // space to camera
  Eigen::Vector3d t;
  Eigen::Vector3d centre;
};

CameraFrame camera_frame(const Camera& c) {
  CameraFrame f;
  f.R = c.pose->leftCols<3>();
  f.t = c.pose->col(3);
  f.centre = -f.R.transpose() * f.t;
  return f;
}

// The board's printed outline with its white margin (half a square beyond the outer squares), metres.
struct BoardExtent {
  double u0, v0, u1, v1;
};

BoardExtent board_extent(const CalibrationBoard& b) {
  return {-0.5 * b.square_m, -0.5 * b.square_m, (b.columns + 1.5) * b.square_m, (b.rows + 1.5) * b.square_m};
}

// The sensor pixel of space point X in camera c, or nullopt when behind it or where the lens folds.
std::optional<Eigen::Vector2d> sensor_pixel(const Camera& c, const CameraFrame& f, const Eigen::Vector3d& X) {
  const Eigen::Vector3d p = f.R * X + f.t;
  if (p.z() <= 0) return std::nullopt;
  const Eigen::Vector2d ideal = p.head<2>() / p.z();
  const Eigen::Vector2d d = distort_normalized(c.distortion.value_or(Distortion{}), ideal);
  const std::optional<Eigen::Vector2d> back = undistort_normalized(c.distortion.value_or(Distortion{}), d);
  if (!back || (*back - ideal).norm() > 1e-6 * (1.0 + ideal.norm())) return std::nullopt;
  const Intrinsics& k = *c.intrinsics;
  return Eigen::Vector2d(k.fx * d.x() + k.cx, k.fy * d.y() + k.cy);
}

// The middle of the board's squares, board coordinates (metres).
Eigen::Vector3d board_centre(const CalibrationBoard& board) {
  return Eigen::Vector3d(0.5 * (board.columns + 1) * board.square_m, 0.5 * (board.rows + 1) * board.square_m, 0);
}

// Whether the board's printed side faces the camera of frame f at `pose`, within 72 degrees.
bool faces_camera(const CameraFrame& f, const CalibrationBoard& board, double unit_per_m, const BoardPose& pose) {
  const Eigen::Vector3d centre = pose.rotation * (unit_per_m * board_centre(board)) + pose.translation;
  const Eigen::Vector3d front = -pose.rotation.col(2);  // towards whoever sees the printed side
  return front.dot((f.centre - centre).normalized()) >= std::cos(72 * kDegree);
}

// Whether camera c sees the whole printed board at `pose`, its front, at least `margin_px` inside.
bool sees_whole_board(const Camera& c, const CalibrationBoard& board, double unit_per_m, const BoardPose& pose,
                      double margin_px) {
  const CameraFrame f = camera_frame(c);
  if (!faces_camera(f, board, unit_per_m, pose)) return false;
  const BoardExtent e = board_extent(board);
  for (int i = 0; i <= 4; ++i)
    for (int j = 0; j <= 4; ++j) {
      if (i % 4 != 0 && j % 4 != 0) continue;  // the outline, five points a side
      const Eigen::Vector3d b(e.u0 + (e.u1 - e.u0) * i / 4.0, e.v0 + (e.v1 - e.v0) * j / 4.0, 0.0);
      const std::optional<Eigen::Vector2d> px = sensor_pixel(c, f, pose.rotation * (unit_per_m * b) + pose.translation);
      if (!px || px->x() < margin_px || px->y() < margin_px || px->x() > c.width - margin_px || px->y() > c.height - margin_px)
        return false;
    }
  return true;
}

// The pixels of the inner corners of a ChArUco board that camera c can find at `pose` (the printed side
// facing it): those whose 2 x 2 squares around them (the markers that name them) are on the image, 3 px
// inside, each square side at least 28 px (a marker cell of 3.3 px, a refinement window of 2.5 px each side).
std::vector<Eigen::Vector2d> charuco_corners_seen(const Camera& c, const CalibrationBoard& board, double unit_per_m,
                                                  const BoardPose& pose) {
  std::vector<Eigen::Vector2d> out;
  const CameraFrame f = camera_frame(c);
  if (!faces_camera(f, board, unit_per_m, pose)) return out;
  // The squares' corners (columns + 2) x (rows + 2), the outer ones included.
  const int nu = board.columns + 2, nv = board.rows + 2;
  std::vector<std::optional<Eigen::Vector2d>> grid(size_t(nu * nv));
  for (int v = 0; v < nv; ++v)
    for (int u = 0; u < nu; ++u) {
      const Eigen::Vector3d b(u * board.square_m, v * board.square_m, 0.0);
      std::optional<Eigen::Vector2d> px = sensor_pixel(c, f, pose.rotation * (unit_per_m * b) + pose.translation);
      if (px && (px->x() < 3.0 || px->y() < 3.0 || px->x() > c.width - 3.0 || px->y() > c.height - 3.0)) px.reset();
      grid[size_t(v * nu + u)] = px;
    }
  for (int b = 0; b < board.rows; ++b)
    for (int a = 0; a < board.columns; ++a) {
      bool ok = true;  // grid points (a .. a + 2, b .. b + 2) around inner corner (a, b) = grid (a + 1, b + 1)
      for (int dv = 0; dv <= 2 && ok; ++dv)
        for (int du = 0; du <= 2 && ok; ++du) {
          const auto& p = grid[size_t((b + dv) * nu + a + du)];
          ok = p.has_value();
          if (ok && du > 0) ok = (*p - *grid[size_t((b + dv) * nu + a + du - 1)]).norm() >= 28.0;
          if (ok && dv > 0) ok = (*p - *grid[size_t((b + dv - 1) * nu + a + du)]).norm() >= 28.0;
        }
      if (ok) out.push_back(*grid[size_t((b + 1) * nu + a + 1)]);
    }
  return out;
}

// The pixels of the corners camera c finds in a view that calibrates, empty for one that does not: every
// corner of a chessboard seen whole (12 px inside), the findable corners of a ChArUco board where there
// are at least 24.
std::vector<Eigen::Vector2d> calibrating_view(const Camera& c, const CalibrationBoard& board, double unit_per_m,
                                              const BoardPose& pose) {
  std::vector<Eigen::Vector2d> out;
  if (board.type == BoardType::charuco) {
    out = charuco_corners_seen(c, board, unit_per_m, pose);
    if (out.size() < 24) out.clear();
  } else if (sees_whole_board(c, board, unit_per_m, pose, 12.0)) {
    const CameraFrame f = camera_frame(c);
    for (const Eigen::Vector3d& b : board.corners(unit_per_m))
      if (const auto px = sensor_pixel(c, f, pose.rotation * b + pose.translation)) out.push_back(*px);
  }
  return out;
}

Eigen::Matrix3d axis_angle(const Eigen::Vector3d& axis, double angle) {
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

// A board whose printed side faces `towards` from `centre`, its x roughly along `right`, tilted.
BoardPose facing_pose(const CalibrationBoard& board, double unit_per_m, const Eigen::Vector3d& centre,
                      const Eigen::Vector3d& towards, const Eigen::Vector3d& right, SynthRandom& random) {
  const Eigen::Vector3d z = (centre - towards).normalized();  // into the board, away from the viewer
  const Eigen::Vector3d x = (right - right.dot(z) * z).normalized();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix3d base;
  base << x, y, z;
  const double azimuth = 2.0 * std::numbers::pi * random.uniform();
  const double tilt = (15.0 + 35.0 * random.uniform()) * kDegree;
  const double roll = (-25.0 + 50.0 * random.uniform()) * kDegree;
  BoardPose pose;
  pose.rotation = base * axis_angle(Eigen::Vector3d(std::cos(azimuth), std::sin(azimuth), 0), tilt) *
                  axis_angle(Eigen::Vector3d::UnitZ(), roll);
  pose.translation = centre - pose.rotation * (unit_per_m * board_centre(board));
  return pose;
}

}  // namespace

std::vector<BoardPose> calibration_board_poses(const std::vector<Camera>& cameras, const CalibrationBoard& board,
                                               double unit_per_m, int count, std::uint64_t seed) {
  std::vector<CameraFrame> frames;
  Eigen::Vector3d helmet = Eigen::Vector3d::Zero(), converge = Eigen::Vector3d::Zero(), right = Eigen::Vector3d::Zero();
  for (const Camera& c : cameras) {
    frames.push_back(camera_frame(c));
    helmet += frames.back().centre / double(cameras.size());
    converge += (frames.back().centre + 0.15 * unit_per_m * frames.back().R.row(2).transpose()) / double(cameras.size());
    right += frames.back().R.row(0).transpose();
  }
  const int ncam = static_cast<int>(cameras.size());
  constexpr int kCellsX = 5, kCellsY = 4;
  std::vector<BoardPose> poses;
  std::vector<int> next_cell(cameras.size(), 0);
  for (int k = 0; k < count; ++k) {
    SynthRandom random = SynthRandom::for_stream(seed, k, 0, RandomStream::board_pose);
    const bool shared = ncam > 1 && k % 3 == 2;
    const int target = shared ? -1 : (k - k / 3 * (ncam > 1 ? 1 : 0)) % ncam;
    const int cell = shared ? 0 : next_cell[size_t(target)]++;
    // Cells visited in a spread order: 0 7 14 1 8 ... of the 5 x 4 grid (7 is prime to 20). A ChArUco
    // board visits the image's four corner cells first, then the spread order from its sixth place (so that
    // with 20 poses a camera, 60 in all, the four it leaves out are not corners): the corners twice.
    constexpr int kCorners[4] = {0, kCellsX - 1, kCellsX * (kCellsY - 1), kCellsX * kCellsY - 1};
    const int spread = board.type == BoardType::charuco && cell < 4 ? kCorners[cell]
                       : board.type == BoardType::charuco       ? ((cell - 4 + 5) * 7) % (kCellsX * kCellsY)
                                                                : (cell * 7) % (kCellsX * kCellsY);
    // Up to 300 draws; the whole board must be seen. A shared pose takes the first that every camera sees;
    // a camera's pose the one whose nearest inner corner comes closest to its cell's anchor: the image's
    // corner or edge for a cell on the border (so that the lens is measured out to the corners), the cell's
    // centre inside.
    BoardPose pose;
    bool found = false;
    double best = std::numeric_limits<double>::infinity();
    for (int attempt = 0; attempt < 300 && !(shared && found); ++attempt) {
      if (shared) {
        const Eigen::Vector3d offset(0.03 * (2 * random.uniform() - 1), 0.03 * (2 * random.uniform() - 1),
                                     0.04 * (2 * random.uniform() - 1));
        const BoardPose candidate = facing_pose(board, unit_per_m, converge + unit_per_m * offset, helmet, right, random);
        found = std::all_of(cameras.begin(), cameras.end(),
                            [&](const Camera& c) { return !calibrating_view(c, board, unit_per_m, candidate).empty(); });
        if (found || attempt == 0) pose = candidate;
        continue;
      }
      const Camera& c = cameras[size_t(target)];
      const CameraFrame& f = frames[size_t(target)];
      const int gx = spread % kCellsX, gy = spread / kCellsX;
      // The cell widened to the image's border where it touches it (a chessboard: a tenth beyond it).
      const double out = board.type == BoardType::charuco ? 0.0 : 0.1;
      const double x0 = gx == 0 ? -out : double(gx) / kCellsX, x1 = gx == kCellsX - 1 ? 1 + out : double(gx + 1) / kCellsX;
      const double y0 = gy == 0 ? -out : double(gy) / kCellsY, y1 = gy == kCellsY - 1 ? 1 + out : double(gy + 1) / kCellsY;
      const double sx = x0 + (x1 - x0) * random.uniform(), sy = y0 + (y1 - y0) * random.uniform();
      const Intrinsics& in = *c.intrinsics;
      const Eigen::Vector2d sensor((sx * c.width - in.cx) / in.fx, (sy * c.height - in.cy) / in.fy);
      std::optional<Eigen::Vector2d> ideal = undistort_normalized(c.distortion.value_or(Distortion{}), sensor);
      if (!ideal) continue;
      // A ChArUco board on a border cell hangs over the border: its centre up to 30% farther out, in the
      // ideal pinhole's terms (the lens model does not invert far beyond the image).
      if (board.type == BoardType::charuco && (gx == 0 || gy == 0 || gx == kCellsX - 1 || gy == kCellsY - 1))
        *ideal *= 1.0 + 0.3 * random.uniform();
      const Eigen::Vector3d direction = (f.R.transpose() * Eigen::Vector3d(ideal->x(), ideal->y(), 1.0)).normalized();
      const double distance = (0.10 + 0.12 * random.uniform()) * unit_per_m;
      const BoardPose candidate =
          facing_pose(board, unit_per_m, f.centre + distance * direction, f.centre, f.R.row(0).transpose(), random);
      if (attempt == 0) pose = candidate;
      const std::vector<Eigen::Vector2d> seen = calibrating_view(c, board, unit_per_m, candidate);
      if (seen.empty()) continue;
      const Eigen::Vector2d anchor(c.width * (gx == 0 ? 0.0 : gx == kCellsX - 1 ? 1.0 : (gx + 0.5) / kCellsX),
                                   c.height * (gy == 0 ? 0.0 : gy == kCellsY - 1 ? 1.0 : (gy + 0.5) / kCellsY));
      double nearest = std::numeric_limits<double>::infinity();
      for (const Eigen::Vector2d& px : seen) nearest = std::min(nearest, (px - anchor).norm());
      if (nearest < best) {
        best = nearest;
        pose = candidate;
        found = true;
      }
    }
    poses.push_back(pose);  // none seen whole: the first draw stays, a view the calibration rejects
  }
  return poses;
}

SensorRays::SensorRays(const Camera& camera) : camera_(camera) {
  const Lens lens = camera.lens();
  rays_.resize(size_t(camera.width + 1) * size_t(camera.height + 1));
  for (int j = 0; j <= camera.height; ++j)
    for (int i = 0; i <= camera.width; ++i) {
      const Eigen::Vector2d d((i - lens.intrinsics.cx) / lens.intrinsics.fx, (j - lens.intrinsics.cy) / lens.intrinsics.fy);
      const std::optional<Eigen::Vector2d> ideal = undistort_normalized(lens.distortion, d);
      rays_[size_t(j) * size_t(camera.width + 1) + size_t(i)] = ideal ? *ideal : Eigen::Vector2d(kNaN, kNaN);
    }
}

cv::Mat render_board_image(const SensorRays& rays, const CalibrationBoard& board, double unit_per_m,
                           const BoardPose& pose, const Eigen::Vector3d& light, const SensorModel& sensor,
                           SynthRandom& random) {
  const Camera& camera = rays.camera();
  const CameraFrame f = camera_frame(camera);
  // The board in camera coordinates: b (metres) -> Rc (unit_per_m b) + tc.
  const Eigen::Matrix3d Rc = f.R * pose.rotation;
  const Eigen::Vector3d tc = f.R * pose.translation + f.t;
  const Eigen::Vector3d normal = Rc.col(2);  // into the board
  const bool front = normal.dot(-tc) < 0;    // the camera (origin) is on the printed side
  const Eigen::Vector3d light_c = f.R * light + f.t;
  const BoardExtent e = board_extent(board);
  const double plane = normal.dot(tc);

  // Board coordinates (metres) where the ray of ideal normalized position n meets the board's plane.
  auto hit = [&](const Eigen::Vector2d& n, Eigen::Vector2d& b) {
    const Eigen::Vector3d ray(n.x(), n.y(), 1.0);
    const double denom = normal.dot(ray);
    if (!std::isfinite(denom) || std::abs(denom) < 1e-12) return false;
    const double s = plane / denom;
    if (s <= 0) return false;
    const Eigen::Vector3d local = Rc.transpose() * (s * ray - tc) / unit_per_m;
    b = local.head<2>();
    return b.x() >= e.u0 && b.x() < e.u1 && b.y() >= e.v0 && b.y() < e.v1;
  };
  // What a ray sees: -1 the room, -2 the white margin, -3 the board's back, else the print: square
  // i + (columns + 1) j of a chessboard, CharucoPattern's code of a ChArUco board.
  const std::optional<CharucoPattern> charuco =
      board.type == BoardType::charuco ? std::optional<CharucoPattern>(std::in_place, board) : std::nullopt;
  auto region = [&](const Eigen::Vector2d& n) {
    Eigen::Vector2d b;
    if (!hit(n, b)) return -1;
    if (!front) return -3;
    if (charuco) {
      const int code = charuco->code(b);
      return code < 0 ? -2 : code;
    }
    const int i = static_cast<int>(std::floor(b.x() / board.square_m)), j = static_cast<int>(std::floor(b.y() / board.square_m));
    if (i < 0 || j < 0 || i > board.columns || j > board.rows) return -2;
    return i + (board.columns + 1) * j;
  };
  auto room = [](const Eigen::Vector2d& n) { return 0.07 + 0.03 * std::sin(2.1 * n.x() + 0.4) * std::cos(1.7 * n.y() - 0.3); };
  auto print = [&](int code) {  // the board's albedo: back, margin, squares
    if (code == -3) return 0.32;
    if (code == -2) return 0.86;
    if (charuco) return charuco->dark(code) ? 0.05 : 0.86;
    return CalibrationBoard::square_is_black(code % (board.columns + 1), code / (board.columns + 1)) ? 0.05 : 0.86;
  };
  // Light on the board's plane at ray n: a lamp on the helmet plus the room's, a matte print.
  auto lighting = [&](const Eigen::Vector2d& n) {
    const Eigen::Vector3d ray(n.x(), n.y(), 1.0);
    const Eigen::Vector3d p = (plane / normal.dot(ray)) * ray;
    const Eigen::Vector3d to_light = light_c - p;
    const double d = to_light.norm();
    const double reference = 0.15 * unit_per_m;
    const double lamp = std::abs(normal.dot(to_light)) / d * reference * reference / (d * d);
    return 0.3 + 0.7 * std::min(lamp, 1.5);
  };

  cv::Mat radiance(camera.height, camera.width, CV_32FC1);
  constexpr int kSamples = 8;
  for (int j = 0; j < camera.height; ++j) {
    float* row = radiance.ptr<float>(j);
    int left_top = region(rays.at(0, j)), left_bottom = region(rays.at(0, j + 1));
    for (int i = 0; i < camera.width; ++i) {
      const Eigen::Vector2d n00 = rays.at(i, j), n10 = rays.at(i + 1, j), n01 = rays.at(i, j + 1), n11 = rays.at(i + 1, j + 1);
      const int right_top = region(n10), right_bottom = region(n11);
      const Eigen::Vector2d centre = 0.25 * (n00 + n10 + n01 + n11);
      const bool uniform = left_top == right_top && left_top == left_bottom && left_top == right_bottom;
      double value = 0.0;  // outside what the lens model covers: black
      if (centre.allFinite()) {
        const double light_here = uniform && left_top == -1 ? 1.0 : lighting(centre);
        auto shade = [&](int code, const Eigen::Vector2d& n) { return code == -1 ? room(n) : print(code) * light_here; };
        if (uniform) {
          value = shade(left_top, centre);
        } else {
          for (int b = 0; b < kSamples; ++b)
            for (int a = 0; a < kSamples; ++a) {
              const double x = (a + 0.5) / kSamples, y = (b + 0.5) / kSamples;
              const Eigen::Vector2d n = (1 - y) * ((1 - x) * n00 + x * n10) + y * ((1 - x) * n01 + x * n11);
              value += shade(region(n), n);
            }
          value /= kSamples * kSamples;
        }
      }
      row[i] = static_cast<float>(value);
      left_top = right_top;
      left_bottom = right_bottom;
    }
  }
  return expose(radiance, sensor, random);
}

}  // namespace oris::synth
