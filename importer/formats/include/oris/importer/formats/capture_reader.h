// CaptureReader: an `oris.capture` (spec/formats.md) read frame by frame, for shots too long to hold as
// one JSON document (docs/solve.md, "Outputs": long shots). Opening it reads and checks the header (every
// member but "frames", wherever it stands in the file; "frames" is skipped over); next() then parses and
// checks one element of "frames" at a time. The checks are read_capture's (capture_io.h), with the same
// InputError paths (frames[12].curves[3].points[7]); only a JSON syntax error inside a frame is found when
// next() reaches it, and names that frame. One reader per thread.
#pragma once

#include <cstdio>
#include <memory>
#include <string>

#include "oris/importer/formats/capture.h"

namespace oris::importer {

class CaptureReader {
 public:
  explicit CaptureReader(const std::string& path);
  ~CaptureReader();
  CaptureReader(const CaptureReader&) = delete;
  CaptureReader& operator=(const CaptureReader&) = delete;

  // fps, first_frame, frame_count and cameras; `frames` is empty.
  const Capture& header() const { return header_; }
  // The next element of "frames" (checked against the header and the frame before it); false after the last.
  bool next(CaptureFrame& frame);
  // Elements returned so far (the index of the next one).
  size_t frames_read() const { return index_; }
  // Back to the first frame (the header is not read again).
  void rewind();

 private:
  class Bytes;
  std::string path_;
  Capture header_;
  long frames_offset_ = -1;  // byte offset of the "frames" array's '['; -1: none
  std::unique_ptr<Bytes> frames_;  // positioned in "frames" once next() ran
  bool done_ = false;
  size_t index_ = 0;
  CaptureFrame previous_;  // the last frame returned: its number only
};

// The whole capture through CaptureReader (the same Capture as read_capture for a valid file).
Capture read_capture_streamed(const std::string& path);

}  // namespace oris::importer
