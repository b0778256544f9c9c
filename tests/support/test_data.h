// Finding ../shared/data from a test. A test that needs it and cannot find it skips and says so, unless
// ORIS_REQUIRE_DATA=1 (set by .ci/run), where it fails.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace oris::test {

// $ORIS_DATA_DIR, else the build's default (ORIS_DEFAULT_DATA_DIR, set by CTest), else ../shared/data
// beside the source tree.
inline std::string shared_data_dir() {
  if (const char* d = std::getenv("ORIS_DATA_DIR"); d && *d) return d;
  if (const char* d = std::getenv("ORIS_DEFAULT_DATA_DIR"); d && *d) return d;
  return std::string(ORIS_SOURCE_DIR) + "/../shared/data";
}

// The build tree's data folder (unpacked ICT, generated rigs), from CTest's ORIS_BUILD_DATA_DIR.
inline std::string build_data_dir() {
  if (const char* d = std::getenv("ORIS_BUILD_DATA_DIR"); d && *d) return d;
  return "data";
}

inline bool data_required() {
  const char* r = std::getenv("ORIS_REQUIRE_DATA");
  return r && std::string(r) == "1";
}

}  // namespace oris::test

// Skips the test (or fails it under ORIS_REQUIRE_DATA=1) when `path` does not exist.
#define ORIS_REQUIRE_PATH(path)                                                                      \
  do {                                                                                               \
    const std::string oris_required_path_ = (path);                                                  \
    if (!std::filesystem::exists(oris_required_path_)) {                                             \
      if (::oris::test::data_required()) {                                                           \
        FAIL() << "ORIS_REQUIRE_DATA=1 but " << oris_required_path_ << " is missing";                \
      } else {                                                                                       \
        GTEST_SKIP() << "shared data not found: " << oris_required_path_ << " (set ORIS_DATA_DIR)";  \
      }                                                                                              \
    }                                                                                                \
  } while (0)
