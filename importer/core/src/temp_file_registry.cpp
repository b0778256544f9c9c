#include "oris/importer/core/temp_file_registry.h"

#include <unistd.h>

#include <atomic>
#include <cstring>

namespace oris::importer {

namespace {

enum SlotState : int { kFree = 0, kFilling = 1, kHeld = 2 };

// Static storage: a signal handler may not allocate, and must find the paths as they are.
char g_paths[kTempFileSlots][kTempFilePathBytes];
std::atomic<int> g_states[kTempFileSlots];

static_assert(std::atomic<int>::is_always_lock_free, "the signal handler reads the slot states");

}  // namespace

int register_temp_file(const std::string& path) noexcept {
  if (path.empty() || path.size() >= kTempFilePathBytes) return -1;
  for (size_t i = 0; i < kTempFileSlots; ++i) {
    int expected = kFree;
    if (!g_states[i].compare_exchange_strong(expected, kFilling)) continue;
    std::memcpy(g_paths[i], path.c_str(), path.size() + 1);
    g_states[i].store(kHeld);
    return static_cast<int>(i);
  }
  return -1;
}

void unregister_temp_file(int slot) noexcept {
  if (slot < 0 || static_cast<size_t>(slot) >= kTempFileSlots) return;
  g_states[slot].store(kFree);
}

void remove_registered_temp_files() noexcept {
  for (size_t i = 0; i < kTempFileSlots; ++i)
    if (g_states[i].load() == kHeld) ::unlink(g_paths[i]);
}

}  // namespace oris::importer
