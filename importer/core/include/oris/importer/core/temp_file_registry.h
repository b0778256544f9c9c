// The temporary files this process is writing beside their destinations (AtomicFile registers each
// one), kept where a signal handler can reach them: remove_registered_temp_files() unlinks them with
// async-signal-safe calls only, so a second Ctrl-C or a SIGTERM can clean up and _exit without
// unwinding. Thread-safe. At most kTempFileSlots paths of under kTempFilePathBytes are held at once;
// a path past either is not registered (its owner still removes it; only a signal would miss it).
#pragma once

#include <cstddef>
#include <string>

namespace oris::importer {

inline constexpr size_t kTempFileSlots = 64;
inline constexpr size_t kTempFilePathBytes = 4096;

// Registers `path`; returns its slot, or -1 where it could not be held.
int register_temp_file(const std::string& path) noexcept;

// Forgets the slot (-1: nothing). Does not remove the file.
void unregister_temp_file(int slot) noexcept;

// Unlinks every registered path. Async-signal-safe.
void remove_registered_temp_files() noexcept;

}  // namespace oris::importer
