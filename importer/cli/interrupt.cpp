#include "interrupt.h"

#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstring>

#include "oris/importer/core/temp_file_registry.h"

using namespace oris::importer;

namespace oris::cli {

namespace {

volatile std::sig_atomic_t g_signal = 0;  // the first signal while a watch is open
std::atomic<int> g_watches{0};

const char* signal_name(int s) {
  return s == SIGINT ? "SIGINT" : s == SIGTERM ? "SIGTERM" : "a signal";
}

void write_stderr(const char* text) {
  const ssize_t ignored = ::write(2, text, std::strlen(text));
  (void)ignored;
}

extern "C" void on_interrupt(int signal_number) {
  if (g_watches.load() > 0 && g_signal == 0) {
    g_signal = signal_number;  // the work stops at its next poll and unwinds
    return;
  }
  oris::importer::remove_registered_temp_files();
  write_stderr("\noris: interrupted by ");
  write_stderr(signal_name(signal_number));
  write_stderr(g_signal != 0 ? " again; stopped at once, temporary files removed, nothing was written\n"
                             : "; temporary files removed, nothing was written\n");
  ::_exit(128 + signal_number);
}

}  // namespace

void install_interrupt_handlers() {
  struct sigaction action {};
  action.sa_handler = on_interrupt;
  sigemptyset(&action.sa_mask);
  sigaddset(&action.sa_mask, SIGINT);
  sigaddset(&action.sa_mask, SIGTERM);
  for (int s : {SIGINT, SIGTERM}) {
    struct sigaction previous {};
    sigaction(s, nullptr, &previous);
    if (previous.sa_handler == SIG_IGN) continue;  // started ignoring it (a background job): keep ignoring
    sigaction(s, &action, nullptr);
  }
}

InterruptWatch::InterruptWatch() {
  g_signal = 0;
  g_watches.fetch_add(1);
}

InterruptWatch::~InterruptWatch() {
  g_watches.fetch_sub(1);
}

int interrupt_signal() {
  return g_signal;
}

void throw_if_interrupted(const std::string& command, const std::string& progress) {
  const int s = g_signal;
  if (s == 0) return;
  throw Interrupted(command + ": interrupted by " + signal_name(s) + "; " + progress + "; nothing was written", s);
}

}  // namespace oris::cli
