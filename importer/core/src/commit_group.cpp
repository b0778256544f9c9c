#include "oris/importer/core/commit_group.h"

#include <pthread.h>
#include <signal.h>

#include <cstdio>

#include "oris/importer/core/atomic_file.h"
#include "oris/importer/core/input_error.h"
#include "oris/importer/core/temp_file_registry.h"

namespace oris::importer {

namespace {

std::mutex g_stack_mutex;
CommitGroup* g_innermost = nullptr;

// SIGINT and SIGTERM held back on this thread while the outputs are renamed.
class HoldInterrupts {
 public:
  HoldInterrupts() {
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, SIGINT);
    sigaddset(&set, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &set, &previous_);
  }
  ~HoldInterrupts() { pthread_sigmask(SIG_SETMASK, &previous_, nullptr); }
  HoldInterrupts(const HoldInterrupts&) = delete;
  HoldInterrupts& operator=(const HoldInterrupts&) = delete;

 private:
  sigset_t previous_;
};

}  // namespace

CommitGroup::CommitGroup() {
  std::lock_guard<std::mutex> lock(g_stack_mutex);
  outer_ = g_innermost;
  g_innermost = this;
}

CommitGroup::~CommitGroup() {
  {
    std::lock_guard<std::mutex> lock(g_stack_mutex);
    if (g_innermost == this) g_innermost = outer_;
  }
  discard();
}

CommitGroup* CommitGroup::current() {
  std::lock_guard<std::mutex> lock(g_stack_mutex);
  return g_innermost;
}

void CommitGroup::adopt(std::string path, std::string temp_path, int registry_slot) {
  std::lock_guard<std::mutex> lock(mutex_);
  pending_.push_back({std::move(path), std::move(temp_path), registry_slot});
}

size_t CommitGroup::pending() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return pending_.size();
}

void CommitGroup::discard() noexcept {
  std::lock_guard<std::mutex> lock(mutex_);
  for (const Pending& p : pending_) {
    std::remove(p.temp_path.c_str());
    unregister_temp_file(p.registry_slot);
  }
  pending_.clear();
}

void CommitGroup::commit() {
  HoldInterrupts hold;
  std::vector<Pending> files;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    files.swap(pending_);
  }
  // Every destination is checked before the first rename, so the common failures rename nothing.
  size_t renamed = 0;
  try {
    for (const Pending& p : files) require_regular_destination(p.path);
    for (; renamed < files.size(); ++renamed) rename_into_place(files[renamed].temp_path, files[renamed].path);
  } catch (...) {
    for (size_t i = 0; i < files.size(); ++i) {
      std::remove((i < renamed ? files[i].path : files[i].temp_path).c_str());
      unregister_temp_file(files[i].registry_slot);
    }
    throw;
  }
  for (const Pending& p : files) unregister_temp_file(p.registry_slot);
}

}  // namespace oris::importer
