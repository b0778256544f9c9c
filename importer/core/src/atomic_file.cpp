#include "oris/importer/core/atomic_file.h"

#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "oris/importer/core/commit_group.h"
#include "oris/importer/core/input_error.h"
#include "oris/importer/core/temp_file_registry.h"

namespace oris::importer {

namespace {

std::string make_temp_path(const std::string& path) {
  static std::atomic<int> counter{0};
  return path + ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
}

const char* file_kind(mode_t mode) {
  if (S_ISDIR(mode)) return "a folder";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

}  // namespace

void require_regular_destination(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return;  // a new file (or one the rename will report)
  if (S_ISREG(st.st_mode)) return;
  throw InputError(path, "",
                   std::string("expected a regular file or a new path to write, found ") + file_kind(st.st_mode) +
                       " (an output is renamed into place, which would replace it)");
}

void rename_into_place(const std::string& temp_path, const std::string& path) {
  require_regular_destination(path);
  if (std::rename(temp_path.c_str(), path.c_str()) != 0)
    throw InputError(path, "", std::string("could not be written: ") + std::strerror(errno));
}

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)) {
  require_regular_destination(path_);
  temp_path_ = make_temp_path(path_);
  registry_slot_ = register_temp_file(temp_path_);
}

AtomicFile::AtomicFile(AtomicFile&& other) noexcept
    : path_(std::move(other.path_)),
      temp_path_(std::move(other.temp_path_)),
      registry_slot_(other.registry_slot_),
      committed_(other.committed_) {
  other.committed_ = true;
  other.registry_slot_ = -1;
}

AtomicFile::~AtomicFile() {
  if (!committed_) std::remove(temp_path_.c_str());
  unregister_temp_file(registry_slot_);
}

void AtomicFile::commit() {
  if (CommitGroup* group = CommitGroup::current()) {
    group->adopt(path_, temp_path_, registry_slot_);
    registry_slot_ = -1;
  } else {
    rename_into_place(temp_path_, path_);
  }
  committed_ = true;
}

void write_file_atomically(const std::string& path, std::string_view bytes) {
  AtomicFile file(path);
  {
    std::ofstream out(file.temp_path(), std::ios::binary | std::ios::trunc);
    if (!out) throw InputError(path, "", std::string("could not be created: ") + std::strerror(errno));
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.close();  // a full disk may only show when the last block is written
    if (!out) throw InputError(path, "", std::string("could not be written (disk full?): ") + std::strerror(errno));
  }
  file.commit();
}

std::string read_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError(path, "", "expected a file, found a folder");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", std::string("could not be opened: ") + std::strerror(errno));
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw InputError(path, "", "could not be read");
  return ss.str();
}

}  // namespace oris::importer
