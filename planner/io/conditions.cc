#include "planner/io/conditions.h"

#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "planner/base/csv.h"

namespace rcap {

std::vector<Condition> ParseConditions(const std::string& text, const std::string& path, const FrictionBounds& bounds) {
  const CsvTable t = ParseCsv(text, path);
  const int name = t.Column("condition"), friction = t.Column("friction");
  const int note = t.HasColumn("note") ? t.Column("note") : -1;
  std::vector<Condition> out;
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    Condition c;
    c.name = t.rows[i][name];
    if (c.name.empty()) throw std::runtime_error(t.Where(i, name) + "empty condition name");
    for (const Condition& other : out) {
      if (other.name == c.name) throw std::runtime_error(t.Where(i, name) + "duplicate condition '" + c.name + "'");
    }
    c.friction = t.Number(i, friction);
    if (!(c.friction > 0.0)) throw std::runtime_error(t.Where(i, friction) + "friction must be > 0");
    if (!(c.friction >= bounds.min && c.friction <= bounds.max)) {
      throw std::runtime_error(t.Where(i, friction) + std::to_string(c.friction) + " is outside " + bounds.what + " [" +
                               std::to_string(bounds.min) + ", " + std::to_string(bounds.max) + "]");
    }
    if (note >= 0) c.note = t.rows[i][note];
    out.push_back(c);
  }
  if (out.empty()) throw std::runtime_error(path + ": no conditions (expected rows of condition,friction)");
  return out;
}

std::vector<Condition> ReadConditionsFile(const std::string& path, const FrictionBounds& bounds) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open file");
  std::ostringstream text;
  text << in.rdbuf();
  return ParseConditions(text.str(), path, bounds);
}

std::string FormatConditions(const std::vector<Condition>& conditions) {
  std::string out = "condition,friction,note\n";
  for (const Condition& c : conditions) {
    char v[64];
    std::snprintf(v, sizeof(v), "%.17g", c.friction);
    out += c.name + "," + v + "," + c.note + "\n";
  }
  return out;
}

}  // namespace rcap
