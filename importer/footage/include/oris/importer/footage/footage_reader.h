// FootageReader: one camera's footage (spec/formats.md, "Footage"), a frame sequence named by a printf
// pattern (frame_pattern.h; PNG 8/16-bit grey or RGB, or JPEG) or a video file FFmpeg decodes (through
// OpenCV's videoio), read one frame at a time: a sequence reads one file per call, a video decodes
// forward from where it is (frame-accurate: frames are counted from the first, never sought by time)
// and reopens only to go back. Never more than one frame in memory.
//
// Errors are InputError naming the file and the frame: a missing frame file (unless dropped frames are
// allowed, when read() returns nullopt), a damaged or truncated image, a frame of another size than the
// first (or than Options::width x height), a video that cannot be opened or ends before the frame.
// Not thread-safe: one reader per thread.
#pragma once

#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "oris/importer/footage/frame_pattern.h"

namespace oris::importer {

// `NAME=PATH` as the command line names a camera's footage.
struct FootageSource {
  std::string camera;
  std::string path;  // a printf pattern or a video file
};

// Splits `argument` at its first '='; throws InputError(flag, ...) when the name or the path is empty.
FootageSource parse_footage_source(const std::string& argument, const std::string& flag);

struct FootageFrame {
  int number = 0;  // capture frame number
  cv::Mat image;   // footage_image.h: 8/16-bit, 1 or 3 channels (a video: 8-bit BGR)
};

class FootageReader {
 public:
  struct Options {
    int first_frame = 1;         // a video's first frame is this capture frame
    bool allow_dropped = false;  // a sequence's missing file is a dropped frame, not an error
    int width = 0, height = 0;   // the size every frame must have (0: the first frame's)
  };

  // Opens `path` (a sequence: nothing is read yet; a video: opened, or InputError naming it).
  FootageReader(std::string path, Options options);
  ~FootageReader();
  FootageReader(FootageReader&&) noexcept;
  FootageReader& operator=(FootageReader&&) noexcept;

  bool is_video() const { return !pattern_.has_value(); }
  const std::string& path() const { return path_; }
  // Where frame `number` comes from, for messages: the sequence's file, or "VIDEO (frame N)".
  std::string frame_source(int number) const;

  // Capture frame `number`; nullopt for a missing sequence file when allow_dropped. Throws InputError.
  std::optional<cv::Mat> read(int number);

  // Every frame there is, in order: a sequence's files on disk (frames_on_disk), a video's frames until it
  // ends. false at the end.
  bool next(FootageFrame& frame);

  int width() const { return width_; }  // 0 until a frame was read (and Options::width is 0)
  int height() const { return height_; }

 private:
  void check_size(const cv::Mat& image, int number);
  void open_video();

  std::string path_;
  Options options_;
  std::optional<FramePattern> pattern_;
  std::vector<int> sequence_frames_;  // for next(), listed on its first call
  size_t next_sequence_index_ = 0;
  bool listed_ = false;
  struct Video;
  std::unique_ptr<Video> video_;  // cv::VideoCapture and the index of the next frame it decodes
  int width_ = 0, height_ = 0;
};

}  // namespace oris::importer
