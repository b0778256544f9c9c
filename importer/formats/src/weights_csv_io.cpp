// Weights CSVs (spec/formats.md).
#include "oris/importer/formats/weights_csv_io.h"

#include <charconv>
#include <cmath>
#include <map>
#include <vector>

#include "oris/importer/core/atomic_file.h"
#include "oris/importer/core/input_error.h"

namespace oris::importer {

namespace {

std::string location(size_t line) {
  return "line " + std::to_string(line);
}
std::string location(size_t line, const std::string& column) {
  return location(line) + ", column " + column;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> split_fields(std::string_view line) {
  std::vector<std::string_view> fields;
  size_t start = 0;
  while (true) {
    const size_t comma = line.find(',', start);
    fields.push_back(
        trim(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return fields;
}

std::string quoted(std::string_view s) {
  std::string q(s.substr(0, 40));
  return "\"" + q + (s.size() > 40 ? "...\"" : "\"");
}

int parse_frame(std::string_view field, const std::string& file, const std::string& where) {
  if (!field.empty() && field.front() == '+') field.remove_prefix(1);
  int value = 0;
  const auto [end, ec] = std::from_chars(field.data(), field.data() + field.size(), value);
  if (field.empty() || ec != std::errc() || end != field.data() + field.size())
    throw InputError(file, where, "expected an integer frame number, got " + quoted(field));
  return value;
}

double parse_number(std::string_view field, const std::string& file, const std::string& where) {
  const std::string_view original = field;
  if (field.empty()) throw InputError(file, where, "expected a number, got an empty field");
  if (field.front() == '+') field.remove_prefix(1);
  double value = 0.0;
  const auto [end, ec] = std::from_chars(field.data(), field.data() + field.size(), value);
  if (ec == std::errc::result_out_of_range)
    throw InputError(file, where, "expected a finite number a double can hold, got " + quoted(original));
  if (ec != std::errc() || end != field.data() + field.size())
    throw InputError(file, where, "expected a number, got " + quoted(original));
  if (!std::isfinite(value)) throw InputError(file, where, "expected a finite number, got " + quoted(original));
  return value;
}

void check_names(const std::vector<std::string>& names, const std::string& file, size_t line) {
  if (names.empty()) throw InputError(file, location(line), "expected at least one weight column after frame");
  std::map<std::string, size_t> seen;
  for (size_t c = 0; c < names.size(); ++c) {
    const std::string where = location(line, std::to_string(c + 2));
    if (names[c].empty()) throw InputError(file, where, "expected a column name, got an empty field");
    if (names[c].find_first_of(",\r\n\"") != std::string::npos || trim(names[c]) != names[c])
      throw InputError(file, location(line, names[c]),
                       "expected a column name without commas, quotes, line breaks or edge spaces");
    if (names[c] == "frame")
      throw InputError(file, location(line, names[c]), "expected \"frame\" only as the first column");
    if (auto [it, inserted] = seen.emplace(names[c], c); !inserted)
      throw InputError(file, location(line, names[c]),
                       "expected unique column names, duplicate column \"" + names[c] + "\" (also column " +
                           std::to_string(it->second + 2) + ")");
  }
}

}  // namespace

WeightsTable parse_weights_csv(std::string_view text, const std::string& path_for_errors) {
  const std::string& file = path_for_errors;
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);  // UTF-8 byte order mark

  WeightsTable table;
  std::vector<double> values;  // row-major
  bool have_header = false;
  size_t line_number = 0;
  size_t start = 0;
  while (start < text.size()) {
    const size_t newline = text.find('\n', start);
    const std::string_view line =
        text.substr(start, newline == std::string_view::npos ? std::string_view::npos : newline - start);
    start = newline == std::string_view::npos ? text.size() : newline + 1;
    ++line_number;
    if (trim(line).empty()) continue;
    const std::vector<std::string_view> fields = split_fields(line);

    if (!have_header) {
      if (fields[0] != "frame")
        throw InputError(file, location(line_number, "1"),
                         "expected a header starting with \"frame\", got " + quoted(fields[0]));
      for (size_t c = 1; c < fields.size(); ++c) table.names.emplace_back(fields[c]);
      check_names(table.names, file, line_number);
      have_header = true;
      continue;
    }

    if (fields.size() != table.names.size() + 1)
      throw InputError(file, location(line_number),
                       "expected " + std::to_string(table.names.size() + 1) + " fields (frame and " +
                           std::to_string(table.names.size()) + " weights), got " + std::to_string(fields.size()));
    const int frame = parse_frame(fields[0], file, location(line_number, "frame"));
    if (!table.frames.empty() && frame <= table.frames.back())
      throw InputError(file, location(line_number, "frame"),
                       "expected frames in strictly increasing order, got frame " + std::to_string(frame) +
                           " after frame " + std::to_string(table.frames.back()));
    table.frames.push_back(frame);
    for (size_t c = 0; c < table.names.size(); ++c)
      values.push_back(parse_number(fields[c + 1], file, location(line_number, table.names[c])));
  }
  if (!have_header)
    throw InputError(file, location(1), "expected a header `frame,<shape names...>`, the file is empty");
  if (table.frames.empty()) throw InputError(file, location(line_number + 1), "expected at least one row of weights");

  const auto rows = static_cast<Eigen::Index>(table.frames.size()),
             cols = static_cast<Eigen::Index>(table.names.size());
  table.values = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(values.data(),
                                                                                                          rows, cols);
  return table;
}

WeightsTable read_weights_csv(const std::string& path) {
  return parse_weights_csv(read_file(path), path);
}

void validate_weights_table(const WeightsTable& table, const std::string& file) {
  check_names(table.names, file, 1);
  if (table.frames.empty()) throw InputError(file, location(2), "expected at least one row of weights");
  if (table.values.rows() != static_cast<Eigen::Index>(table.frames.size()) ||
      table.values.cols() != static_cast<Eigen::Index>(table.names.size()))
    throw InputError(file, "values",
                     "expected " + std::to_string(table.frames.size()) + " x " + std::to_string(table.names.size()) +
                         " values (frames x names), got " + std::to_string(table.values.rows()) + " x " +
                         std::to_string(table.values.cols()));
  for (size_t r = 0; r < table.frames.size(); ++r) {
    if (r > 0 && table.frames[r] <= table.frames[r - 1])
      throw InputError(file, location(r + 2, "frame"),
                       "expected frames in strictly increasing order, got frame " + std::to_string(table.frames[r]) +
                           " after frame " + std::to_string(table.frames[r - 1]));
    for (size_t c = 0; c < table.names.size(); ++c)
      if (!std::isfinite(table.values(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c))))
        throw InputError(file, location(r + 2, table.names[c]), "expected a finite number");
  }
}

std::string format_weights_csv(const WeightsTable& table) {
  validate_weights_table(table, "(weights table being written)");
  std::string out = "frame";
  for (const std::string& name : table.names) out += "," + name;
  out += "\n";
  char buf[64];
  for (size_t r = 0; r < table.frames.size(); ++r) {
    out += std::to_string(table.frames[r]);
    for (size_t c = 0; c < table.names.size(); ++c) {
      // Shortest text that reads back to the same double.
      const auto [end, ec] = std::to_chars(buf, buf + sizeof buf,
                                           table.values(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)));
      (void)ec;  // 64 characters always suffice for a double
      out += ',';
      out.append(buf, end);
    }
    out += '\n';
  }
  return out;
}

void write_weights_csv(const WeightsTable& table, const std::string& path) {
  write_file_atomically(path, format_for_file(path, [&] { return format_weights_csv(table); }));
}

}  // namespace oris::importer
