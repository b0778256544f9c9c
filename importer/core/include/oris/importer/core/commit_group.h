// CommitGroup: a command's outputs appear together or not at all. While a group is open (on any
// thread), AtomicFile::commit() hands its temporary file to the innermost open group instead of
// renaming it; CommitGroup::commit() renames them all, in the order they were handed, with SIGINT
// and SIGTERM held back on the calling thread meanwhile. If a rename fails, the outputs this commit
// already renamed are removed too, the rest are discarded, and it throws InputError naming the one
// that failed. A group destroyed without commit() removes every temporary file it holds.
// Groups nest: an inner group collects while it is open. Thread-safe.
#pragma once

#include <mutex>
#include <string>
#include <vector>

namespace oris::importer {

class CommitGroup {
 public:
  CommitGroup();
  ~CommitGroup();
  CommitGroup(const CommitGroup&) = delete;
  CommitGroup& operator=(const CommitGroup&) = delete;

  void commit();
  void discard() noexcept;  // removes every temporary file handed so far (the destructor does this too)
  size_t pending() const;  // temporary files handed and not yet renamed

  // Used by AtomicFile::commit(): the innermost open group, or nullptr.
  static CommitGroup* current();
  // Takes the temporary file (and its signal-cleanup slot) that AtomicFile would have renamed.
  void adopt(std::string path, std::string temp_path, int registry_slot);

 private:
  struct Pending {
    std::string path, temp_path;
    int registry_slot;
  };
  mutable std::mutex mutex_;
  std::vector<Pending> pending_;
  CommitGroup* outer_ = nullptr;
};

}  // namespace oris::importer
