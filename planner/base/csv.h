#pragma once
// A small reader for the plain CSV files rcap takes as input (named conditions, trial logs):
// comma-separated, one header line, no quoting; blank lines and lines starting with '#' are
// comments. Every error names the file, the line and the column.

#include <string>
#include <vector>

namespace rcap {

struct CsvTable {
  std::string path;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;  ///< fields, trimmed of surrounding blanks
  std::vector<int> lines;                      ///< 1-based line number of each row

  /// Index of a header column; throws std::runtime_error "PATH: missing column 'NAME'".
  int Column(const std::string& name) const;
  /// Whether the header has a column.
  bool HasColumn(const std::string& name) const;
  /// "PATH:LINE: column 'NAME': " for messages about row `row`'s field in `column`.
  std::string Where(std::size_t row, int column) const;
  /// Field as a finite double; throws naming file, line and column.
  double Number(std::size_t row, int column) const;
};

/// Parses CSV text (`path` is used in messages). Throws std::runtime_error on an empty file, a
/// quote character, a row with a different number of fields than the header, an empty or
/// duplicate header name.
CsvTable ParseCsv(const std::string& text, const std::string& path);
/// Reads and parses a CSV file; throws if it cannot be read.
CsvTable ReadCsvFile(const std::string& path);

}  // namespace rcap
