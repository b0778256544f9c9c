#include "oris/importer/core/atomic_file.h"

#include <gtest/gtest.h>

#include "temp_dir.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "oris/importer/core/commit_group.h"
#include "oris/importer/core/input_error.h"
#include "oris/importer/core/temp_file_registry.h"

#include <sys/stat.h>

using namespace oris::importer;

namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const char* name) { return oris::test::fresh_temp_dir(std::string("atomic_") + name); }

TEST(AtomicFile, WritesAndReadsBack) {
  fs::path d = fresh_dir("rw");
  const std::string path = (d / "out.bin").string();
  oris::importer::write_file_atomically(path, std::string("abc\0def", 7));
  EXPECT_EQ(oris::importer::read_file(path), std::string("abc\0def", 7));
  EXPECT_EQ(std::distance(fs::directory_iterator(d), fs::directory_iterator()), 1);  // no temp left
  fs::remove_all(d);
}

TEST(AtomicFile, UncommittedLeavesNothing) {
  fs::path d = fresh_dir("abort");
  {
    oris::importer::AtomicFile f((d / "never.json").string());
    std::ofstream(f.temp_path()) << "partial";
    EXPECT_TRUE(fs::exists(f.temp_path()));
  }  // destroyed without commit, as when a run fails
  EXPECT_TRUE(fs::is_empty(d));
  fs::remove_all(d);
}

TEST(AtomicFile, UnwritableDestinationNamesThePath) {
  try {
    oris::importer::write_file_atomically("/nonexistent-dir/x.json", "x");
    FAIL() << "expected InputError";
  } catch (const oris::importer::InputError& e) {
    EXPECT_EQ(e.file(), "/nonexistent-dir/x.json");
    EXPECT_NE(std::string(e.what()).find("could not be created"), std::string::npos);
  }
}

TEST(AtomicFile, MissingInputNamesThePath) {
  EXPECT_THROW(oris::importer::read_file("/nonexistent-dir/in.json"), oris::importer::InputError);
}

size_t entries(const fs::path& d) {
  return static_cast<size_t>(std::distance(fs::directory_iterator(d), fs::directory_iterator()));
}

// Renaming over a FIFO, a folder or a device node would replace it with a regular file: refused when
// the AtomicFile is made (before any temporary file exists), and again just before the rename.
TEST(AtomicFile, DestinationThatIsNotARegularFileIsRefused) {
  fs::path d = fresh_dir("not_regular");
  const fs::path fifo = d / "pipe", folder = d / "folder";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  fs::create_directories(folder);
  for (const auto& [path, kind] : {std::pair{fifo, "a FIFO"}, std::pair{folder, "a folder"}}) {
    try {
      oris::importer::write_file_atomically(path.string(), "x");
      ADD_FAILURE() << "expected InputError for " << path;
    } catch (const oris::importer::InputError& e) {
      EXPECT_EQ(e.file(), path.string());
      EXPECT_NE(std::string(e.what()).find(kind), std::string::npos) << e.what();
    }
  }
  // Became a FIFO after the temporary file was written: the commit refuses and the temporary goes.
  {
    oris::importer::AtomicFile late((d / "late").string());
    std::ofstream(late.temp_path()) << "data";
    ASSERT_EQ(::mkfifo((d / "late").c_str(), 0600), 0);
    EXPECT_THROW(late.commit(), oris::importer::InputError);
  }
  struct stat st {};
  ASSERT_EQ(::stat(fifo.c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode));
  EXPECT_EQ(entries(d), 3u);  // pipe, folder, late: no temporary file
  fs::remove_all(d);
}

// Outputs committed inside a CommitGroup appear only when the group commits, all together.
TEST(CommitGroup, OutputsAppearTogetherWhenTheGroupCommits) {
  fs::path d = fresh_dir("group_commit");
  oris::importer::CommitGroup group;
  oris::importer::write_file_atomically((d / "a").string(), "A");
  oris::importer::write_file_atomically((d / "b").string(), "B");
  EXPECT_FALSE(fs::exists(d / "a"));
  EXPECT_FALSE(fs::exists(d / "b"));
  EXPECT_EQ(group.pending(), 2u);
  group.commit();
  EXPECT_EQ(oris::importer::read_file((d / "a").string()), "A");
  EXPECT_EQ(oris::importer::read_file((d / "b").string()), "B");
  EXPECT_EQ(entries(d), 2u);
  fs::remove_all(d);
}

// A run that fails after writing some of its outputs (the group is destroyed uncommitted) leaves none.
TEST(CommitGroup, UncommittedGroupLeavesNoOutput) {
  fs::path d = fresh_dir("group_abort");
  std::ofstream(d / "b") << "old b";
  {
    oris::importer::CommitGroup group;
    oris::importer::write_file_atomically((d / "a").string(), "A");
    oris::importer::write_file_atomically((d / "b").string(), "B");
  }
  EXPECT_FALSE(fs::exists(d / "a"));
  EXPECT_EQ(oris::importer::read_file((d / "b").string()), "old b");
  EXPECT_EQ(entries(d), 1u);
  fs::remove_all(d);
}

// A destination that cannot be renamed onto fails the whole group before any rename.
TEST(CommitGroup, OneBadDestinationRenamesNone) {
  fs::path d = fresh_dir("group_bad");
  oris::importer::CommitGroup group;
  oris::importer::write_file_atomically((d / "a").string(), "A");
  oris::importer::write_file_atomically((d / "b").string(), "B");
  fs::create_directories(d / "b");  // turned into a folder before the commit
  try {
    group.commit();
    FAIL() << "expected InputError";
  } catch (const oris::importer::InputError& e) {
    EXPECT_EQ(e.file(), (d / "b").string());
  }
  EXPECT_FALSE(fs::exists(d / "a"));
  EXPECT_EQ(entries(d), 1u);  // the folder b only
  fs::remove_all(d);
}

TEST(CommitGroup, InnermostGroupCollects) {
  fs::path d = fresh_dir("group_nested");
  oris::importer::CommitGroup outer;
  {
    oris::importer::CommitGroup inner;
    oris::importer::write_file_atomically((d / "a").string(), "A");
    EXPECT_EQ(inner.pending(), 1u);
    EXPECT_EQ(outer.pending(), 0u);
    inner.commit();
  }
  EXPECT_TRUE(fs::exists(d / "a"));
  oris::importer::write_file_atomically((d / "b").string(), "B");
  EXPECT_EQ(outer.pending(), 1u);
  EXPECT_FALSE(fs::exists(d / "b"));
  outer.commit();
  EXPECT_TRUE(fs::exists(d / "b"));
  fs::remove_all(d);
}

// What a signal handler removes: every temporary file an AtomicFile has open, and nothing else.
TEST(TempFileRegistry, RemovesTheOpenTemporaryFilesOnly) {
  fs::path d = fresh_dir("registry");
  std::ofstream(d / "keep") << "an output already in place";
  oris::importer::AtomicFile open_file((d / "out").string());
  std::ofstream(open_file.temp_path()) << "partial";
  {
    oris::importer::AtomicFile closed((d / "done").string());
    std::ofstream(closed.temp_path()) << "whole";
    closed.commit();
  }
  ASSERT_EQ(entries(d), 3u);
  oris::importer::remove_registered_temp_files();
  EXPECT_FALSE(fs::exists(open_file.temp_path()));
  EXPECT_TRUE(fs::exists(d / "keep"));
  EXPECT_TRUE(fs::exists(d / "done"));
  EXPECT_EQ(entries(d), 2u);
  fs::remove_all(d);
}

}  // namespace
