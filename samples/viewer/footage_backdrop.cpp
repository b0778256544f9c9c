#include "footage_backdrop.h"

#include <opencv2/imgproc.hpp>

#include "oris/importer/core/lens.h"

using namespace oris::importer;

namespace oris::viewer {

FootageBackdrop::FootageBackdrop(const Camera& camera, const std::string& source, int first_frame)
    : camera_(camera), reader_(source, FootageReader::Options{first_frame, true, camera.width, camera.height}) {
  // Every ideal pixel centre of the capture camera, where its lens puts it on the sensor.
  cv::Mat map(camera.height, camera.width, CV_32FC2);
  for (int j = 0; j < camera.height; ++j) {
    cv::Vec2f* row = map.ptr<cv::Vec2f>(j);
    for (int i = 0; i < camera.width; ++i) {
      Eigen::Vector2d sensor(i + 0.5, j + 0.5);
      if (camera.intrinsics) sensor = distort_pixel(camera.lens(), sensor);
      row[i] = cv::Vec2f(float(sensor.x() - 0.5), float(sensor.y() - 0.5));
    }
  }
  cv::convertMaps(map, cv::noArray(), map_fixed_, map_fraction_, CV_16SC2);
}

std::optional<QaBackdrop> FootageBackdrop::frame(int number) {
  if (!cached_ || cached_number_ != number) {
    cached_ = false;
    const std::optional<cv::Mat> image = reader_.read(number);
    cached_present_ = image.has_value();
    if (image) {
      cv::Mat eight = *image;
      if (image->depth() == CV_16U) image->convertTo(eight, CV_8U, 1.0 / 257.0);
      cv::Mat undistorted;
      cv::remap(eight, undistorted, map_fixed_, map_fraction_, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar::all(0));
      cv::cvtColor(undistorted, rgb_, undistorted.channels() == 1 ? cv::COLOR_GRAY2RGB : cv::COLOR_BGR2RGB);
    }
    cached_number_ = number;
    cached_ = true;
  }
  if (!cached_present_) return std::nullopt;
  return QaBackdrop{rgb_.cols, rgb_.rows, rgb_.ptr<std::uint8_t>(0)};
}

}  // namespace oris::viewer
