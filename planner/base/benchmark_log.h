#pragma once
// OMPL's benchmark log format: the text file ompl::tools::Benchmark::saveResultsToStream writes and
// ompl_benchmark_statistics.py reads into SQLite for Planner Arena (OMPL's doc "The benchmark logfile
// format", OMPL 1.5.2). rcap-plan --benchmark-log and rcap-ompl-est write their runs in it, so rcap's
// planners and OMPL's can be put in one database (docs/PERFORMANCE.md).

#include <chrono>
#include <map>
#include <string>
#include <vector>

namespace rcap {

/// One planner's runs. Each run maps "property name TYPE" (TYPE one of BOOLEAN, INTEGER, REAL, ENUM,
/// STRING; the name may hold spaces, OMPL's convention) to its value as text; "" is a missing value
/// (NULL in the database). Runs may lack properties others have: the log lists the union, sorted.
struct BenchmarkPlanner {
  std::string name;                                 ///< one line, e.g. "rcap_est" or "control_EST"
  std::vector<std::pair<std::string, std::string>> common;  ///< "name = value" settings lines
  std::vector<std::map<std::string, std::string>> runs;
};

/// An experiment: the preamble, then its planners.
struct BenchmarkExperiment {
  std::string library = "rcap";   ///< the version line's library name (one token)
  std::string version;            ///< one token
  std::string name;               ///< one token (the database keeps the last word of the line)
  /// Experiment properties: "name TYPE" -> value (a number).
  std::map<std::string, std::string> properties;
  std::string host;
  std::string date;               ///< "%F %T", local time, as OMPL writes it
  std::string setup;              ///< multi-line; no line may start with "|>>>"
  std::string cpuinfo;            ///< multi-line, optional ("" writes none)
  std::string seed;               ///< one token
  double time_limit_s = 0.0;      ///< 0: no wall-time limit
  double memory_limit_mb = 0.0;   ///< 0: no memory limit
  int runs_per_planner = 0;
  double total_time_s = 0.0;
  std::vector<BenchmarkPlanner> planners;
};

/// OMPL's planner status enum (ompl::base::PlannerStatus::StatusType) and the names its log gives them.
enum class OmplStatus : int {
  kUnknown = 0, kInvalidStart, kInvalidGoal, kUnrecognizedGoalType, kTimeout, kApproximateSolution,
  kExactSolution, kCrash, kAbort, kCount
};
/// The log's "status|..." enum line's descriptions, in value order (as OMPL 1.5.2 writes them).
std::vector<std::string> OmplStatusNames();

/// The log text. Throws std::invalid_argument when a field would break the format (a name with
/// spaces or a newline, a property without a known type, a value with "; " or a newline).
std::string FormatBenchmarkLog(const BenchmarkExperiment& e);

/// A value for a REAL property: shortest round-trip text, "" for NaN or an infinity (no data).
std::string BenchmarkReal(double value);

/// This machine's host name ("UNKNOWN" if none), "%F %T" of a time point, and a short CPU
/// description from /proc/cpuinfo ("" if unreadable).
std::string BenchmarkHostName();
std::string BenchmarkDate(std::chrono::system_clock::time_point t);
std::string BenchmarkCpuInfo();

/// The process's resident memory (MB, /proc/self/statm; 0 if unreadable): the per-run "memory"
/// is its growth over the run, as OMPL's is the growth of the process's memory.
double ResidentMemoryMb();

}  // namespace rcap
