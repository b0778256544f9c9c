// FootageVideoWriter: one camera's footage as a lossless video (FFV1 through OpenCV's FFmpeg backend), the
// `oris synth --footage --video` output that FootageReader reads back frame-accurately. The container
// follows the path's extension (.mkv or .avi). Written beside the destination and handed to the open
// CommitGroup (or renamed into place) by commit(), so a failed run leaves nothing. Frames are 8-bit grey or
// BGR (as opened) of one size, decoded back exactly (as BGR). Not thread-safe. Errors: InputError naming the path.
#pragma once

#include <memory>
#include <string>

#include <opencv2/core.hpp>

namespace oris::importer {

class FootageVideoWriter {
 public:
  // Throws InputError naming `path` when its extension is neither .mkv nor .avi or FFmpeg cannot open it.
  FootageVideoWriter(const std::string& path, double fps, int width, int height, bool colour);
  ~FootageVideoWriter();  // without commit(): removes what was written
  FootageVideoWriter(const FootageVideoWriter&) = delete;
  FootageVideoWriter& operator=(const FootageVideoWriter&) = delete;

  // Appends one frame (CV_8UC3 if colour, else CV_8UC1; width x height). Throws InputError naming the path and the frame.
  void write(const cv::Mat& image);
  int frames() const;
  void commit();

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace oris::importer
