#include "oris/importer/core/progress.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace oris::importer {

Progress::Progress(std::string label, long total, bool quiet)
    : label_(std::move(label)), total_(std::max(1L, total)), quiet_(quiet), tty_(::isatty(2) != 0),
      start_(std::chrono::steady_clock::now()), last_draw_(start_) {}

Progress::~Progress() { finish(); }

void Progress::advance(long steps) {
  done_ = std::min(total_, done_ + steps);
  draw();
}

void Progress::draw() {
  if (quiet_ || finished_) return;
  const double fraction = static_cast<double>(done_) / static_cast<double>(total_);
  const auto now = std::chrono::steady_clock::now();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  if (tty_) {
    if (done_ < total_ && now - last_draw_ < std::chrono::milliseconds(100)) return;
    last_draw_ = now;
    const int width = 30, filled = static_cast<int>(fraction * width);
    std::string bar(static_cast<size_t>(filled), '#');
    bar.resize(width, '.');
    std::fprintf(stderr, "\r%s [%s] %ld/%ld %.1fs", label_.c_str(), bar.c_str(), done_, total_, elapsed);
    std::fflush(stderr);
    return;
  }
  const int decile = static_cast<int>(fraction * 10.0);
  if (decile == last_decile_) return;
  last_decile_ = decile;
  std::fprintf(stderr, "%s: %ld/%ld (%d%%) %.1fs\n", label_.c_str(), done_, total_, decile * 10, elapsed);
}

void Progress::finish() {
  if (finished_) return;
  if (!quiet_ && tty_ && done_ > 0) std::fprintf(stderr, "\n");
  finished_ = true;
}

}  // namespace oris::importer
