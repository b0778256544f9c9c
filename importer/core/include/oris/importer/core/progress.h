// Progress: the progress bar of long `oris` work (spec/cli.md): a redrawn bar on a terminal, a plain
// line every 10% when stderr is not a terminal, nothing when quiet.
#pragma once

#include <chrono>
#include <string>

namespace oris::importer {

class Progress {
 public:
  Progress(std::string label, long total, bool quiet = false);
  ~Progress();  // finishes the line
  void advance(long steps = 1);  // thread-compatible, not thread-safe: call from one thread
  void finish();

 private:
  void draw();
  std::string label_;
  long total_, done_ = 0;
  bool quiet_, tty_, finished_ = false;
  int last_decile_ = -1;
  std::chrono::steady_clock::time_point start_, last_draw_;
};

}  // namespace oris::importer
