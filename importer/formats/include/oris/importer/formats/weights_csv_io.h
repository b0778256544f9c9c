// Reading and writing weights CSVs (spec/formats.md): header `frame,<shape names...>`, then one row per
// frame: an integer frame number and one number per shape. Frames strictly increasing. Errors:
// InputError naming the file, line and column; writing is atomic. Pure functions.
#pragma once

#include <string>
#include <string_view>

#include "oris/importer/formats/weights_table.h"

namespace oris::importer {

// Throws InputError naming the file, the line (1-based, the header is line 1) and the column:
// a header not starting with `frame`, empty or duplicate column names, a row with the wrong number
// of fields, a non-numeric or non-finite cell, frames not strictly increasing, no rows.
// Accepts CRLF line ends, a UTF-8 byte order mark, blank lines and spaces around fields.
WeightsTable read_weights_csv(const std::string& path);
WeightsTable parse_weights_csv(std::string_view text, const std::string& path_for_errors);

// The checks of the reader on an in-memory table (sizes agree, names usable as CSV columns, ...);
// row r is reported as line r + 2, where the writer puts it.
void validate_weights_table(const WeightsTable& table, const std::string& path_for_errors);

// Writes the table atomically; numbers print as the shortest text that reads back bit-exact.
void write_weights_csv(const WeightsTable& table, const std::string& path);
std::string format_weights_csv(const WeightsTable& table);

}  // namespace oris::importer
