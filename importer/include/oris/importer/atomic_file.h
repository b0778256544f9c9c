// AtomicFile: an output written to a temporary file beside its destination and renamed into place on
// commit(), so a failed or interrupted run leaves no partial output behind (spec/cli.md).
#pragma once

#include <string>
#include <string_view>

namespace oris {

class AtomicFile {
 public:
  explicit AtomicFile(std::string path);
  ~AtomicFile();  // removes the temporary file unless committed
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  AtomicFile(AtomicFile&& other) noexcept;

  const std::string& path() const { return path_; }            // the destination
  const std::string& temp_path() const { return temp_path_; }  // write here
  void commit();  // renames temp_path() onto path(); throws InputError when it cannot

 private:
  std::string path_, temp_path_;
  bool committed_ = false;
};

// Writes `bytes` to `path` atomically. Throws InputError naming the path when it cannot.
void write_file_atomically(const std::string& path, std::string_view bytes);

// Reads a whole file. Throws InputError naming the path when it cannot.
std::string read_file(const std::string& path);

}  // namespace oris
