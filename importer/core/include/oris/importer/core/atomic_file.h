// AtomicFile: an output written to a temporary file beside its destination and renamed into place on
// commit(), so a failed or interrupted run leaves no partial output behind (spec/cli.md). A destination
// that exists and is not a regular file (a folder, a device node, a FIFO, a socket) is refused when the
// AtomicFile is made and again before the rename: renaming over it would replace it. The temporary file
// is registered for signal cleanup (temp_file_registry.h). While a CommitGroup is open, commit() hands
// the file to the group, which renames all of a command's outputs together (commit_group.h).
// Errors are InputError naming the destination. Not thread-safe per object.
#pragma once

#include <string>
#include <string_view>

namespace oris::importer {

class AtomicFile {
 public:
  explicit AtomicFile(std::string path);  // throws InputError for a destination that is not a regular file
  ~AtomicFile();  // removes the temporary file unless committed
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  AtomicFile(AtomicFile&& other) noexcept;

  const std::string& path() const { return path_; }            // the destination
  const std::string& temp_path() const { return temp_path_; }  // write here
  void commit();  // renames temp_path() onto path() (or hands it to the open CommitGroup); throws InputError

 private:
  std::string path_, temp_path_;
  int registry_slot_ = -1;
  bool committed_ = false;
};

// Throws InputError naming `path` when it exists and is not a regular file (after following links),
// saying what it is. A path that does not exist passes.
void require_regular_destination(const std::string& path);

// Renames `temp_path` onto `path` after require_regular_destination; throws InputError naming `path`.
void rename_into_place(const std::string& temp_path, const std::string& path);

// Writes `bytes` to `path` atomically. Throws InputError naming the path when it cannot.
void write_file_atomically(const std::string& path, std::string_view bytes);

// Reads a whole file. Throws InputError naming the path when it cannot.
std::string read_file(const std::string& path);

}  // namespace oris::importer
