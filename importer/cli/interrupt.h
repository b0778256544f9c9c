// Ctrl-C (SIGINT) and SIGTERM (spec/cli.md: an interrupted run leaves no partial output).
// install_interrupt_handlers() (main, once) makes either signal remove every temporary output file
// (temp_file_registry.h) and _exit(128 + signal): 130 for SIGINT, 143 for SIGTERM. Long work opens an
// InterruptWatch instead: while one lives the first signal only sets a flag that the work polls
// (throw_if_interrupted, between frames); Interrupted then unwinds the stack, every AtomicFile removes
// its temporary file and `oris` exits 128 + signal. A second signal does not wait: it cleans up and
// exits at once. The handler is async-signal-safe.
#pragma once

#include <stdexcept>
#include <string>

namespace oris::cli {

// Thrown by throw_if_interrupted; main() prints it and exits exit_code().
class Interrupted : public std::runtime_error {
 public:
  Interrupted(const std::string& message, int signal_number)
      : std::runtime_error(message), signal_number_(signal_number) {}
  int signal_number() const { return signal_number_; }
  int exit_code() const { return 128 + signal_number_; }

 private:
  int signal_number_;
};

// SIGINT and SIGTERM: clean up and exit now, unless an InterruptWatch is open (then the first one is
// polled). A signal this process was started ignoring stays ignored. Call once, from main.
void install_interrupt_handlers();

class InterruptWatch {
 public:
  InterruptWatch();   // the first signal from now on is polled, not fatal
  ~InterruptWatch();  // back to cleaning up and exiting at once
  InterruptWatch(const InterruptWatch&) = delete;
  InterruptWatch& operator=(const InterruptWatch&) = delete;
};

// The signal number received since the watch began, or 0.
int interrupt_signal();

// Throws Interrupted("<command>: interrupted by SIGINT; <progress>; nothing was written") when a
// signal has arrived.
void throw_if_interrupted(const std::string& command, const std::string& progress);

}  // namespace oris::cli
