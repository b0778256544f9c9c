// FramePattern: a printf pattern that names the files of a frame sequence (spec/formats.md, "Footage"),
// such as `shot/hmc_left/frame.%05d.png`: exactly one %d conversion with an optional zero-padded width
// (%d, %4d is not allowed, %04d is), "%%" for a literal percent sign, nothing else after a '%'. The
// pattern is never handed to printf. Plain value, safe from any thread.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace oris::importer {

class FramePattern {
 public:
  // nullopt when `path` holds no '%' (a video file, not a sequence). Throws InputError naming `path` and
  // the field "pattern" for a '%' that is not one %d / %0Nd (N <= 9) or "%%".
  static std::optional<FramePattern> parse(const std::string& path);

  std::string file(int frame) const;  // the file of capture frame `frame` (negative numbers get a '-')
  const std::string& pattern() const { return pattern_; }

  // The frames whose files exist in the pattern's folder, ascending (names that file() would produce).
  std::vector<int> frames_on_disk() const;

 private:
  std::string pattern_, prefix_, suffix_;  // prefix_ + number + suffix_ ("%%" already unescaped)
  int width_ = 0;                          // zero-padded digits
};

}  // namespace oris::importer
