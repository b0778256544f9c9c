#include "oris/importer/atomic_file.h"

#include <gtest/gtest.h>

#include "temp_dir.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "oris/importer/input_error.h"

namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const char* name) { return oris::test::fresh_temp_dir(std::string("atomic_") + name); }

TEST(AtomicFile, WritesAndReadsBack) {
  fs::path d = fresh_dir("rw");
  const std::string path = (d / "out.bin").string();
  oris::write_file_atomically(path, std::string("abc\0def", 7));
  EXPECT_EQ(oris::read_file(path), std::string("abc\0def", 7));
  EXPECT_EQ(std::distance(fs::directory_iterator(d), fs::directory_iterator()), 1);  // no temp left
  fs::remove_all(d);
}

TEST(AtomicFile, UncommittedLeavesNothing) {
  fs::path d = fresh_dir("abort");
  {
    oris::AtomicFile f((d / "never.json").string());
    std::ofstream(f.temp_path()) << "partial";
    EXPECT_TRUE(fs::exists(f.temp_path()));
  }  // destroyed without commit, as when a run fails
  EXPECT_TRUE(fs::is_empty(d));
  fs::remove_all(d);
}

TEST(AtomicFile, UnwritableDestinationNamesThePath) {
  try {
    oris::write_file_atomically("/nonexistent-dir/x.json", "x");
    FAIL() << "expected InputError";
  } catch (const oris::InputError& e) {
    EXPECT_EQ(e.file(), "/nonexistent-dir/x.json");
    EXPECT_NE(std::string(e.what()).find("could not be created"), std::string::npos);
  }
}

TEST(AtomicFile, MissingInputNamesThePath) {
  EXPECT_THROW(oris::read_file("/nonexistent-dir/in.json"), oris::InputError);
}

}  // namespace
