#include "oris/importer/footage/frame_pattern.h"

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <filesystem>

#include "oris/importer/core/input_error.h"

namespace oris::importer {

namespace fs = std::filesystem;

std::optional<FramePattern> FramePattern::parse(const std::string& path) {
  if (path.find('%') == std::string::npos) return std::nullopt;
  FramePattern p;
  p.pattern_ = path;
  bool seen = false;
  for (size_t i = 0; i < path.size(); ++i) {
    if (path[i] != '%') {
      (seen ? p.suffix_ : p.prefix_) += path[i];
      continue;
    }
    if (i + 1 < path.size() && path[i + 1] == '%') {
      (seen ? p.suffix_ : p.prefix_) += '%';
      ++i;
      continue;
    }
    size_t j = i + 1;
    int width = 0;
    if (j < path.size() && path[j] == '0') {
      ++j;
      if (j >= path.size() || path[j] < '1' || path[j] > '9')
        throw InputError(path, "pattern", "expected %d or %0Nd (N from 1 to 9) after '%0'");
      width = path[j++] - '0';
    }
    if (j >= path.size() || path[j] != 'd' || seen)
      throw InputError(path, "pattern",
                       seen ? "expected one frame-number conversion (%d or %0Nd), got a second '%' (write %% for a percent sign)"
                            : "expected a frame-number conversion %d or %0Nd at the '%' (write %% for a percent sign)");
    p.width_ = width;
    seen = true;
    i = j;
  }
  if (!seen) throw InputError(path, "pattern", "expected a frame-number conversion (%d or %0Nd), got only %%");
  return p;
}

std::string FramePattern::file(int frame) const {
  std::string digits = std::to_string(frame < 0 ? -static_cast<long long>(frame) : frame);
  if (static_cast<int>(digits.size()) < width_) digits.insert(0, size_t(width_) - digits.size(), '0');
  return prefix_ + (frame < 0 ? "-" : "") + digits + suffix_;
}

std::vector<int> FramePattern::frames_on_disk() const {
  const fs::path prefix_path(prefix_);
  fs::path folder = prefix_path.parent_path();
  const std::string name_prefix = prefix_.substr(folder.string().size() + (folder.empty() ? 0 : 1));
  if (folder.empty()) folder = ".";
  if (suffix_.find('/') != std::string::npos) return {};  // a number inside a folder name: not scanned
  std::vector<int> frames;
  std::error_code ec;
  for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.size() <= name_prefix.size() + suffix_.size() || name.compare(0, name_prefix.size(), name_prefix) != 0 ||
        name.compare(name.size() - suffix_.size(), suffix_.size(), suffix_) != 0)
      continue;
    const std::string middle = name.substr(name_prefix.size(), name.size() - name_prefix.size() - suffix_.size());
    if (middle.size() > 10 || middle.find_first_not_of("-0123456789") != std::string::npos) continue;
    errno = 0;
    char* end_ptr = nullptr;
    const long value = std::strtol(middle.c_str(), &end_ptr, 10);
    if (errno != 0 || *end_ptr != '\0' || value < -2147483647L || value > 2147483647L) continue;
    if (fs::path(file(int(value))).filename().string() != name) continue;  // 7 for %05d, or 00007 for %d
    frames.push_back(int(value));
  }
  std::sort(frames.begin(), frames.end());
  return frames;
}

}  // namespace oris::importer
