// Capture: the `oris.capture` JSON (spec/formats.md): calibrated helmet cameras and, per frame, what
// was tracked: 2D marker dots, 3D bundles and traced curves.
#pragma once

#include <Eigen/Core>
#include <array>
#include <map>
#include <string>
#include <vector>

#include "oris/importer/core/camera.h"

namespace oris::importer {

// A traced polyline in one camera image, ordered by increasing s, covering `span` of `contour`.
struct CurveTrack {
  std::string camera;
  std::string contour;                   // one of kContourNames
  std::array<double, 2> span{0.0, 1.0};  // 0 <= span[0] < span[1] <= 1
  std::vector<Eigen::Vector2d> points;   // pixels, at least 2
};

struct CaptureFrame {
  int frame = 0;  // capture frame number
  // camera name -> marker name -> pixel position
  std::map<std::string, std::map<std::string, Eigen::Vector2d>> markers;
  std::map<std::string, Eigen::Vector3d> bundles;  // marker name -> rig-space position
  std::vector<CurveTrack> curves;
};

struct Capture {
  double fps = 30.0;
  int first_frame = 0;
  int frame_count = 0;
  std::vector<Camera> cameras;
  std::vector<CaptureFrame> frames;  // increasing `frame`

  // Index of the camera called `name`, or -1.
  int find_camera(const std::string& name) const {
    for (size_t i = 0; i < cameras.size(); ++i)
      if (cameras[i].name == name) return static_cast<int>(i);
    return -1;
  }
};

}  // namespace oris::importer
