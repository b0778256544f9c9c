// Scratch folders for tests.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <string>

namespace oris::test {

// A fresh, empty folder under the system temp folder, unique to `name` and this process.
inline std::filesystem::path fresh_temp_dir(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() / ("oris_test_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

}  // namespace oris::test
