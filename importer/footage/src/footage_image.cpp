#include "oris/importer/footage/footage_image.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "oris/importer/core/atomic_file.h"
#include "oris/importer/core/input_error.h"

namespace oris::importer {

cv::Mat decode_footage_image(std::string_view bytes, const std::string& file) {
  const ImageHeader header = read_image_header(bytes, file);
  cv::Mat image;
  try {
    const cv::Mat buffer(1, int(bytes.size()), CV_8UC1, const_cast<char*>(bytes.data()));
    image = cv::imdecode(buffer, cv::IMREAD_ANYDEPTH | (header.channels == 1 ? cv::IMREAD_GRAYSCALE : cv::IMREAD_COLOR));
  } catch (const cv::Exception& e) {
    throw InputError(file, "pixels", std::string("expected image data the decoder accepts: ") + e.what());
  }
  const int expected_depth = header.bits == 16 ? CV_16U : CV_8U;
  if (image.empty() || image.cols != header.width || image.rows != header.height || image.channels() != header.channels ||
      image.depth() != expected_depth)
    throw InputError(file, "pixels",
                     "expected " + std::to_string(header.width) + "x" + std::to_string(header.height) +
                         " pixels as the header says; the image data does not decode (damaged or truncated)");
  return image;
}

cv::Mat read_footage_image(const std::string& path) { return decode_footage_image(read_file(path), path); }

cv::Mat footage_grey8(const cv::Mat& image) {
  cv::Mat grey = image;
  if (image.channels() == 3) cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  if (grey.depth() == CV_16U) {
    cv::Mat eight;
    grey.convertTo(eight, CV_8U, 1.0 / 257.0);
    return eight;
  }
  return grey;
}

std::string encode_footage_png(const cv::Mat& image, PngPacking packing) {
  std::vector<unsigned char> bytes;
  if (packing == PngPacking::noisy)
    cv::imencode(".png", image, bytes, {cv::IMWRITE_PNG_COMPRESSION, 1, cv::IMWRITE_PNG_STRATEGY, cv::IMWRITE_PNG_STRATEGY_HUFFMAN_ONLY});
  else
    cv::imencode(".png", image, bytes, {cv::IMWRITE_PNG_COMPRESSION, 3});
  return std::string(bytes.begin(), bytes.end());
}

}  // namespace oris::importer
