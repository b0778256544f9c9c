// Reading footage (importer/footage): frame patterns, a frame sequence with a missing, damaged or
// differently sized frame, and a lossless video read forwards, backwards and past its end.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "oris/importer/core/atomic_file.h"
#include "oris/importer/core/input_error.h"
#include "oris/importer/footage/footage_image.h"
#include "oris/importer/footage/footage_reader.h"
#include "temp_dir.h"

using namespace oris::importer;

namespace {

namespace fs = std::filesystem;

cv::Mat frame_image(int number, int width = 64, int height = 48) {
  cv::Mat m(height, width, CV_8UC1);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) m.at<unsigned char>(y, x) = static_cast<unsigned char>((x * 3 + y * 5 + number * 17) % 256);
  return m;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(FramePattern, ParsesFormatsAndRefusesOtherConversions) {
  EXPECT_FALSE(FramePattern::parse("shot/hmc_left.mkv").has_value());
  const FramePattern p = *FramePattern::parse("shot/100%%/frame.%05d.png");
  EXPECT_EQ(p.file(7), "shot/100%/frame.00007.png");
  EXPECT_EQ(p.file(1234567), "shot/100%/frame.1234567.png");
  EXPECT_EQ(FramePattern::parse("f.%d.png")->file(42), "f.42.png");
  for (const char* bad : {"f.%s.png", "f.%5d.png", "f.%d.%d.png", "f.%%.png", "f.%0d.png", "f.%"})
    EXPECT_NE(error_of([&] { FramePattern::parse(bad); }).find("pattern"), std::string::npos) << bad;
}

TEST(FootageReader, SequenceFramesMissingDroppedAndDamaged) {
  const fs::path dir = oris::test::fresh_temp_dir("footage_sequence");
  const std::string pattern = (dir / "frame.%04d.png").string();
  for (int n : {1001, 1002, 1004}) write_file_atomically(FramePattern::parse(pattern)->file(n), encode_footage_png(frame_image(n)));
  write_file_atomically((dir / "frame.1005.png").string(), encode_footage_png(frame_image(5, 32, 48)));  // another size
  write_file_atomically((dir / "frame.00099.png").string(), "not this pattern's name");
  EXPECT_EQ(FramePattern::parse(pattern)->frames_on_disk(), (std::vector<int>{1001, 1002, 1004, 1005}));

  FootageReader reader(pattern, {});
  EXPECT_FALSE(reader.is_video());
  EXPECT_EQ(cv::norm(*reader.read(1002), frame_image(1002), cv::NORM_INF), 0.0);
  const std::string missing = error_of([&] { reader.read(1003); });
  EXPECT_NE(missing.find("frame.1003.png"), std::string::npos) << missing;
  EXPECT_NE(missing.find("missing"), std::string::npos) << missing;
  const std::string size = error_of([&] { reader.read(1005); });
  EXPECT_NE(size.find("frame.1005.png"), std::string::npos) << size;
  EXPECT_NE(size.find("64x48"), std::string::npos) << size;

  FootageReader dropping(pattern, {1, true, 64, 48});
  EXPECT_FALSE(dropping.read(1003).has_value());

  const std::string png = encode_footage_png(frame_image(1006));
  write_file_atomically((dir / "frame.1006.png").string(), png.substr(0, png.size() / 2));
  const std::string truncated = error_of([&] { dropping.read(1006); });
  EXPECT_NE(truncated.find("frame.1006.png"), std::string::npos) << truncated;
}

TEST(FootageReader, LosslessVideoIsFrameAccurateForwardsAndBackwards) {
  const fs::path dir = oris::test::fresh_temp_dir("footage_video");
  const std::string path = (dir / "hmc.avi").string();
  {
    cv::VideoWriter writer(path, cv::CAP_FFMPEG, cv::VideoWriter::fourcc('F', 'F', 'V', '1'), 30.0, cv::Size(64, 48), true);
    ASSERT_TRUE(writer.isOpened()) << "OpenCV's FFmpeg writer cannot write FFV1";
    for (int k = 0; k < 12; ++k) {
      cv::Mat bgr;
      cv::cvtColor(frame_image(k), bgr, cv::COLOR_GRAY2BGR);
      writer.write(bgr);
    }
  }
  FootageReader reader(path, {1001, false, 0, 0});
  EXPECT_TRUE(reader.is_video());
  for (int k : {0, 1, 5, 11, 3, 0}) {  // forwards, skipping, then backwards (reopens)
    const cv::Mat image = *reader.read(1001 + k);
    EXPECT_EQ(cv::norm(footage_grey8(image), frame_image(k), cv::NORM_INF), 0.0) << "frame " << k;
  }
  const std::string past = error_of([&] { reader.read(1013); });
  EXPECT_NE(past.find("hmc.avi"), std::string::npos) << past;
  EXPECT_NE(past.find("ends after 12 frames"), std::string::npos) << past;
  FootageReader all(path, {1001, false, 0, 0});
  FootageFrame frame;
  int count = 0;
  while (all.next(frame)) EXPECT_EQ(frame.number, 1001 + count++);
  EXPECT_EQ(count, 12);
  EXPECT_NE(error_of([&] { FootageReader(path + ".missing", {}); }).find("does not exist"), std::string::npos);
}

}  // namespace
