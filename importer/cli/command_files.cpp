#include "command_files.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <vector>

#include "arg_parser.h"
#include "oris/importer/core/atomic_file.h"
#include "oris/importer/core/input_error.h"

using namespace oris::importer;

namespace oris::cli {

namespace {

namespace fs = std::filesystem;

// What makes two paths the same file: the device and inode of an existing file (links and hard
// links followed), else the normalized absolute path of the new file.
struct FileIdentity {
  bool exists = false;
  dev_t device = 0;
  ino_t inode = 0;
  std::string normalized;

  bool operator==(const FileIdentity& o) const {
    if (exists != o.exists) return false;
    return exists ? device == o.device && inode == o.inode : normalized == o.normalized;
  }
};

FileIdentity identity(const std::string& path) {
  FileIdentity id;
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0) {
    id.exists = true;
    id.device = st.st_dev;
    id.inode = st.st_ino;
    return id;
  }
  std::error_code ec;
  fs::path p = fs::weakly_canonical(fs::absolute(path, ec), ec);
  id.normalized = (ec ? fs::absolute(path, ec) : p).lexically_normal().string();
  return id;
}

void check_output_folder(const std::string& what, const std::string& path) {
  fs::path folder = fs::path(path).parent_path();
  if (folder.empty()) folder = ".";
  struct stat st {};
  if (::stat(folder.c_str(), &st) != 0)
    throw InputError(path, "", "expected an existing folder to write " + what + " in, \"" + folder.string() +
                                   "\" " + (errno == ENOENT ? std::string("does not exist") : std::strerror(errno)));
  if (!S_ISDIR(st.st_mode))
    throw InputError(path, "", "expected a folder to write " + what + " in, \"" + folder.string() + "\" is not one");
  if (::access(folder.c_str(), W_OK | X_OK) != 0)
    throw InputError(path, "", "expected a folder this user can write " + what + " in, \"" + folder.string() +
                                   "\": " + std::strerror(errno));
}

// The folders from `path` up to the nearest one that exists, outermost first (empty when `path`
// exists); `existing` gets that nearest existing path.
std::vector<fs::path> missing_folders(const std::string& path, fs::path& existing) {
  fs::path p = fs::absolute(path).lexically_normal();
  if (p.filename().empty()) p = p.parent_path();  // "shot/"
  std::vector<fs::path> missing;
  std::error_code ec;
  while (!fs::exists(p, ec) && p.has_parent_path() && p != p.parent_path()) {
    missing.insert(missing.begin(), p);
    p = p.parent_path();
  }
  existing = p;
  return missing;
}

// A folder that check() may create: it, or its nearest existing ancestor, must be a folder this user
// can write.
void check_creatable_folder(const std::string& what, const std::string& path) {
  fs::path existing;
  const bool exists = missing_folders(path, existing).empty();
  struct stat st {};
  const bool folder = ::stat(existing.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
  if (exists && !folder) throw InputError(path, "", "expected a folder to write " + what + " in, found a file");
  if (exists && ::access(existing.c_str(), W_OK | X_OK) != 0)
    throw InputError(path, "", "expected a folder this user can write " + what + " in: " + std::strerror(errno));
  if (!folder || ::access(existing.c_str(), W_OK | X_OK) != 0)
    throw InputError(path, "", "expected a folder that can be created for " + what + ", \"" + existing.string() +
                                   "\" is " + (folder ? "not writable" : "not a folder"));
}

}  // namespace

CommandFiles::CommandFiles(std::string command) : command_(std::move(command)) {}

CommandFiles::~CommandFiles() {
  if (committed_) return;
  group_.discard();  // the temporary files first, so the folders are empty again
  for (auto it = created_folders_.rbegin(); it != created_folders_.rend(); ++it) {
    std::error_code ec;
    fs::remove(*it, ec);  // only removes an empty folder
  }
}

void CommandFiles::output_folder(const std::string& what, const std::string& path) {
  folders_.push_back({what, path});
}

void CommandFiles::output_creating_folder(const std::string& what, const std::string& path) {
  const fs::path folder = fs::path(path).parent_path();
  if (!folder.empty()) output_folder(what, folder.string());
  output(what, path);
}

void CommandFiles::input(const std::string& what, const std::string& path) {
  inputs_.push_back({what, path});
}

void CommandFiles::output(const std::string& what, const std::string& path) {
  outputs_.push_back({what, path});
}

void CommandFiles::check() {
  std::vector<FileIdentity> outs;
  for (const Entry& out : outputs_) outs.push_back(identity(out.path));
  for (size_t i = 0; i < outputs_.size(); ++i) {
    const Entry& out = outputs_[i];
    for (const Entry& in : inputs_)
      if (outs[i] == identity(in.path))
        throw UsageError(command_ + ": " + out.what + " \"" + out.path + "\" is the same file as " + in.what + " \"" +
                         in.path + "\"; writing it would destroy what is read (nothing was touched)");
    for (size_t j = 0; j < i; ++j)
      if (outs[i] == outs[j])
        throw UsageError(command_ + ": " + out.what + " \"" + out.path + "\" is the same file as " +
                         outputs_[j].what + " \"" + outputs_[j].path + "\"; each output needs its own file");
  }
  for (const Entry& folder : folders_) check_creatable_folder(folder.what, folder.path);
  for (const Entry& folder : folders_) {
    fs::path existing;
    for (const fs::path& p : missing_folders(folder.path, existing)) {
      std::error_code ec;
      if (!fs::create_directory(p, ec) && ec)
        throw InputError(folder.path, "", "expected a folder that can be created: " + ec.message());
      created_folders_.push_back(p.string());
    }
  }
  for (const Entry& out : outputs_) {
    check_output_folder(out.what, out.path);
    require_regular_destination(out.path);
  }
}

void CommandFiles::commit() {
  group_.commit();
  committed_ = true;
}

}  // namespace oris::cli
