// FootageBackdrop: one helmet camera's footage behind the viewer's Solver QA view (`--footage NAME=PATTERN`,
// the paper's Figure 4a): capture frame N of the camera's frame sequence or video (importer/footage), undistorted
// through the capture camera's lens into its ideal pinhole, where the capture's pixels live, as 8-bit RGB of
// the camera's size. A camera without a lens in the capture is taken as a pinhole (the footage shown as it is).
// One frame is read at a time and the last one kept. Not thread-safe. Errors: InputError naming the file and
// frame (a damaged frame, another size), or the camera.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "capture_qa_view.h"
#include "oris/importer/core/camera.h"
#include "oris/importer/footage/footage_reader.h"

namespace oris::viewer {

class FootageBackdrop {
 public:
  // `source`: a frame pattern or a video (a video's first frame is capture frame `first_frame`).
  FootageBackdrop(const importer::Camera& camera, const std::string& source, int first_frame);

  const importer::Camera& camera() const { return camera_; }
  const std::string& source() const { return reader_.path(); }

  // Capture frame `number`, undistorted; nullopt where a sequence has no such file (a dropped frame). The
  // backdrop points into this object: valid until the next call. Throws InputError (FootageReader's: a
  // damaged frame, another size, a video that ends before the frame).
  std::optional<QaBackdrop> frame(int number);

 private:
  importer::Camera camera_;
  importer::FootageReader reader_;
  cv::Mat map_fixed_, map_fraction_;  // ideal pixel -> sensor pixel (cv::remap's fixed-point map)
  int cached_number_ = 0;
  bool cached_ = false, cached_present_ = false;
  cv::Mat rgb_;
};

}  // namespace oris::viewer
