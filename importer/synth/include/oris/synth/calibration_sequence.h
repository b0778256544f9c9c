// The calibration sequence of a synthetic helmet (spec/formats.md, "Ground truth"): a printed board
// (calibration_board.h: a chessboard or a ChArUco board) held at many poses in front of the helmet and
// filmed by every camera at once through its lens, as a stage films one before a shot. Poses are drawn
// so that each camera sees the board all over its image at 10 to 22 cm, tilted 15 to 50 degrees: a
// chessboard whole, a ChArUco board at least 24 corners of it, hanging over the image's border so that its
// corners reach the image's corners; about a third of the poses are seen by every camera (for the cameras'
// relative poses). A camera that sees too little of the board films that too (a calibration rejects it). Space: the cameras' (rig units, `unit_per_m` of them to the
// metre). Images: 8-bit grey, the board lit by a light on the helmet, through SensorModel.
// Deterministic for a seed; render_board_image is safe from any thread.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "oris/importer/core/camera.h"
#include "oris/importer/formats/calibration_board.h"
#include "oris/synth/sensor_model.h"

namespace oris::synth {

// Board coordinates (metres, calibration_board.h) to the cameras' space: X = R (unit_per_m b) + t.
struct BoardPose {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
};

// `count` poses of `board` for `cameras` (each with intrinsics, distortion and pose). Requires at least
// one camera.
std::vector<BoardPose> calibration_board_poses(const std::vector<importer::Camera>& cameras,
                                               const importer::CalibrationBoard& board, double unit_per_m, int count,
                                               std::uint64_t seed);

// Where a ray from a camera's sensor goes: the ideal normalized position of every pixel corner (i, j),
// i in 0..width, j in 0..height (NaN where the lens does not invert). Made once per camera.
class SensorRays {
 public:
  explicit SensorRays(const importer::Camera& camera);  // requires intrinsics
  const importer::Camera& camera() const { return camera_; }
  Eigen::Vector2d at(int i, int j) const { return rays_[size_t(j) * size_t(camera_.width + 1) + size_t(i)]; }

 private:
  importer::Camera camera_;
  std::vector<Eigen::Vector2d> rays_;
};

// The image camera `rays.camera()` films of `board` at `pose`, lit from `light` (cameras' space): edge
// pixels integrated over 8 x 8 samples, the back of the board plain grey, the room behind it dim.
cv::Mat render_board_image(const SensorRays& rays, const importer::CalibrationBoard& board, double unit_per_m,
                           const BoardPose& pose, const Eigen::Vector3d& light, const SensorModel& sensor,
                           SynthRandom& random);

}  // namespace oris::synth
