// Calibrating a helmet from its calibration sequence (OpenCV): each camera's intrinsics and
// Brown-Conrady distortion from every image where it finds the board (board_corners.h: a chessboard
// whole, a ChArUco board's corners its markers name; calibrateCamera, then again without the images whose
// reprojection RMS is over max(2 x the median, 0.1 px)), then every other camera's pose relative to the
// first from the images both see at once, on the corners both find (stereoCalibrate, intrinsics fixed).
// The result is a helmet cameras file (spec/formats.md): space "helmet", the first camera's frame,
// millimetres (unit_m 0.001). Pixels in oris's convention. docs/calibration.md has the math and the
// measured accuracy.
//
// Errors: InputError naming the camera's footage and the board file: fewer than kMinCalibrationViews
// images where the board is found (a board file that disagrees with the images finds none), fewer than
// kMinSharedViews images a camera shares with the first (a ChArUco board's with at least
// kMinCharucoCorners corners in common). Not thread-safe per call; calls are independent.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "oris/importer/calibrate/board_corners.h"
#include "oris/importer/core/camera.h"
#include "oris/importer/formats/calibration_board.h"
#include "oris/importer/formats/capture_io.h"

namespace oris::importer {

inline constexpr int kMinCalibrationViews = 10;
inline constexpr int kMinSharedViews = 5;

// One image of one camera and what was found in it.
struct BoardImage {
  int frame = 0;              // the sequence's frame number (the same number is the same instant on every camera)
  std::string file;           // for messages and the report
  std::optional<BoardCorners> corners;  // board_corners.h; nullopt: not found
};

struct CameraBoardImages {
  std::string camera;  // name
  std::string footage;  // the pattern or video, for messages
  int width = 0, height = 0;
  std::vector<BoardImage> images;
};

enum class BoardImageUse { kUsed, kNotFound, kRejected };

struct CalibratedImage {
  int frame = 0;
  std::string file;
  BoardImageUse use = BoardImageUse::kNotFound;
  double rms_px = 0;  // reprojection RMS over its corners (found images)
  std::vector<Eigen::Vector2d> reprojected;  // found images: its corners (BoardImage's order) through the calibrated lens
};

struct CalibratedCamera {
  Camera camera;       // intrinsics, distortion, pose (helmet space, mm), projection
  double rms_px = 0;   // reprojection RMS over every corner of the used images
  std::vector<CalibratedImage> images;
  int shared_views = 0;        // with the first camera (0 for the first)
  double stereo_rms_px = 0;    // stereoCalibrate's RMS against the first camera
};

struct HelmetCalibration {
  std::vector<CalibratedCamera> cameras;
  CamerasFile cameras_file() const;  // space "helmet", unit_m 0.001
};

HelmetCalibration calibrate_helmet(const std::vector<CameraBoardImages>& cameras, const CalibrationBoard& board,
                                   const std::string& board_file);

}  // namespace oris::importer
