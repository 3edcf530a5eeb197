// rcap-plan --benchmark-log: the runs in OMPL's benchmark log format. The log is read back by a parser
// written to OMPL's documented grammar ("The benchmark logfile format", OMPL 1.5.2's doc/markdown/
// benchmark.md) and by a re-implementation of ompl_benchmark_statistics.py's readBenchmarkLog, and
// compared with the plans file the same run wrote.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "planner/io/plan_file.h"
#include "tests/support/shell.h"

namespace rcap {
namespace {

namespace fs = std::filesystem;
using testing::DirEntries;
using testing::Shell;
using testing::ShellResult;

// ---- A parser for OMPL's benchmark log grammar (strict: any deviation throws) ----

struct LogPlanner {
  std::string name;
  std::vector<std::string> common;                                // "name = value"
  std::vector<std::pair<std::string, std::string>> properties;  // (name, TYPE)
  std::vector<std::vector<std::string>> runs;                     // values, in property order
  std::size_t Column(const std::string& property) const {
    for (std::size_t i = 0; i < properties.size(); ++i) {
      if (properties[i].first == property) return i;
    }
    throw std::runtime_error("no property " + property);
  }
};

struct Log {
  std::string library, version, experiment;
  std::map<std::string, std::string> experiment_properties;  // "name TYPE" -> value
  std::string host, date, setup, cpuinfo;
  long long seed = 0;
  double time_limit = 0, memory_limit = 0, total_time = 0;
  long long runs_per_planner = -1;
  std::vector<std::string> status_enum;
  std::vector<LogPlanner> planners;
};

class Lines {
 public:
  explicit Lines(const std::string& text) {
    std::size_t start = 0;
    while (start < text.size()) {
      const std::size_t end = text.find('\n', start);
      if (end == std::string::npos) throw std::runtime_error("the last line has no end of line");
      lines_.push_back(text.substr(start, end - start));
      start = end + 1;
    }
  }
  bool done() const { return next_ >= lines_.size(); }
  const std::string& Peek() const {
    if (done()) throw std::runtime_error("unexpected end of log");
    return lines_[next_];
  }
  std::string Next() {
    const std::string& l = Peek();
    ++next_;
    return l;
  }
  // "<prefix><rest>" -> rest
  std::string After(const std::string& prefix) {
    const std::string l = Next();
    if (l.rfind(prefix, 0) != 0) throw std::runtime_error("expected '" + prefix + "...', got '" + l + "'");
    return l.substr(prefix.size());
  }
  // "<number><suffix>" -> number text
  std::string Before(const std::string& suffix) {
    const std::string l = Next();
    if (l.size() <= suffix.size() || l.compare(l.size() - suffix.size(), suffix.size(), suffix) != 0) {
      throw std::runtime_error("expected '...'" + suffix + "', got '" + l + "'");
    }
    return l.substr(0, l.size() - suffix.size());
  }

 private:
  std::vector<std::string> lines_;
  std::size_t next_ = 0;
};

long long Int(const std::string& s) {
  std::size_t used = 0;
  const long long v = std::stoll(s, &used);
  if (used != s.size()) throw std::runtime_error("not an int: '" + s + "'");
  return v;
}
double Float(const std::string& s) {
  std::size_t used = 0;
  const double v = std::stod(s, &used);
  if (used != s.size()) throw std::runtime_error("not a float: '" + s + "'");
  return v;
}
bool OneWord(const std::string& s) { return !s.empty() && s.find(' ') == std::string::npos; }

std::string MultiLine(Lines& in) {
  in.After("<<<|");
  std::string value;
  while (in.Peek() != "|>>>") value += in.Next() + "\n";
  in.Next();
  return value;
}

Log ParseLog(const std::string& text) {
  Lines in(text);
  Log log;
  {  // version ::= library_name " version " version_number EOL
    const std::string l = in.Next();
    const std::size_t at = l.find(" version ");
    if (at == std::string::npos) throw std::runtime_error("no version line");
    log.library = l.substr(0, at);
    log.version = l.substr(at + 9);
    if (!OneWord(log.library) || !OneWord(log.version)) throw std::runtime_error("bad version line " + l);
  }
  log.experiment = in.After("Experiment ");
  if (!OneWord(log.experiment)) throw std::runtime_error("experiment name with spaces");
  const long long nprops = Int(in.Before(" experiment properties"));
  for (long long i = 0; i < nprops; ++i) {
    const std::string l = in.Next();
    const std::size_t eq = l.find(" = ");
    if (eq == std::string::npos) throw std::runtime_error("bad experiment property " + l);
    log.experiment_properties[l.substr(0, eq)] = l.substr(eq + 3);
  }
  log.host = in.After("Running on ");
  log.date = in.After("Starting at ");
  log.setup = MultiLine(in);
  if (in.Peek() == "<<<|") log.cpuinfo = MultiLine(in);
  log.seed = Int(in.Before(" is the random seed"));
  log.time_limit = Float(in.Before(" seconds per run"));
  log.memory_limit = Float(in.Before(" MB per run"));
  log.runs_per_planner = Int(in.Before(" runs per planner"));
  log.total_time = Float(in.Before(" seconds spent to collect the data"));
  std::string enums = in.Next();  // num " enum type" (OMPL writes "1 enum type")
  if (Int(enums.substr(0, enums.find(' '))) != 1 || enums.find(" enum type") == std::string::npos) {
    throw std::runtime_error("expected one enum type, got " + enums);
  }
  {
    std::stringstream e(in.Next());
    std::string item;
    std::getline(e, item, '|');
    if (item != "status") throw std::runtime_error("the enum is not status");
    while (std::getline(e, item, '|')) log.status_enum.push_back(item);
  }
  const long long nplanners = Int(in.Before(" planners"));
  for (long long p = 0; p < nplanners; ++p) {
    LogPlanner planner;
    planner.name = in.Next();
    const long long ncommon = Int(in.Before(" common properties"));
    for (long long i = 0; i < ncommon; ++i) {
      planner.common.push_back(in.Next());
      if (planner.common.back().find(" = ") == std::string::npos) throw std::runtime_error("bad common property");
    }
    const long long nrun = Int(in.Before(" properties for each run"));
    for (long long i = 0; i < nrun; ++i) {
      const std::string l = in.Next();
      const std::size_t space = l.rfind(' ');
      if (space == std::string::npos) throw std::runtime_error("property without a type: " + l);
      const std::string type = l.substr(space + 1);
      if (type != "BOOLEAN" && type != "INTEGER" && type != "REAL" && type != "ENUM") {
        throw std::runtime_error("unknown property type " + type);
      }
      planner.properties.emplace_back(l.substr(0, space), type);
    }
    const long long runs = Int(in.Before(" runs"));
    for (long long r = 0; r < runs; ++r) {
      const std::string l = in.Next();
      std::vector<std::string> values;
      std::size_t start = 0;
      while (start < l.size()) {  // run_measurement ::= data "; " | data "; " run_measurement
        const std::size_t end = l.find("; ", start);
        if (end == std::string::npos) throw std::runtime_error("a value not followed by '; ': " + l);
        values.push_back(l.substr(start, end - start));
        start = end + 2;
      }
      if (values.size() != planner.properties.size()) {
        throw std::runtime_error("run with " + std::to_string(values.size()) + " values for " +
                                 std::to_string(planner.properties.size()) + " properties");
      }
      for (std::size_t i = 0; i < values.size(); ++i) {  // data ::= num | "inf" | "nan" | ""
        if (!values[i].empty() && values[i] != "inf" && values[i] != "nan") Float(values[i]);
      }
      planner.runs.push_back(values);
    }
    if (in.Next() != ".") throw std::runtime_error("planner block not ended by '.'");
    log.planners.push_back(planner);
  }
  if (!in.done()) throw std::runtime_error("text after the last planner: " + in.Peek());
  return log;
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string Dir(const std::string& test) { return testing::FreshTempDir("rcap_plan_test", test); }

const std::string kPlan = std::string(RCAP_PLAN_EXE) +
                          " --method est --seed 3 --time-budget 0 --estimate 0 --shorten 0 --validation 0";

// Three EST trajectories with a budget that solves some and not others (a few seconds), once per process.
struct PlanRun {
  std::string dir, plans, log;
  ShellResult result;
};
const PlanRun& ThreeTrajectories() {
  static const PlanRun run = [] {
    PlanRun r;
    r.dir = Dir("three");
    r.plans = r.dir + "/plans.h5";
    r.log = r.dir + "/runs.log";
    r.result = Shell(kPlan + " --trajectories 3 --max-iterations 40 --out " + r.plans + " --benchmark-log " + r.log);
    return r;
  }();
  return run;
}

TEST(RcapPlanBenchmarkLogTest, LogFollowsOmplsGrammarAndMatchesThePlansFile) {
  const PlanRun& run = ThreeTrajectories();
  ASSERT_EQ(run.result.code, 0) << run.result.output;
  EXPECT_EQ(DirEntries(run.dir), (std::set<std::string>{"plans.h5", "runs.log"}));
  const PlanFile plans = ReadPlanFile(run.plans);
  ASSERT_EQ(plans.plans.size(), 3u);
  Log log;
  try {
    log = ParseLog(ReadText(run.log));
  } catch (const std::exception& e) {
    FAIL() << e.what() << "\n" << ReadText(run.log);
  }
  EXPECT_EQ(log.library, "rcap");
  EXPECT_EQ(log.experiment, "peg_est_N1");
  EXPECT_EQ(log.seed, 3);
  EXPECT_EQ(log.time_limit, 0.0);
  EXPECT_EQ(log.runs_per_planner, 3);
  EXPECT_EQ(log.experiment_properties.at("max_iterations INTEGER"), "40");
  EXPECT_EQ(log.experiment_properties.at("trajectories INTEGER"), "3");
  EXPECT_NE(log.setup.find("command line "), std::string::npos) << log.setup;
  EXPECT_GT(log.total_time, 0.0);
  // OMPL's PlannerStatus names, by value: rcap's statuses map to 1 (invalid start), 4 and 6.
  ASSERT_EQ(log.status_enum.size(), 9u);
  EXPECT_EQ(log.status_enum[4], "Timeout");
  EXPECT_EQ(log.status_enum[6], "Exact solution");
  ASSERT_EQ(log.planners.size(), 1u);
  const LogPlanner& p = log.planners[0];
  EXPECT_EQ(p.name, "rcap_est");
  // OMPL's per-run properties, with their types, and rcap's.
  const std::map<std::string, std::string> expected_types = {
      {"time", "REAL"},          {"memory", "REAL"},           {"status", "ENUM"},
      {"solved", "BOOLEAN"},     {"graph states", "INTEGER"},  {"graph motions", "INTEGER"},
      {"iterations", "INTEGER"}, {"particles", "INTEGER"},     {"particle steps", "INTEGER"},
      {"goal fraction", "REAL"}, {"rejected torque", "INTEGER"}, {"rejected ik failure", "INTEGER"},
      {"rejected penetration", "INTEGER"}, {"rejected contact force", "INTEGER"},
      {"rejected instability", "INTEGER"}, {"trajectory", "INTEGER"}};
  for (const auto& [name, type] : expected_types) {
    EXPECT_EQ(p.properties.at(p.Column(name)).second, type) << name;
  }
  for (std::size_t i = 1; i < p.properties.size(); ++i) EXPECT_LT(p.properties[i - 1], p.properties[i]);  // sorted
  ASSERT_EQ(p.runs.size(), plans.plans.size());
  int solved = 0;
  for (std::size_t i = 0; i < p.runs.size(); ++i) {
    const std::vector<std::string>& v = p.runs[i];
    const StoredPlan& plan = plans.plans[i];
    auto value = [&](const std::string& name) { return v.at(p.Column(name)); };
    EXPECT_EQ(Int(value("trajectory")), static_cast<long long>(plan.index));
    EXPECT_EQ(value("solved"), plan.solved() ? "1" : "0");
    EXPECT_EQ(Int(value("status")), plan.solved() ? 6 : 4);
    EXPECT_EQ(Int(value("iterations")), plan.metrics.iterations);
    EXPECT_EQ(Int(value("graph states")), plan.metrics.nodes);
    EXPECT_EQ(Int(value("graph motions")), plan.metrics.nodes - 1);
    EXPECT_EQ(Int(value("particles")), 1);
    EXPECT_EQ(Int(value("particle steps")), plan.metrics.simulated_steps);
    EXPECT_EQ(Float(value("goal fraction")), plan.metrics.goal_fraction);
    EXPECT_EQ(Float(value("time")), plan.metrics.wall_time_s);  // shortest round-trip text: exact
    EXPECT_EQ(Int(value("rejected penetration")), plan.metrics.rejected[static_cast<int>(Rejection::kPenetration)]);
    EXPECT_EQ(Int(value("rejected ik failure")), plan.metrics.rejected[static_cast<int>(Rejection::kIkFailure)]);
    long long rejected = 0;
    for (const auto& [name, type] : p.properties) {
      if (name.rfind("rejected ", 0) == 0) rejected += Int(value(name));
    }
    // Every iteration adds a node or is rejected for one reason; a solved run also adds its settle node
    // (an unconfirmed settle hold is neither a node nor an iteration).
    EXPECT_EQ(plan.metrics.nodes - 1 + rejected - (plan.solved() ? 1 : 0), plan.metrics.iterations) << i;
    EXPECT_EQ(value("solution segments").empty(), !plan.solved());
    solved += plan.solved();
  }
  EXPECT_GE(solved, 1) << "the budget should solve some of the three";
  EXPECT_LT(solved, 3) << "the budget should leave some of the three unsolved";
}

// The log loads into SQLite as OMPL's ompl_benchmark_statistics.py loads it (a re-implementation of
// its readBenchmarkLog), with one runs row per trajectory.
TEST(RcapPlanBenchmarkLogTest, LoadsWithOmplBenchmarkStatisticsReader) {
  const PlanRun& run = ThreeTrajectories();
  ASSERT_EQ(run.result.code, 0) << run.result.output;
  const PlanFile plans = ReadPlanFile(run.plans);
  const ShellResult r =
      Shell(std::string("/usr/bin/python3 ") + RCAP_SOURCE_DIR + "/tests/planner/apps/ompl_read_benchmark_log.py " + run.log);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("experiment peg_est_N1 3 rcap "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("enum status 6 Exact solution"), std::string::npos) << r.output;
  std::vector<std::string> rows;
  std::istringstream lines(r.output);
  for (std::string l; std::getline(lines, l);) {
    if (l.rfind("run rcap_est ", 0) == 0) rows.push_back(l + " ");
  }
  ASSERT_EQ(rows.size(), plans.plans.size()) << r.output;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const StoredPlan& plan = plans.plans[i];
    EXPECT_NE(rows[i].find(" trajectory=" + std::to_string(plan.index) + " "), std::string::npos) << rows[i];
    EXPECT_NE(rows[i].find(std::string(" solved=") + (plan.solved() ? "1" : "0") + " "), std::string::npos) << rows[i];
    EXPECT_NE(rows[i].find(" iterations=" + std::to_string(plan.metrics.iterations) + " "), std::string::npos) << rows[i];
    EXPECT_NE(rows[i].find(" graph_states=" + std::to_string(plan.metrics.nodes) + " "), std::string::npos) << rows[i];
    EXPECT_NE(rows[i].find(" particle_steps=" + std::to_string(plan.metrics.simulated_steps) + " "), std::string::npos)
        << rows[i];
    EXPECT_NE(rows[i].find(" status=" + std::string(plan.solved() ? "6" : "4") + " "), std::string::npos) << rows[i];
  }
}

// The log is an extra output: the plans file is the same with and without it.
TEST(RcapPlanBenchmarkLogTest, PlansFileIsTheSameWithTheLog) {
  const PlanRun& run = ThreeTrajectories();
  ASSERT_EQ(run.result.code, 0) << run.result.output;
  const std::string plain = Dir("plain") + "/plans.h5";
  ShellResult r = Shell(kPlan + " --trajectories 3 --max-iterations 40 --out " + plain);
  ASSERT_EQ(r.code, 0) << r.output;
  r = Shell(std::string("/usr/bin/python3 ") + RCAP_SOURCE_DIR + "/reports/h5_compare.py " + plain + " " + run.plans);
  EXPECT_EQ(r.code, 0) << r.output;
}

// Bad paths are refused before any planning, naming the option; nothing is written.
TEST(RcapPlanBenchmarkLogTest, BadLogPathsAreRefused) {
  const std::string dir = Dir("bad");
  const std::string plans = dir + "/plans.h5";
  {
    std::ofstream(dir + "/afile") << "x";
  }
  struct Case {
    std::string log, message;
  };
  const std::vector<Case> cases = {
      {plans, "--benchmark-log " + plans + " is the same file as --out " + plans},
      {dir + "/afile/runs.log", "--benchmark-log " + dir + "/afile/runs.log: " + dir + "/afile is not a directory"},
      {dir, "--benchmark-log " + dir + ": is a directory, not a file"},
      {"", "--benchmark-log: the output path is empty"}};
  for (const Case& c : cases) {
    const ShellResult r = Shell(kPlan + " --max-iterations 50 --out " + plans + " --benchmark-log '" + c.log + "'");
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find(c.message), std::string::npos) << r.output;
    EXPECT_EQ(DirEntries(dir), (std::set<std::string>{"afile"})) << c.log;
  }
  // The config file is an input too.
  const std::string config = dir + "/plan.ini";
  { std::ofstream(config) << "method = est\n"; }
  const ShellResult r = Shell(kPlan + " --max-iterations 50 --config " + config + " --out " + plans +
                              " --benchmark-log " + config);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("is the same file as --config"), std::string::npos) << r.output;
  EXPECT_EQ(ReadText(config), "method = est\n");
}

}  // namespace
}  // namespace rcap
