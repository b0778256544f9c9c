#include "oris/importer/codec/corrective_frames.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "oris/importer/core/input_error.h"

namespace oris::importer {

namespace {
constexpr size_t kSpillBufferFloats = size_t(1) << 20;  // 4 MiB written at a time
}  // namespace

void InMemoryCorrectiveFrames::read(int first, int count, float* out) const {
  if (first < 0 || count < 0 || first + count > frame_count_)
    throw std::out_of_range("InMemoryCorrectiveFrames::read: frames outside the shot");
  std::copy_n(deltas_.data() + size_t(first) * floats_, size_t(count) * floats_, out);
}

CorrectiveSpillFile::CorrectiveSpillFile(const std::string& near_path, size_t floats_per_frame)
    : file_(near_path), floats_(floats_per_frame) {
  fd_ = ::open(file_.temp_path().c_str(), O_RDWR | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
  if (fd_ < 0)
    throw InputError(file_.temp_path(), "", std::string("could not be created (the correctives' temporary file): ") +
                                                std::strerror(errno));
  buffer_.reserve(std::max(kSpillBufferFloats, floats_));
}

CorrectiveSpillFile::~CorrectiveSpillFile() {
  if (fd_ >= 0) ::close(fd_);
}  // then file_ removes the temporary file

void CorrectiveSpillFile::append(const float* frame) {
  if (buffer_.size() + floats_ > buffer_.capacity()) flush();
  buffer_.insert(buffer_.end(), frame, frame + floats_);
  ++frame_count_;
}

void CorrectiveSpillFile::flush() {
  const char* bytes = reinterpret_cast<const char*>(buffer_.data());
  size_t left = buffer_.size() * sizeof(float);
  while (left > 0) {
    const ssize_t written = ::write(fd_, bytes, left);
    if (written < 0 && errno == EINTR) continue;
    if (written <= 0)
      throw InputError(file_.temp_path(), "", std::string("could not be written (disk full?): ") + std::strerror(errno));
    bytes += written;
    left -= size_t(written);
  }
  buffer_.clear();
}

void CorrectiveSpillFile::read(int first, int count, float* out) const {
  if (!buffer_.empty()) throw std::logic_error("CorrectiveSpillFile::read: flush() after the last append");
  if (first < 0 || count < 0 || first + count > frame_count_)
    throw std::out_of_range("CorrectiveSpillFile::read: frames outside the shot");
  char* bytes = reinterpret_cast<char*>(out);
  size_t left = size_t(count) * floats_ * sizeof(float);
  off_t at = off_t(size_t(first) * floats_ * sizeof(float));
  while (left > 0) {
    const ssize_t got = ::pread(fd_, bytes, left, at);
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0)
      throw InputError(file_.temp_path(), "", std::string("could not be read back: ") +
                                                  (got == 0 ? "it is shorter than written" : std::strerror(errno)));
    bytes += got;
    left -= size_t(got);
    at += got;
  }
}

}  // namespace oris::importer
