#include "planner/base/benchmark_log.h"

#include <unistd.h>

#include <cctype>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <iomanip>
#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace rcap {
namespace {

void RequireToken(const std::string& what, const std::string& s) {
  if (s.empty() || s.find_first_of(" \t\r\n") != std::string::npos) {
    throw std::invalid_argument("benchmark log: " + what + " '" + s + "' must be one word");
  }
}

void RequireLine(const std::string& what, const std::string& s) {
  if (s.empty() || s.find_first_of("\r\n") != std::string::npos) {
    throw std::invalid_argument("benchmark log: " + what + " must be one non-empty line");
  }
}

void RequireTyped(const std::string& what, const std::string& key) {
  static const std::set<std::string> kTypes = {"BOOLEAN", "INTEGER", "REAL", "ENUM", "STRING"};
  RequireLine(what, key);
  const std::size_t space = key.rfind(' ');
  if (space == std::string::npos || space == 0 || !kTypes.count(key.substr(space + 1))) {
    throw std::invalid_argument("benchmark log: " + what + " '" + key +
                                "' must be 'name TYPE' with TYPE BOOLEAN, INTEGER, REAL, ENUM or STRING");
  }
  // The database's column is the name's words joined by '_': SQL identifiers (letters, digits, '_').
  for (char c : key.substr(0, space)) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == ' ')) {
      throw std::invalid_argument("benchmark log: " + what + " '" + key + "' may hold only letters, digits, '_' and spaces");
    }
  }
}

void RequireMultiline(const std::string& what, const std::string& s) {
  std::istringstream in(s);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("|>>>", 0) == 0) throw std::invalid_argument("benchmark log: a line of the " + what + " starts with |>>>");
  }
}

// The shortest text that reads back as the same double (at most max_digits10 digits).
std::string Number(double v) {
  std::string text;
  for (int digits = 1; digits <= std::numeric_limits<double>::max_digits10; ++digits) {
    std::ostringstream o;
    o << std::setprecision(digits) << v;
    text = o.str();
    if (std::stod(text) == v) break;
  }
  return text;
}

void WriteMultiline(std::ostream& out, const std::string& s) {
  out << "<<<|\n" << s;
  if (!s.empty() && s.back() != '\n') out << '\n';
  out << "|>>>\n";
}

}  // namespace

std::vector<std::string> OmplStatusNames() {
  // ompl::base::PlannerStatus::asString() for UNKNOWN .. ABORT (1.5.2 names ABORT "Unknown status").
  return {"Unknown status", "Invalid start", "Invalid goal", "Unrecognized goal type", "Timeout",
          "Approximate solution", "Exact solution", "Crash", "Unknown status"};
}

std::string BenchmarkReal(double value) { return std::isfinite(value) ? Number(value) : std::string(); }

std::string FormatBenchmarkLog(const BenchmarkExperiment& e) {
  RequireToken("library name", e.library);
  RequireToken("version", e.version);
  RequireToken("experiment name", e.name);
  RequireToken("host name", e.host);
  RequireLine("date", e.date);
  RequireToken("random seed", e.seed);
  RequireMultiline("setup", e.setup);
  RequireMultiline("cpu info", e.cpuinfo);
  if (e.planners.empty()) throw std::invalid_argument("benchmark log: no planners");
  std::ostringstream out;
  out << e.library << " version " << e.version << "\n";
  out << "Experiment " << e.name << "\n";
  out << e.properties.size() << " experiment properties\n";
  for (const auto& [key, value] : e.properties) {
    RequireTyped("experiment property", key);
    RequireToken("experiment property " + key, value);
    out << key << " = " << value << "\n";
  }
  out << "Running on " << e.host << "\n";
  out << "Starting at " << e.date << "\n";
  WriteMultiline(out, e.setup);
  if (!e.cpuinfo.empty()) WriteMultiline(out, e.cpuinfo);
  out << e.seed << " is the random seed\n";
  out << Number(e.time_limit_s) << " seconds per run\n";
  out << Number(e.memory_limit_mb) << " MB per run\n";
  out << e.runs_per_planner << " runs per planner\n";
  out << Number(e.total_time_s) << " seconds spent to collect the data\n";
  out << "1 enum type\nstatus";
  for (const std::string& s : OmplStatusNames()) out << '|' << s;
  out << "\n";
  out << e.planners.size() << " planners\n";
  for (const BenchmarkPlanner& p : e.planners) {
    RequireToken("planner name", p.name);
    out << p.name << "\n";
    out << p.common.size() << " common properties\n";
    for (const auto& [key, value] : p.common) {
      RequireLine("common property", key + value);
      out << key << " = " << value << "\n";
    }
    std::set<std::string> keys;  // the union of the runs' properties, sorted (as OMPL writes them)
    for (const auto& run : p.runs) {
      for (const auto& [key, value] : run) {
        RequireTyped("run property", key);
        if (value.find("; ") != std::string::npos || value.find_first_of("\r\n") != std::string::npos) {
          throw std::invalid_argument("benchmark log: the value of run property '" + key + "' holds '; ' or a newline");
        }
        keys.insert(key);
      }
    }
    out << keys.size() << " properties for each run\n";
    for (const std::string& key : keys) out << key << "\n";
    out << p.runs.size() << " runs\n";
    for (const auto& run : p.runs) {
      for (const std::string& key : keys) {
        const auto it = run.find(key);
        if (it != run.end()) out << it->second;
        out << "; ";
      }
      out << "\n";
    }
    out << ".\n";
  }
  return out.str();
}

std::string BenchmarkHostName() {
  char buf[256] = {};
  if (gethostname(buf, sizeof(buf) - 1) != 0 || buf[0] == '\0') return "UNKNOWN";
  std::string host(buf);
  for (char& c : host) {
    if (c == ' ' || c == '\t') c = '_';
  }
  return host;
}

std::string BenchmarkDate(std::chrono::system_clock::time_point t) {
  const std::time_t tt = std::chrono::system_clock::to_time_t(t);
  std::tm tm{};
  localtime_r(&tt, &tm);
  std::ostringstream o;
  o << std::put_time(&tm, "%F %T");
  return o.str();
}

std::string BenchmarkCpuInfo() {
  std::ifstream in("/proc/cpuinfo");
  std::string model;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("model name", 0) == 0) {
      const std::size_t colon = line.find(':');
      if (colon != std::string::npos) model = line.substr(colon + 1);
      while (!model.empty() && model.front() == ' ') model.erase(0, 1);
      break;
    }
  }
  if (model.empty()) return "";
  return model + "\n" + std::to_string(std::thread::hardware_concurrency()) + " hardware threads\n";
}

double ResidentMemoryMb() {
  std::ifstream in("/proc/self/statm");
  long long size = 0, resident = 0;
  if (!(in >> size >> resident)) return 0.0;
  return static_cast<double>(resident) * static_cast<double>(sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
}

}  // namespace rcap
