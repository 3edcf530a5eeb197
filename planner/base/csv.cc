#include "planner/base/csv.h"

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

namespace rcap {
namespace {

std::string Trim(const std::string& s) {
  const std::size_t b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

std::vector<std::string> Split(const std::string& line) {
  std::vector<std::string> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    fields.push_back(Trim(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start)));
    if (comma == std::string::npos) return fields;
    start = comma + 1;
  }
}

}  // namespace

int CsvTable::Column(const std::string& name) const {
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (header[i] == name) return static_cast<int>(i);
  }
  throw std::runtime_error(path + ": missing column '" + name + "'");
}

bool CsvTable::HasColumn(const std::string& name) const {
  for (const std::string& h : header) {
    if (h == name) return true;
  }
  return false;
}

std::string CsvTable::Where(std::size_t row, int column) const {
  return path + ":" + std::to_string(lines.at(row)) + ": column '" + header.at(column) + "': ";
}

double CsvTable::Number(std::size_t row, int column) const {
  const std::string& text = rows.at(row).at(column);
  std::size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (text.empty() || used != text.size() || !std::isfinite(v)) {
    throw std::runtime_error(Where(row, column) + "'" + text + "' is not a finite number");
  }
  return v;
}

CsvTable ParseCsv(const std::string& text, const std::string& path) {
  CsvTable t;
  t.path = path;
  // A UTF-8 byte-order mark (spreadsheet exports) is not part of the first column's name. Other
  // encodings' marks are named as the cause instead of surfacing as "missing column".
  const bool utf8_bom = text.rfind("\xEF\xBB\xBF", 0) == 0;
  if (text.rfind("\xFF\xFE", 0) == 0 || text.rfind("\xFE\xFF", 0) == 0) {
    throw std::runtime_error(path + ":1: the file is UTF-16 (it starts with a UTF-16 byte-order mark); save it as "
                             "UTF-8 or ASCII");
  }
  std::istringstream in(utf8_bom ? text.substr(3) : text);
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    const std::string trimmed = Trim(line);
    if (trimmed.empty() || trimmed[0] == '#') continue;
    if (line.find('"') != std::string::npos) {
      throw std::runtime_error(path + ":" + std::to_string(number) + ": quoted fields are not supported");
    }
    std::vector<std::string> fields = Split(line);
    if (t.header.empty()) {
      std::set<std::string> seen;
      for (const std::string& h : fields) {
        if (h.empty()) throw std::runtime_error(path + ":" + std::to_string(number) + ": empty column name in the header");
        if (!seen.insert(h).second) throw std::runtime_error(path + ":" + std::to_string(number) + ": duplicate column '" + h + "'");
      }
      t.header = std::move(fields);
      continue;
    }
    if (fields.size() != t.header.size()) {
      throw std::runtime_error(path + ":" + std::to_string(number) + ": " + std::to_string(fields.size()) +
                               " fields, the header has " + std::to_string(t.header.size()));
    }
    t.rows.push_back(std::move(fields));
    t.lines.push_back(number);
  }
  if (t.header.empty()) throw std::runtime_error(path + ": empty CSV file (no header line)");
  return t;
}

CsvTable ReadCsvFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open file");
  std::ostringstream s;
  s << in.rdbuf();
  return ParseCsv(s.str(), path);
}

}  // namespace rcap
