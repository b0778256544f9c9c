#include "oris/importer/footage/footage_reader.h"

#include <filesystem>
#include <opencv2/videoio.hpp>
#include <system_error>

#include "oris/importer/core/atomic_file.h"
#include "oris/importer/core/input_error.h"
#include "oris/importer/footage/footage_image.h"

namespace oris::importer {

namespace fs = std::filesystem;

FootageSource parse_footage_source(const std::string& argument, const std::string& flag) {
  const size_t eq = argument.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == argument.size())
    throw InputError(flag, argument, "expected NAME=PATH (a camera name, then its frame pattern or video file)");
  return {argument.substr(0, eq), argument.substr(eq + 1)};
}

struct FootageReader::Video {
  cv::VideoCapture capture;
  int next_index = 0;  // the index of the frame the next grab() decodes
};

FootageReader::FootageReader(std::string path, Options options)
    : path_(std::move(path)), options_(options), pattern_(FramePattern::parse(path_)),
      width_(options.width), height_(options.height) {
  if (is_video()) open_video();
}

FootageReader::~FootageReader() = default;
FootageReader::FootageReader(FootageReader&&) noexcept = default;
FootageReader& FootageReader::operator=(FootageReader&&) noexcept = default;

void FootageReader::open_video() {
  std::error_code ec;
  if (!fs::is_regular_file(path_, ec))
    throw InputError(path_, "", "expected a video file (or a frame pattern with %d); it does not exist or is not a file");
  video_ = std::make_unique<Video>();
  if (!video_->capture.open(path_, cv::CAP_FFMPEG) || !video_->capture.isOpened())
    throw InputError(path_, "", "expected a video file that FFmpeg decodes; it does not open");
}

std::string FootageReader::frame_source(int number) const {
  if (pattern_) return pattern_->file(number);
  return path_ + " (frame " + std::to_string(number) + ")";
}

void FootageReader::check_size(const cv::Mat& image, int number) {
  if (width_ == 0) {
    width_ = image.cols;
    height_ = image.rows;
    return;
  }
  if (image.cols != width_ || image.rows != height_)
    throw InputError(frame_source(number), "image size",
                     "expected " + std::to_string(width_) + "x" + std::to_string(height_) + " pixels (" +
                         (options_.width ? std::string("the camera's size") : std::string("like the first frame read")) +
                         "), got " + std::to_string(image.cols) + "x" + std::to_string(image.rows));
}

std::optional<cv::Mat> FootageReader::read(int number) {
  if (pattern_) {
    const std::string file = pattern_->file(number);
    std::error_code ec;
    if (!fs::exists(file, ec)) {
      if (options_.allow_dropped) return std::nullopt;
      throw InputError(file, "frame " + std::to_string(number), "expected this frame's image; the file is missing");
    }
    cv::Mat image = read_footage_image(file);
    check_size(image, number);
    return image;
  }
  const long long index = static_cast<long long>(number) - options_.first_frame;
  if (index < 0)
    throw InputError(path_, "frame " + std::to_string(number),
                     "expected a frame at or after the video's first frame " + std::to_string(options_.first_frame));
  if (index < video_->next_index) open_video();  // backwards: decode again from the start
  while (video_->next_index < index) {
    if (!video_->capture.grab())
      throw InputError(path_, "frame " + std::to_string(number),
                       "the video ends after " + std::to_string(video_->next_index) + " frames (frames " +
                           std::to_string(options_.first_frame) + ".." +
                           std::to_string(options_.first_frame + video_->next_index - 1) + ")");
    ++video_->next_index;
  }
  cv::Mat image;
  if (!video_->capture.read(image) || image.empty())
    throw InputError(path_, "frame " + std::to_string(number),
                     "the video ends after " + std::to_string(video_->next_index) + " frames");
  ++video_->next_index;
  check_size(image, number);
  return image;
}

bool FootageReader::next(FootageFrame& frame) {
  if (pattern_) {
    if (!listed_) {
      sequence_frames_ = pattern_->frames_on_disk();
      listed_ = true;
    }
    while (next_sequence_index_ < sequence_frames_.size()) {
      const int number = sequence_frames_[next_sequence_index_++];
      if (std::optional<cv::Mat> image = read(number)) {  // nullopt: removed since listed, and drops allowed
        frame.number = number;
        frame.image = std::move(*image);
        return true;
      }
    }
    return false;
  }
  cv::Mat image;
  if (!video_->capture.read(image) || image.empty()) return false;
  frame.number = options_.first_frame + video_->next_index++;
  check_size(image, frame.number);
  frame.image = image;
  return true;
}

}  // namespace oris::importer
