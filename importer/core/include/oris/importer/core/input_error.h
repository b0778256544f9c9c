// InputError: bad user input, reported as "FILE: PATH: expected ...".
//
// Every reader in the importer throws this for malformed input so that the `oris` command can print one
// clear line naming the file and field and exit with status 1 (cli.md). PATH is a JSON path such as
// `frames[12].curves[3].points[7]`, a CSV location such as `row 4, column jawOpen`, or a binary field
// such as `header.point_count`.
#pragma once

#include <cstdio>
#include <stdexcept>
#include <string>

namespace oris::importer {

class InputError : public std::runtime_error {
 public:
  InputError(std::string file, std::string path, std::string expected)
      : std::runtime_error(compose(file, path, expected)),
        file_(std::move(file)), path_(std::move(path)), expected_(std::move(expected)) {}

  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }
  const std::string& expected() const { return expected_; }

 private:
  static std::string compose(const std::string& file, const std::string& path, const std::string& expected) {
    std::string message = file;
    if (!path.empty()) message += ": " + path;
    message += ": " + expected;
    return message;
  }
  std::string file_;
  std::string path_;
  std::string expected_;
};

// The text `format()` returns, for writing to `path`: an InputError it throws while checking the value
// (naming a placeholder for "the value being written") is thrown again naming `path`.
template <class Format>
std::string format_for_file(const std::string& path, Format format) {
  try {
    return format();
  } catch (const InputError& e) {
    throw InputError(path, e.path(), e.expected());
  }
}

// A number for a message: 6 significant digits ("%g").
inline std::string message_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace oris::importer
