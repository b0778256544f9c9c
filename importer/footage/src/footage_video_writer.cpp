#include "oris/importer/footage/footage_video_writer.h"

#include <cstdio>
#include <filesystem>
#include <opencv2/videoio.hpp>

#include "oris/importer/core/atomic_file.h"
#include "oris/importer/core/input_error.h"
#include "oris/importer/core/temp_file_registry.h"

namespace oris::importer {

namespace fs = std::filesystem;

struct FootageVideoWriter::State {
  std::string path, writing;  // the destination; what FFmpeg writes (the extension it muxes by)
  int writing_slot = -1;
  std::unique_ptr<AtomicFile> file;
  cv::VideoWriter writer;
  int width = 0, height = 0, frames = 0;
  bool colour = false;
  bool committed = false;
};

FootageVideoWriter::FootageVideoWriter(const std::string& path, double fps, int width, int height, bool colour)
    : state_(std::make_unique<State>()) {
  State& s = *state_;
  s.colour = colour;
  s.path = path;
  s.width = width;
  s.height = height;
  const std::string ext = fs::path(path).extension().string();
  if (ext != ".mkv" && ext != ".avi")
    throw InputError(path, "extension", "expected a .mkv or .avi video (FFV1, lossless), got \"" + ext + "\"");
  s.file = std::make_unique<AtomicFile>(path);
  s.writing = s.file->temp_path() + ext;
  s.writing_slot = register_temp_file(s.writing);
  s.writer.open(s.writing, cv::CAP_FFMPEG, cv::VideoWriter::fourcc('F', 'F', 'V', '1'), fps, cv::Size(width, height), colour);
  if (!s.writer.isOpened())
    throw InputError(path, "video", "OpenCV's FFmpeg backend cannot write an FFV1 video here (is libopencv-videoio built with FFmpeg?)");
}

FootageVideoWriter::~FootageVideoWriter() {
  State& s = *state_;
  if (s.writer.isOpened()) s.writer.release();
  if (!s.committed) std::remove(s.writing.c_str());
  if (s.writing_slot >= 0) unregister_temp_file(s.writing_slot);
}

void FootageVideoWriter::write(const cv::Mat& image) {
  State& s = *state_;
  if (image.cols != s.width || image.rows != s.height || image.type() != (s.colour ? CV_8UC3 : CV_8UC1))
    throw InputError(s.path, "frame " + std::to_string(s.frames),
                     std::string("expected an 8-bit ") + (s.colour ? "BGR" : "grey") + " image of " + std::to_string(s.width) + "x" +
                         std::to_string(s.height));
  s.writer.write(image);
  ++s.frames;
}

int FootageVideoWriter::frames() const { return state_->frames; }

void FootageVideoWriter::commit() {
  State& s = *state_;
  s.writer.release();
  std::error_code error;
  fs::rename(s.writing, s.file->temp_path(), error);
  if (error) throw InputError(s.path, "video", "cannot move the written video into place: " + error.message());
  s.committed = true;
  s.file->commit();
}

}  // namespace oris::importer
