// Footage images (importer/footage): the container walk of read_image_header on good and damaged PNG and
// JPEG bytes, and decode_footage_image keeping bit depth and channels.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "oris/importer/core/input_error.h"
#include "oris/importer/footage/footage_image.h"

using namespace oris::importer;

namespace {

cv::Mat gradient(int type) {
  cv::Mat m(37, 53, type);
  for (int y = 0; y < m.rows; ++y)
    for (int x = 0; x < m.cols; ++x)
      for (int c = 0; c < m.channels(); ++c) {
        const int v = (x * 7 + y * 13 + c * 50) % 256;
        if (m.depth() == CV_16U) m.ptr<unsigned short>(y)[x * m.channels() + c] = static_cast<unsigned short>(v * 257 + c);
        else m.ptr<unsigned char>(y)[x * m.channels() + c] = static_cast<unsigned char>(v);
      }
  return m;
}

std::string jpeg(const cv::Mat& m) {
  std::vector<unsigned char> bytes;
  cv::imencode(".jpg", m, bytes, {cv::IMWRITE_JPEG_QUALITY, 95});
  return std::string(bytes.begin(), bytes.end());
}

std::string expect_error(const std::string& bytes) {
  try {
    decode_footage_image(bytes, "shot/frame.00007.png");
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "shot/frame.00007.png");
    return e.what();
  }
  ADD_FAILURE() << "no error";
  return "";
}

TEST(FootageImage, PngKeepsDepthAndChannelsExactly) {
  for (int type : {CV_8UC1, CV_8UC3, CV_16UC1, CV_16UC3}) {
    const cv::Mat image = gradient(type);
    const std::string png = encode_footage_png(image);
    const ImageHeader h = read_image_header(png, "f.png");
    EXPECT_EQ(h.container, ImageContainer::kPng);
    EXPECT_EQ(h.width, 53);
    EXPECT_EQ(h.height, 37);
    EXPECT_EQ(h.channels, image.channels());
    EXPECT_EQ(h.bits, image.depth() == CV_16U ? 16 : 8);
    const cv::Mat back = decode_footage_image(png, "f.png");
    ASSERT_EQ(back.type(), type);
    EXPECT_EQ(cv::norm(back, image, cv::NORM_INF), 0.0) << "type " << type;
  }
}

TEST(FootageImage, JpegHeaderAndDecode) {
  for (int type : {CV_8UC1, CV_8UC3}) {
    const std::string bytes = jpeg(gradient(type));
    const ImageHeader h = read_image_header(bytes, "f.jpg");
    EXPECT_EQ(h.container, ImageContainer::kJpeg);
    EXPECT_EQ(h.width, 53);
    EXPECT_EQ(h.height, 37);
    EXPECT_EQ(h.channels, CV_MAT_CN(type));
    EXPECT_EQ(decode_footage_image(bytes, "f.jpg").type(), type);
  }
}

TEST(FootageImage, TruncatedFilesAreNamedErrors) {
  const std::string png = encode_footage_png(gradient(CV_8UC1));
  for (size_t keep : {size_t(0), size_t(5), size_t(8), size_t(20), png.size() / 2, png.size() - 1}) {
    const std::string message = expect_error(png.substr(0, keep));
    EXPECT_FALSE(message.empty()) << keep;
  }
  EXPECT_NE(expect_error(png.substr(0, png.size() - 12)).find("truncated"), std::string::npos);  // IEND cut off
  const std::string jpg = jpeg(gradient(CV_8UC3));
  EXPECT_NE(expect_error(jpg.substr(0, jpg.size() - 2)).find("EOI"), std::string::npos);
  EXPECT_NE(expect_error(jpg.substr(0, jpg.size() / 2)).find("truncated"), std::string::npos);
}

TEST(FootageImage, DamagedAndUnsupportedPngsAreRejected) {
  std::string png = encode_footage_png(gradient(CV_8UC1));
  std::string flipped = png;
  flipped[png.size() / 2] = static_cast<char>(flipped[png.size() / 2] ^ 0x40);
  EXPECT_NE(expect_error(flipped).find("CRC"), std::string::npos);
  std::string palette = png;
  palette[8 + 8 + 9] = 3;  // IHDR colour type: palette (CRC left stale, so the CRC is what fails first)
  EXPECT_FALSE(expect_error(palette).empty());
  EXPECT_NE(expect_error("GIF89a....").find("PNG or JPEG"), std::string::npos);
  EXPECT_NE(expect_error("").find("empty"), std::string::npos);
}

}  // namespace
