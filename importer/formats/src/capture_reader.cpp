// CaptureReader (capture_reader.h): a byte scanner finds the extent of each top-level member and of each
// element of "frames" (brackets outside strings); nlohmann-json parses each extent on its own, and the
// same JsonField code as read_capture turns it into a Capture header or a CaptureFrame.
#include "oris/importer/formats/capture_reader.h"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <vector>

#include "capture_json.h"
#include "oris/importer/core/json_fields.h"
#include "oris/importer/core/atomic_file.h"
#include "oris/importer/formats/capture_io.h"
#include "oris/importer/core/input_error.h"

namespace oris::importer {

// A buffered file with its byte offset; syntax errors name the file and the byte.
class CaptureReader::Bytes {
 public:
  Bytes(const std::string& path, long offset) : path_(path), buffer_(size_t(1) << 20) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) throw InputError(path, "", "expected a file, found a folder");
    file_ = std::fopen(path.c_str(), "rb");
    if (!file_) throw InputError(path, "", std::string("could not be opened: ") + std::strerror(errno));
    if (offset > 0 && std::fseek(file_, offset, SEEK_SET) != 0) fail("could not seek");
    offset_ = offset;
  }
  ~Bytes() { std::fclose(file_); }
  Bytes(const Bytes&) = delete;
  Bytes& operator=(const Bytes&) = delete;

  long offset() const { return offset_; }
  int peek() { return fill() ? static_cast<unsigned char>(buffer_[pos_]) : EOF; }
  int get() {
    if (!fill()) return EOF;
    ++offset_;
    return static_cast<unsigned char>(buffer_[pos_++]);
  }
  void skip_whitespace() {
    for (int c = peek(); c == ' ' || c == '\n' || c == '\r' || c == '\t'; c = peek()) get();
  }
  [[noreturn]] void fail(const std::string& what, const std::string& path = "") const {
    if (std::ferror(file_)) throw InputError(path_, path, "could not be read");
    throw InputError(path_, path, "expected valid JSON: " + what + " (byte " + std::to_string(offset_) + ")");
  }
  void expect(char c, const std::string& path = "") {
    skip_whitespace();
    const int got = get();
    if (got != c) fail(std::string("expected '") + c + "', got " + describe(got), path);
  }
  static std::string describe(int c) {
    if (c == EOF) return "the end of the file";
    return c >= 32 && c < 127 ? std::string("'") + char(c) + "'" : "byte " + std::to_string(c);
  }

  // Scans one JSON value from here (after whitespace), appending its bytes to `text` when given. Only
  // its extent is checked here (brackets and strings): nlohmann-json parses the text.
  void scan_value(std::string* text, const std::string& path) {
    skip_whitespace();
    const int first = peek();
    if (first == EOF) fail("expected a value, got the end of the file", path);
    const bool scalar = first != '"' && first != '{' && first != '[';
    bool in_string = false, escape = false, done = false;
    long depth = 0;
    while (!done) {
      if (!fill()) {
        if (scalar) return;  // a number at the end of the file
        fail(in_string ? "expected the end of a string, got the end of the file"
                       : "expected the end of an object or array, got the end of the file",
             path);
      }
      const char* const start = buffer_.data() + pos_;
      const char* const end = buffer_.data() + end_;
      const char* p = start;
      for (; p < end; ++p) {
        const char c = *p;
        if (scalar) {
          if (c == ',' || c == ']' || c == '}' || c == ' ' || c == '\n' || c == '\r' || c == '\t') {
            done = true;
            break;
          }
        } else if (in_string) {
          if (escape) {
            escape = false;
          } else if (c == '\\') {
            escape = true;
          } else if (c == '"') {
            in_string = false;
            if (depth == 0) {
              ++p;
              done = true;
              break;
            }
          }
        } else if (c == '"') {
          in_string = true;
        } else if (c == '{' || c == '[') {
          ++depth;
        } else if (c == '}' || c == ']') {
          if (--depth == 0) {
            ++p;
            done = true;
            break;
          }
        }
      }
      if (text) text->append(start, size_t(p - start));
      offset_ += long(p - start);
      pos_ += size_t(p - start);
    }
  }

 private:
  bool fill() {
    if (pos_ < end_) return true;
    end_ = std::fread(buffer_.data(), 1, buffer_.size(), file_);
    pos_ = 0;
    return end_ > 0;
  }

  std::string path_;
  std::FILE* file_ = nullptr;
  std::vector<char> buffer_;
  size_t pos_ = 0, end_ = 0;  // buffer_[pos_, end_) not yet consumed
  long offset_ = 0;           // of buffer_[pos_] in the file
};

namespace {

// Parses one value's text (starting at byte `at` of the file), errors naming `path`.
nlohmann::json parse_value(const std::string& text, const std::string& file, const std::string& path, long at) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    std::string message = e.what();
    const size_t colon = message.find("] ");
    if (colon != std::string::npos) message = message.substr(colon + 2);
    throw InputError(file, path,
                     "expected valid JSON: " + message + " (byte " + std::to_string(at + long(e.byte) - 1) + ")");
  } catch (const nlohmann::json::out_of_range& e) {
    std::string message = e.what();
    const size_t open = message.find('\''), close = message.rfind('\'');
    if (open != std::string::npos && close > open)
      throw InputError(file, path,
                       "expected a finite number a double can hold, got " + message.substr(open + 1, close - open - 1));
    throw InputError(file, path, "expected valid JSON: " + message);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file, path, std::string("expected valid JSON: ") + e.what());
  }
}

}  // namespace

CaptureReader::CaptureReader(const std::string& path) : path_(path) {
  Bytes bytes(path, 0);
  bytes.skip_whitespace();
  if (bytes.peek() != '{') {  // not an object: the whole-file reader says what is wrong
    parse_capture(read_file(path), path);
    throw InputError(path, "", "expected a JSON object");
  }
  bytes.get();
  nlohmann::json doc = nlohmann::json::object();
  bytes.skip_whitespace();
  if (bytes.peek() == '}') {
    bytes.get();
  } else {
    for (;;) {
      bytes.skip_whitespace();
      if (bytes.peek() != '"') bytes.fail("expected a member name, got " + Bytes::describe(bytes.peek()));
      const long key_at = bytes.offset();
      std::string key_text;
      bytes.scan_value(&key_text, "");
      const std::string key = parse_value(key_text, path, "", key_at).get<std::string>();
      bytes.expect(':', key);
      bytes.skip_whitespace();
      const long value_at = bytes.offset();
      if (key == "frames" && bytes.peek() == '[') {
        frames_offset_ = value_at;
        bytes.scan_value(nullptr, key);
        doc[key] = nlohmann::json::array();  // its elements come from next()
      } else {
        std::string value_text;
        bytes.scan_value(&value_text, key);
        doc[key] = parse_value(value_text, path, key, value_at);
      }
      bytes.skip_whitespace();
      const int c = bytes.get();
      if (c == '}') break;
      if (c != ',') bytes.fail("expected ',' or '}' after a member, got " + Bytes::describe(c));
    }
  }
  bytes.skip_whitespace();
  if (bytes.peek() != EOF) bytes.fail("expected the end of the file after the document, got " + Bytes::describe(bytes.peek()));

  const json::JsonField root(doc, path_, "");
  header_ = parse_capture_header(root);
  root.required("frames").array_size();  // present and an array
  validate_capture_header(header_, path_);
  if (frames_offset_ < 0) done_ = true;
}

CaptureReader::~CaptureReader() = default;

void CaptureReader::rewind() {
  frames_.reset();
  index_ = 0;
  done_ = frames_offset_ < 0;
}

bool CaptureReader::next(CaptureFrame& frame) {
  if (done_) return false;
  const std::string path = json::element_path("frames", index_);
  if (!frames_) {
    frames_ = std::make_unique<Bytes>(path_, frames_offset_);
    frames_->expect('[', "frames");
    frames_->skip_whitespace();
    if (frames_->peek() == ']') {
      done_ = true;
      return false;
    }
  }
  frames_->skip_whitespace();
  const long at = frames_->offset();
  std::string text;
  frames_->scan_value(&text, path);
  const nlohmann::json doc = parse_value(text, path_, path, at);
  frame = parse_capture_frame(json::JsonField(doc, path_, path));
  validate_capture_frame(header_, frame, index_, index_ > 0 ? &previous_ : nullptr, path_);
  frames_->skip_whitespace();
  const int c = frames_->get();
  if (c == ']') {
    done_ = true;
  } else if (c != ',') {
    frames_->fail("expected ',' or ']' after an element, got " + Bytes::describe(c), "frames");
  }
  previous_.frame = frame.frame;  // all validate_capture_frame looks at
  ++index_;
  return true;
}

Capture read_capture_streamed(const std::string& path) {
  CaptureReader reader(path);
  Capture capture = reader.header();
  CaptureFrame frame;
  while (reader.next(frame)) capture.frames.push_back(frame);
  return capture;
}

}  // namespace oris::importer
