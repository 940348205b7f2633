#pragma once
/// @file
/// CSV cells and rows per RFC 4180: a cell holding a comma, a double quote, a
/// carriage return or a line feed is enclosed in double quotes, its quotes
/// doubled; every other cell is written as it is. Every table formica writes
/// goes through these, so a name or a failure reason never shifts the columns.

#include <string>
#include <string_view>
#include <vector>

namespace formica {

/// One cell, quoted where RFC 4180 needs it.
inline std::string CsvCell(std::string_view text) {
  if (text.find_first_of(",\"\r\n") == std::string_view::npos) return std::string(text);
  std::string out = "\"";
  for (char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

/// Cells joined by commas, each quoted where needed, ending in "\n".
inline std::string CsvRow(const std::vector<std::string>& cells) {
  std::string out;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    if (i) out += ',';
    out += CsvCell(cells[i]);
  }
  return out + "\n";
}

/// Splits one CSV record (RFC 4180, quoted cells; no line breaks inside cells)
/// into its cells; the inverse of CsvRow without its "\n".
inline std::vector<std::string> CsvSplit(std::string_view line) {
  std::vector<std::string> cells(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        cells.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        cells.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      cells.emplace_back();
    } else {
      cells.back() += c;
    }
  }
  return cells;
}

}  // namespace formica
