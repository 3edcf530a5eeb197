// rcap-export's refusals: every case exits non-zero with a message naming the file, trajectory or
// option, and writes nothing (not even OUT.tmp); a refused export over an existing CSV keeps it.
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "planner/base/hash.h"
#include "planner/io/plan_file.h"
#include "tests/support/refusal.h"
#include "tests/support/shell.h"

namespace rcap {
namespace {

namespace fs = std::filesystem;
using testing::RefusalCase;
using testing::Shell;
using testing::ShellResult;

const std::string kExport = RCAP_EXPORT_EXE;

std::string Temp(const std::string& name) { return testing::TempPath("rcap_export_test", name); }

// Two trajectories of one EST run (solved in 300 iterations); trajectory 1 is then marked unsolved
// in a copy, so one file has a solved and an unsolved trajectory.
struct Files {
  std::string plans, mixed, text;
};
const Files& Inputs() {
  static const Files files = [] {
    Files f{Temp("plans.h5"), Temp("mixed.h5"), Temp("not_hdf5.h5")};
    const ShellResult r = Shell(std::string(RCAP_PLAN_EXE) + " --method est --seed 3 --trajectories 2 --time-budget 0 " +
                                "--max-iterations 300 --estimate 0 --shorten 0 --validation 0 --out " + f.plans);
    EXPECT_EQ(r.code, 0) << r.output;
    PlanFile p = ReadPlanFile(f.plans);
    EXPECT_EQ(p.plans.size(), 2u);
    EXPECT_TRUE(p.plans[0].solved() && p.plans[1].solved());
    p.plans[1].status = PlannerStatus::kTimeout;
    WritePlanFile(f.mixed, p.header, p.plans);
    std::ofstream(f.text) << "trajectory,q1\n0,0.5\n";
    return f;
  }();
  return files;
}

TEST(RcapExportTest, RefusalsNameTheCauseAndWriteNothing) {
  const Files& in = Inputs();
  const std::string other = Temp("other.h5");  // an HDF5 file that is not a plans file
  {
    h5::Node f = h5::CreateFile(other);
    f.SetAttr("format", std::string("rcap-outcomes"));
  }
  testing::ExpectRefusals("rcap_export_test", "refusals", {
      {kExport + " --plans " + Temp("missing.h5") + " --out ref.csv", 1, Temp("missing.h5") + ": cannot open file"},
      {kExport + " --plans " + in.text + " --out ref.csv", 1, in.text + ": not an HDF5 file"},
      {kExport + " --plans " + other + " --out ref.csv", 1, other + ": /: not an rcap plans file"},
      {kExport + " --plans " + in.plans + " --trajectory 2 --out ref.csv", 1, in.plans + ": no trajectory 2"},
      {kExport + " --plans " + in.plans + " --trajectory 123456789 --out ref.csv", 1, "no trajectory 123456789"},
      {kExport + " --plans " + in.plans + " --trajectory x --out ref.csv", 2, "trajectory"},
      {kExport + " --plans " + in.plans + " --trajectory -1 --out ref.csv", 2, "--trajectory must be >= 0, got -1"},
      {kExport + " --plans " + in.mixed + " --trajectory 1 --out ref.csv", 1,
       in.mixed + ": trajectory 1 is unsolved (timeout); pass --allow-unsolved to export it anyway"},
      {kExport + " --plans " + in.plans + " --out " + in.plans, 2,
       "--out " + in.plans + " is the same file as --plans " + in.plans + ": refusing to overwrite an input"},
      {kExport + " --plans " + in.plans + " --out " + in.text + "/ref.csv", 2,
       "--out " + in.text + "/ref.csv: " + in.text + " is not a directory"},
      {kExport + " --out ref.csv", 2, "plans"},
      {kExport + " --plans " + in.plans, 2, "out"},
  });
  // The solved trajectory of the mixed file exports; the unsolved one with --allow-unsolved.
  const std::string csv = Temp("ref.csv");
  ShellResult r = Shell(kExport + " --plans " + in.mixed + " --trajectory 0 --out " + csv);
  EXPECT_EQ(r.code, 0) << r.output;
  r = Shell(kExport + " --plans " + in.mixed + " --trajectory 1 --allow-unsolved --out " + csv);
  EXPECT_EQ(r.code, 0) << r.output;
}

// A refused export leaves an existing CSV at --out as it was.
TEST(RcapExportTest, ARefusedExportKeepsAnExistingOutput) {
  const Files& in = Inputs();
  const std::string csv = Temp("kept.csv");
  std::ofstream(csv) << "an earlier export\n";
  const std::string before = FileHash(csv);
  ShellResult r = Shell(kExport + " --plans " + in.plans + " --trajectory 7 --out " + csv);
  EXPECT_EQ(r.code, 1) << r.output;
  r = Shell(kExport + " --plans " + in.mixed + " --trajectory 1 --out " + csv);
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_EQ(FileHash(csv), before);
  EXPECT_FALSE(fs::exists(csv + ".tmp"));
}

}  // namespace
}  // namespace rcap
