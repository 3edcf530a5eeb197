// rcap-simulate (the demo's simulation stage): its outcomes are the nominal insertion of the drawn
// particles, reproducible from the seed whatever the thread count, and consistent with its summary;
// bad arguments fail with a message and leave nothing behind.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "planner/base/csv.h"
#include "planner/sim/belief.h"
#include "planner/sim/scenario.h"
#include "tests/support/shell.h"

namespace rcap {
namespace {

using testing::DirEntries;
using testing::FreshTempDir;
using testing::Shell;

std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The CSV rows after the units comment and the header, split at commas.
std::vector<std::vector<std::string>> Rows(const std::string& csv, std::vector<std::string>* header) {
  std::istringstream in(csv);
  std::string line;
  std::vector<std::vector<std::string>> rows;
  bool have_header = false;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> cells;
    std::stringstream ls(line);
    std::string cell;
    while (std::getline(ls, cell, ',')) cells.push_back(cell);
    if (!have_header) {
      *header = cells;
      have_header = true;
    } else {
      rows.push_back(cells);
    }
  }
  return rows;
}

std::size_t Column(const std::vector<std::string>& header, const std::string& name) {
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (header[i] == name) return i;
  }
  ADD_FAILURE() << "no column " << name;
  return 0;
}

std::string Simulate(const std::string& dir, const std::string& args) {
  const testing::ShellResult r = Shell(std::string(RCAP_SIMULATE_EXE) + " --scenario peg --out " + dir + " " + args);
  EXPECT_EQ(r.code, 0) << r.output;
  return r.output;
}

TEST(RcapSimulateTest, OutcomesAreTheDrawnParticlesAndAgreeWithTheSummary) {
  const std::string a = FreshTempDir("rcap_simulate_test", "a");
  const std::string out = Simulate(a + "/run", "--particles 12 --uncertainty offset --seed 7 --threads 2");
  EXPECT_EQ(DirEntries(a + "/run"), (std::set<std::string>{"outcomes.csv", "summary.txt"}));
  std::vector<std::string> header;
  const auto rows = Rows(Slurp(a + "/run/outcomes.csv"), &header);
  ASSERT_EQ(rows.size(), 12u);
  // The rows' parameters are the planner's own draws for (seed 7, grasp offset only).
  const Scenario s = LoadScenario("peg");
  const std::vector<ModelParams> drawn = DrawPlanningParams(s, 12, 7, Uncertainty::kGraspOffset);
  const std::size_t ox = Column(header, "offset_x_m"), oy = Column(header, "offset_y_m"),
                    mu = Column(header, "friction"), in_goal = Column(header, "in_goal"),
                    dist = Column(header, "goal_distance_m");
  int in = 0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    EXPECT_NEAR(std::stod(rows[i][ox]), drawn[i].offset_x_m, 1e-7) << "row " << i;
    EXPECT_NEAR(std::stod(rows[i][oy]), drawn[i].offset_y_m, 1e-7) << "row " << i;
    EXPECT_DOUBLE_EQ(std::stod(rows[i][mu]), 0.5) << "offset-only draws keep the nominal friction";
    // in_goal is the verdict on the distance: d < d* = 2 mm.
    EXPECT_EQ(rows[i][in_goal] == "1", std::stod(rows[i][dist]) < 0.002) << "row " << i;
    in += rows[i][in_goal] == "1";
  }
  // Offsets spread over +-2 mm against a 0.25 mm half-clearance: the hand-written insertion has no
  // search, so most particles miss the hole (the nominal ones all go in: the next test).
  EXPECT_LT(in, 6);
  const std::string summary = Slurp(a + "/run/summary.txt");
  EXPECT_NE(summary.find("in goal: " + std::to_string(in) + "/12"), std::string::npos) << summary;
  EXPECT_NE(out.find("in goal: " + std::to_string(in) + "/12"), std::string::npos) << out;
}

TEST(RcapSimulateTest, NominalParticlesAllInsertAndTheSameSeedGivesTheSameFileForAnyThreadCount) {
  const std::string d = FreshTempDir("rcap_simulate_test", "b");
  Simulate(d + "/nominal", "--particles 3 --uncertainty nominal");
  std::vector<std::string> header;
  for (const auto& row : Rows(Slurp(d + "/nominal/outcomes.csv"), &header)) {
    EXPECT_EQ(row[Column(header, "in_goal")], "1") << "the nominal insertion inserts the nominal peg";
  }
  Simulate(d + "/one", "--particles 6 --uncertainty all --seed 3 --threads 1");
  Simulate(d + "/two", "--particles 6 --uncertainty all --seed 3 --threads 2");
  Simulate(d + "/other", "--particles 6 --uncertainty all --seed 4 --threads 2");
  EXPECT_EQ(Slurp(d + "/one/outcomes.csv"), Slurp(d + "/two/outcomes.csv"));
  EXPECT_NE(Slurp(d + "/one/outcomes.csv"), Slurp(d + "/other/outcomes.csv"));
}

TEST(RcapSimulateTest, BadArgumentsFailClearlyAndWriteNothing) {
  const std::string d = FreshTempDir("rcap_simulate_test", "bad");
  struct Case {
    std::string args, message;
    int code;
  };
  const std::vector<Case> cases = {
      {"--uncertainty some", "--uncertainty must be nominal, offset or all, not 'some'", 2},
      {"--particles 0", "--particles must be in [1, 100000]", 2},
      {"--entry-height 2", "--entry-height", 2},
      {"--threads -1", "--threads", 2},
      {"--scenario /nonexistent/peg.ini", "/nonexistent/peg.ini", 1},
  };
  for (const Case& c : cases) {
    const testing::ShellResult r = Shell(std::string(RCAP_SIMULATE_EXE) + " --out " + d + "/run " + c.args);
    EXPECT_EQ(r.code, c.code) << c.args << ": " << r.output;
    EXPECT_NE(r.output.find(c.message), std::string::npos) << c.args << ": " << r.output;
    EXPECT_FALSE(std::filesystem::exists(d + "/run/outcomes.csv")) << c.args;
  }
}

}  // namespace
}  // namespace rcap
