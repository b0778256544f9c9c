// CommandFiles: what one `oris` subcommand reads and writes, checked before any work and committed
// together at the end (spec/cli.md: a failed or interrupted run leaves no partial output). check():
// UsageError (exit 2) when an output is an input or another output (the same file after following links,
// hard links included, or the same new path); InputError naming the path (exit 1) when an output's folder
// is missing, not a folder or not writable, or the output is not a regular file. A new output folder is
// created once everything else passed, and removed (if still empty) when the run fails. commit(): every
// output written since construction renamed into place together (CommitGroup), or none of them. Paths as
// given on the command line; `what` names the flag or argument in messages. Not thread-safe.
#pragma once

#include <string>
#include <vector>

#include "oris/importer/core/commit_group.h"

namespace oris::cli {

class CommandFiles {
 public:
  explicit CommandFiles(std::string command);  // "oris solve"
  ~CommandFiles();                              // without commit(): removes the folders check() created
  CommandFiles(const CommandFiles&) = delete;
  CommandFiles& operator=(const CommandFiles&) = delete;

  void input(const std::string& what, const std::string& path);
  void output(const std::string& what, const std::string& path);
  void output_folder(const std::string& what, const std::string& path);
  // An output whose folder check() creates when missing (merge, retarget and rig from-obj did so always).
  void output_creating_folder(const std::string& what, const std::string& path);
  void check();  // may be called again after more inputs are known (a rig's mesh)
  void commit();

 private:
  struct Entry {
    std::string what, path;
  };
  std::string command_;
  std::vector<Entry> inputs_, outputs_, folders_;
  std::vector<std::string> created_folders_;  // deepest last
  bool committed_ = false;
  importer::CommitGroup group_;
};

}  // namespace oris::cli
