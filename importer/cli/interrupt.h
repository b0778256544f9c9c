// Ctrl-C (SIGINT) and SIGTERM during long work (spec/cli.md: an interrupted run leaves no partial
// output). While an InterruptWatch lives, the first signal only sets a flag that the work polls
// between frames; it then throws Interrupted, the stack unwinds (every AtomicFile removes its
// temporary file) and `oris` exits 130. A second signal kills the process at once (the default
// action is restored by the first).
#pragma once

#include <stdexcept>
#include <string>

namespace oris::cli {

// Thrown by throw_if_interrupted; main() prints it and exits 130.
class Interrupted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class InterruptWatch {
 public:
  InterruptWatch();   // installs the SIGINT and SIGTERM handlers
  ~InterruptWatch();  // restores the previous handlers
  InterruptWatch(const InterruptWatch&) = delete;
  InterruptWatch& operator=(const InterruptWatch&) = delete;
};

// The signal number received since the watch began, or 0.
int interrupt_signal();

// Throws Interrupted("<command>: interrupted by SIGINT; <progress>; nothing was written") when a
// signal has arrived.
void throw_if_interrupted(const std::string& command, const std::string& progress);

}  // namespace oris::cli
