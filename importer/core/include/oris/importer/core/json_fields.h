// Internal helpers of the JSON readers and writers (not a public header).
//
// Reading: a JsonField is one JSON value together with the file it came from and its JSON path
// (`frames[12].curves[3].points[7]`); its getters check the type and throw InputError(file, path,
// "expected ...") when the value is not what the format wants.
// Writing: format_json prints an ordered_json readably: objects one member per line, short values and
// runs of numbers or small arrays (points, index lists) packed onto lines of about 100 characters.
#pragma once

#include <array>
#include <cstddef>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace oris::importer::json {

// Parses `text`; a syntax error or an overflowing number throws InputError naming `file` and the line.
nlohmann::json parse_json(const std::string& text, const std::string& file);

// Path of a member / an element below `parent` ("" is the document root).
std::string member_path(const std::string& parent, const std::string& key);
std::string element_path(const std::string& parent, size_t index);

// "a string", "null", "an array", ... for messages.
std::string describe_type(const nlohmann::json& value);

class JsonField {
 public:
  JsonField(const nlohmann::json& value, const std::string& file, std::string path)
      : value_(&value), file_(&file), path_(std::move(path)) {}

  const nlohmann::json& value() const { return *value_; }
  const std::string& file() const { return *file_; }
  const std::string& path() const { return path_; }

  // Throws InputError(file, path, expected).
  [[noreturn]] void fail(const std::string& expected) const;

  // Members of an object (fails when this is not an object).
  JsonField required(const std::string& key) const;                 // fails when absent
  std::optional<JsonField> optional(const std::string& key) const;  // nullopt when absent
  std::vector<std::string> keys() const;                            // in the file's (sorted) order

  // Elements of an array (fails when this is not an array).
  size_t array_size() const;
  JsonField element(size_t index) const;
  void expect_array_size(size_t n) const;                        // exactly n elements
  void expect_min_array_size(size_t n, const char* what) const;  // at least n `what`

  void expect_object() const;
  void expect_array() const;

  std::string as_string() const;
  std::string as_nonempty_string() const;
  bool as_bool() const;
  double as_double() const;  // any finite number
  int as_int() const;        // an integer (or an integral float) in int range
  int as_nonnegative_int() const;
  std::vector<int> as_nonnegative_int_array() const;  // vertex index lists

  template <size_t N>
  std::array<double, N> as_double_array() const {
    expect_array_size(N);
    std::array<double, N> out{};
    for (size_t i = 0; i < N; ++i) out[i] = element(i).as_double();
    return out;
  }

 private:
  const nlohmann::json* value_;
  const std::string* file_;
  std::string path_;
};

// Checks `format` and `version` at the root of a document.
void check_header(const JsonField& root, const char* format, int version);

// Root of a written document: {"format": ..., "version": ...} first.
nlohmann::ordered_json document_header(const char* format, int version);

// Readable, stable, exact (doubles print as the shortest text that reads back bit-exact). Ends in "\n".
std::string format_json(const nlohmann::ordered_json& document);

}  // namespace oris::importer::json
