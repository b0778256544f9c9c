#include "oris/importer/core/json_fields.h"

#include <climits>
#include <cmath>
#include <cstring>

#include "oris/importer/core/input_error.h"

namespace oris::importer::json {

namespace {

// A value for a message, shortened.
std::string quote_value(const nlohmann::json& value) {
  std::string text = value.dump();
  if (text.size() > 40) text = text.substr(0, 37) + "...";
  return text;
}

// "line L, column C" of byte `offset` in `text` (both 1-based).
std::string line_and_column(const std::string& text, size_t offset) {
  size_t line = 1, column = 1;
  for (size_t i = 0; i < offset && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return "line " + std::to_string(line) + ", column " + std::to_string(column);
}

// nlohmann's message without its "[json.exception.parse_error.101] " prefix.
std::string strip_exception_id(const char* what) {
  std::string message = what;
  if (!message.empty() && message[0] == '[') {
    const size_t end = message.find("] ");
    if (end != std::string::npos) message = message.substr(end + 2);
  }
  return message;
}

}  // namespace

nlohmann::json parse_json(const std::string& text, const std::string& file) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(file, "",
                     "expected valid JSON: " + strip_exception_id(e.what()) + " (byte " + std::to_string(e.byte) + ")");
  } catch (const nlohmann::json::out_of_range& e) {
    // A number too large for a double, e.g. 1e999: point at it.
    std::string message = strip_exception_id(e.what());
    std::string where;
    const size_t open = message.find('\''), close = message.rfind('\'');
    if (open != std::string::npos && close > open) {
      const std::string token = message.substr(open + 1, close - open - 1);
      const size_t at = text.find(token);
      if (at != std::string::npos) where = line_and_column(text, at);
      throw InputError(file, where, "expected a finite number a double can hold, got " + token);
    }
    throw InputError(file, where, "expected valid JSON: " + message);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file, "", "expected valid JSON: " + strip_exception_id(e.what()));
  }
}

std::string member_path(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}

std::string element_path(const std::string& parent, size_t index) {
  return parent + "[" + std::to_string(index) + "]";
}

std::string describe_type(const nlohmann::json& value) {
  switch (value.type()) {
    case nlohmann::json::value_t::null:
      return "null";
    case nlohmann::json::value_t::object:
      return "an object";
    case nlohmann::json::value_t::array:
      return "an array";
    case nlohmann::json::value_t::string:
      return "a string";
    case nlohmann::json::value_t::boolean:
      return "a boolean";
    case nlohmann::json::value_t::number_integer:
    case nlohmann::json::value_t::number_unsigned:
      return "an integer";
    case nlohmann::json::value_t::number_float:
      return "a number";
    default:
      return "an unsupported value";
  }
}

void JsonField::fail(const std::string& expected) const {
  throw InputError(file(), path_, expected);
}

void JsonField::expect_object() const {
  if (!value_->is_object()) fail("expected an object, found " + describe_type(*value_));
}

void JsonField::expect_array() const {
  if (!value_->is_array()) fail("expected an array, found " + describe_type(*value_));
}

JsonField JsonField::required(const std::string& key) const {
  expect_object();
  auto it = value_->find(key);
  if (it == value_->end())
    throw InputError(file(), member_path(path_, key), "expected this required field; it is missing");
  return JsonField(*it, file(), member_path(path_, key));
}

std::optional<JsonField> JsonField::optional(const std::string& key) const {
  expect_object();
  auto it = value_->find(key);
  if (it == value_->end()) return std::nullopt;
  return JsonField(*it, file(), member_path(path_, key));
}

std::vector<std::string> JsonField::keys() const {
  expect_object();
  std::vector<std::string> out;
  for (auto it = value_->begin(); it != value_->end(); ++it) out.push_back(it.key());
  return out;
}

size_t JsonField::array_size() const {
  expect_array();
  return value_->size();
}

JsonField JsonField::element(size_t index) const {
  expect_array();
  return JsonField((*value_)[index], file(), element_path(path_, index));
}

void JsonField::expect_array_size(size_t n) const {
  if (array_size() != n)
    fail("expected an array of " + std::to_string(n) + " elements, got " + std::to_string(value_->size()));
}

void JsonField::expect_min_array_size(size_t n, const char* what) const {
  if (array_size() < n)
    fail("expected at least " + std::to_string(n) + " " + what + ", got " + std::to_string(value_->size()));
}

std::string JsonField::as_string() const {
  if (!value_->is_string()) fail("expected a string, found " + describe_type(*value_));
  return value_->get<std::string>();
}

std::string JsonField::as_nonempty_string() const {
  std::string s = as_string();
  if (s.empty()) fail("expected a non-empty string");
  return s;
}

bool JsonField::as_bool() const {
  if (!value_->is_boolean()) fail("expected true or false, found " + describe_type(*value_));
  return value_->get<bool>();
}

double JsonField::as_double() const {
  if (!value_->is_number()) fail("expected a number, found " + describe_type(*value_));
  const double d = value_->get<double>();
  if (!std::isfinite(d)) fail("expected a finite number, got " + quote_value(*value_));
  return d;
}

int JsonField::as_int() const {
  if (value_->is_number_unsigned()) {
    const auto u = value_->get<std::uint64_t>();
    if (u > static_cast<std::uint64_t>(INT_MAX))
      fail("expected an integer that fits in 32 bits, got " + quote_value(*value_));
    return static_cast<int>(u);
  }
  if (value_->is_number_integer()) {
    const auto i = value_->get<std::int64_t>();
    if (i < INT_MIN || i > INT_MAX) fail("expected an integer that fits in 32 bits, got " + quote_value(*value_));
    return static_cast<int>(i);
  }
  if (value_->is_number_float()) {
    const double d = value_->get<double>();
    if (std::isfinite(d) && d == std::floor(d) && d >= INT_MIN && d <= INT_MAX) return static_cast<int>(d);
    fail("expected an integer, got " + quote_value(*value_));
  }
  fail("expected an integer, found " + describe_type(*value_));
}

int JsonField::as_nonnegative_int() const {
  const int i = as_int();
  if (i < 0) fail("expected an index >= 0, got " + std::to_string(i));
  return i;
}

std::vector<int> JsonField::as_nonnegative_int_array() const {
  const size_t n = array_size();
  std::vector<int> out;
  out.reserve(n);
  for (size_t i = 0; i < n; ++i) {
    const nlohmann::json& e = (*value_)[i];
    if (e.is_number_integer() && !e.is_number_unsigned()) {  // the fast path: no path string built
      const auto v = e.get<std::int64_t>();
      if (v >= 0 && v <= INT_MAX) {
        out.push_back(static_cast<int>(v));
        continue;
      }
    }
    out.push_back(element(i).as_nonnegative_int());
  }
  return out;
}

void check_header(const JsonField& root, const char* format, int version) {
  root.expect_object();
  const JsonField format_field = root.required("format");
  const std::string found = format_field.as_string();
  if (found != format) format_field.fail(std::string("expected \"") + format + "\", got \"" + found + "\"");
  const JsonField version_field = root.required("version");
  const int v = version_field.as_int();
  if (v != version) {
    const std::string expected = "expected version " + std::to_string(version) + " (this oris reads version " +
                                 std::to_string(version) + "), got " + std::to_string(v);
    version_field.fail(v > version ? expected + ": written by a newer oris" : expected);
  }
}

nlohmann::ordered_json document_header(const char* format, int version) {
  nlohmann::ordered_json doc = nlohmann::ordered_json::object();
  doc["format"] = format;
  doc["version"] = version;
  return doc;
}

// ---- Writing ----

namespace {

constexpr size_t kLineWidth = 100;

// Appends the one-line form of `v` to `out`; stops and returns false once `out` is longer than `limit`
// (so that a large value is not printed in full at every level only to be found too long).
bool append_compact(std::string& out, const nlohmann::ordered_json& v, size_t limit) {
  if (v.is_array()) {
    out += '[';
    for (size_t i = 0; i < v.size(); ++i) {
      if (i) out += ", ";
      if (!append_compact(out, v[i], limit)) return false;
    }
    out += ']';
  } else if (v.is_object()) {
    out += '{';
    bool first = true;
    for (auto it = v.begin(); it != v.end(); ++it) {
      if (!first) out += ", ";
      first = false;
      out += nlohmann::ordered_json(it.key()).dump();
      out += ": ";
      if (!append_compact(out, it.value(), limit)) return false;
    }
    out += '}';
  } else {
    out += v.dump();  // numbers: the shortest text that reads back exactly
  }
  return out.size() <= limit;
}

std::string compact(const nlohmann::ordered_json& v) {
  std::string s;
  append_compact(s, v, std::string::npos);
  return s;
}

// A scalar or a short array of scalars (a point, a triangle, a bound): packed several to a line.
bool packable(const nlohmann::ordered_json& v) {
  if (!v.is_structured()) return true;
  if (!v.is_array()) return false;
  for (const auto& e : v)
    if (e.is_structured()) return false;
  std::string text;
  return append_compact(text, v, 60);
}

// Tokens (array elements or object members) packed onto lines of kLineWidth, indented by `indent`.
void write_packed(std::string& out, const std::vector<std::string>& tokens, size_t indent) {
  const std::string inner(indent, ' ');
  out += inner;
  size_t line = indent;
  for (size_t i = 0; i < tokens.size(); ++i) {
    if (i) {
      if (line + 2 + tokens[i].size() > kLineWidth) {
        out += ",\n" + inner;
        line = indent;
      } else {
        out += ", ";
        line += 2;
      }
    }
    out += tokens[i];
    line += tokens[i].size();
  }
}

void write_value(std::string& out, const nlohmann::ordered_json& v, size_t indent, size_t column) {
  if (!v.is_structured()) {
    out += v.dump();
    return;
  }
  if (v.empty()) {
    out += v.is_array() ? "[]" : "{}";
    return;
  }
  std::string one_line;
  if (append_compact(one_line, v, column < kLineWidth ? kLineWidth - column : 0)) {
    out += one_line;
    return;
  }
  const char open = v.is_object() ? '{' : '[', close = v.is_object() ? '}' : ']';
  const std::string inner(indent + 2, ' ');
  bool all_packable = true;
  for (const auto& e : v) all_packable = all_packable && packable(e);
  out += open;
  out += '\n';
  if (all_packable) {  // runs of numbers, small arrays (points, index triples) or "name": [u, v] members
    std::vector<std::string> tokens;
    tokens.reserve(v.size());
    for (auto it = v.begin(); it != v.end(); ++it)
      tokens.push_back(v.is_object() ? nlohmann::ordered_json(it.key()).dump() + ": " + compact(it.value())
                                     : compact(*it));
    write_packed(out, tokens, indent + 2);
  } else if (v.is_object()) {
    bool first = true;
    for (auto it = v.begin(); it != v.end(); ++it) {
      if (!first) out += ",\n";
      first = false;
      const std::string key = nlohmann::ordered_json(it.key()).dump() + ": ";
      out += inner + key;
      write_value(out, it.value(), indent + 2, indent + 2 + key.size());
    }
  } else {
    for (size_t i = 0; i < v.size(); ++i) {
      if (i) out += ",\n";
      out += inner;
      write_value(out, v[i], indent + 2, indent + 2);
    }
  }
  out += '\n' + std::string(indent, ' ') + close;
}

}  // namespace

std::string format_json(const nlohmann::ordered_json& document) {
  std::string out;
  write_value(out, document, 0, 0);
  out += "\n";
  return out;
}

}  // namespace oris::importer::json
