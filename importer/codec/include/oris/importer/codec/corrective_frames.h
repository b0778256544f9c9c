// CorrectiveFrames: a shot's per-frame corrective deltas as the encoder reads them (corrective_encoder.h),
// a few frames at a time, so a long shot need not be held in memory: frame_count x C x 3 floats, metres,
// frame-major. Two sources: a vector in memory, and CorrectiveSpillFile, which `oris solve` appends each
// solved frame to (a temporary file beside the output, removed when it goes away: on success, on failure
// and on an interrupt that unwinds).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "oris/importer/core/atomic_file.h"

namespace oris::importer {

class CorrectiveFrames {
 public:
  virtual ~CorrectiveFrames() = default;
  virtual int frame_count() const = 0;
  virtual size_t floats_per_frame() const = 0;  // 3C
  // Copies frames [first, first + count) into `out` (count x 3C floats). Safe from several threads at once.
  virtual void read(int first, int count, float* out) const = 0;
};

// A view of frame_count x floats_per_frame floats in memory (`deltas` must outlive it).
class InMemoryCorrectiveFrames : public CorrectiveFrames {
 public:
  InMemoryCorrectiveFrames(const std::vector<float>& deltas, int frame_count, size_t floats_per_frame)
      : deltas_(deltas), frame_count_(frame_count), floats_(floats_per_frame) {}
  int frame_count() const override { return frame_count_; }
  size_t floats_per_frame() const override { return floats_; }
  void read(int first, int count, float* out) const override;

 private:
  const std::vector<float>& deltas_;
  int frame_count_;
  size_t floats_;
};

// Frames appended to a temporary file (raw native float32), read back with pread. The file is
// `near_path` plus a unique suffix (as AtomicFile names its temporary) and is removed by the destructor.
class CorrectiveSpillFile : public CorrectiveFrames {
 public:
  CorrectiveSpillFile(const std::string& near_path, size_t floats_per_frame);
  ~CorrectiveSpillFile() override;
  CorrectiveSpillFile(const CorrectiveSpillFile&) = delete;
  CorrectiveSpillFile& operator=(const CorrectiveSpillFile&) = delete;

  // One frame of floats_per_frame floats. Throws InputError naming the file when it cannot be written.
  void append(const float* frame);
  // Writes what append buffered; read() needs it (it throws std::logic_error otherwise).
  void flush();

  int frame_count() const override { return frame_count_; }
  size_t floats_per_frame() const override { return floats_; }
  void read(int first, int count, float* out) const override;
  const std::string& path() const { return file_.temp_path(); }

 private:
  AtomicFile file_;  // never committed: only its temporary name and its removal are used
  int fd_ = -1;
  size_t floats_;
  int frame_count_ = 0;
  std::vector<float> buffer_;  // appended frames not yet written
};

}  // namespace oris::importer
