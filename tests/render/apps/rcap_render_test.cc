// rcap-render: a rendering with its videos, a recorded execution re-created, traces, and bad input
// refused with a message naming the file or option and no output left behind.
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <gtest/gtest.h>

#include "planner/base/cli.h"
#include "planner/io/h5.h"
#include "planner/io/outcome_file.h"
#include "planner/io/plan_file.h"
#include "tests/support/mujoco_guard.h"
#include "tests/support/shell.h"

namespace rcap {
namespace {

namespace fs = std::filesystem;
using testing::Shell;
using testing::ShellResult;

std::string Temp(const std::string& name) { return testing::TempPath("rcap_render_test", name); }
std::string Render(const std::string& args) { return std::string(RCAP_RENDER_EXE) + " " + args; }

std::string PlanFile(const std::string& name, int max_iterations, const std::string& extra = "") {
  const std::string path = Temp(name);
  fs::remove(path);
  const ShellResult r = Shell(std::string(RCAP_PLAN_EXE) + " --method est --particles 1 --seed 3 --trajectories 1 " +
                              "--validation 0 --estimate 0 --shorten 0 --time-budget 0 --max-iterations " +
                              std::to_string(max_iterations) + extra + " --out " + path);
  EXPECT_EQ(r.code, 0) << r.output;
  return path;
}

std::map<std::string, std::string> ReadInfo(const std::string& path) {
  std::map<std::string, std::string> info;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    const auto colon = line.find(": ");
    if (colon != std::string::npos) info[line.substr(0, colon)] = line.substr(colon + 2);
  }
  return info;
}

class RenderCliTest : public testing::MujocoTest {};

TEST_F(RenderCliTest, RendersAPlanAndReCreatesARecordedExecution) {
  const std::string plans = PlanFile("plans.h5", 2500);
  const std::string out = testing::FreshTempDir("rcap_render_test", "parent") + "/video";
  ShellResult r = Shell(Render("--plans " + plans + " --friction 0.2 --offset 0.3,-0.2 --fps 4 --size 160x120 --out " + out));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("[rcap-render] frame "), std::string::npos) << "a progress line";
  for (const char* f : {"render.txt", "frames.csv", "video.mp4", "video.gif", "frames/frame_00000.png"}) {
    EXPECT_GT(fs::file_size(out + "/" + f), 0u) << f;
  }
  EXPECT_FALSE(fs::exists(out + ".tmp"));
  std::map<std::string, std::string> info = ReadInfo(out + "/render.txt");
  EXPECT_EQ(info["friction"], "0.20000000000000001");
  EXPECT_EQ(info["offset_x_mm"], "0.300000");
  EXPECT_EQ(info["size"], "160x120");
  // An existing output is replaced only when asked.
  r = Shell(Render("--plans " + plans + " --fps 2 --size 160x120 --no-video --out " + out));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("--out " + out + " exists"), std::string::npos) << r.output;
  r = Shell(Render("--plans " + plans + " --fps 2 --size 160x120 --no-video --overwrite --out " + out));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_FALSE(fs::exists(out + "/video.mp4")) << "replaced, not merged";

  // Re-create recorded executions: the rendering's verdict and goal distance are the row's.
  const std::string outcomes = Temp("outcomes.h5");
  fs::remove(outcomes);
  r = Shell(std::string(RCAP_EVALUATE_EXE) + " --plans " + plans + " --vary friction --executions 3 --seed 5 --out " + outcomes);
  ASSERT_EQ(r.code, 0) << r.output;
  const OutcomeTable table = ReadOutcomeFile(outcomes);
  for (int e : {0, 2}) {
    const std::string dir = out + std::to_string(e);
    r = Shell(Render("--outcomes " + outcomes + " --execution " + std::to_string(e) + " --fps 2 --size 160x120 --no-video --out " + dir));
    ASSERT_EQ(r.code, 0) << r.output;
    info = ReadInfo(dir + "/render.txt");
    const ExecutionOutcome& o = table.rows[e];
    char friction[64];
    std::snprintf(friction, sizeof(friction), "%.17g", o.params.friction);
    EXPECT_EQ(info["friction"], friction);
    EXPECT_EQ(info["success"], o.success ? "1" : "0");
    EXPECT_EQ(info["failure"], FailureName(o.failure));
    EXPECT_EQ(info["execution"], std::to_string(e));
  }
  // The row fixes the parameters.
  r = Shell(Render("--outcomes " + outcomes + " --execution 0 --friction 0.3 --out " + out + "x"));
  EXPECT_EQ(r.code, 2) << r.output;

  // Traces: the belief particle through the plan and two replays at the friction extremes.
  const std::string trace = Temp("trace.csv");
  r = Shell(Render("--plans " + plans + " --trace " + trace + " --trace-every 10"));
  ASSERT_EQ(r.code, 0) << r.output;
  std::ifstream in(trace);
  std::string header, line;
  std::getline(in, header);
  EXPECT_EQ(header, "plan,kind,id,friction,offset_x_mm,offset_y_mm,success,failure,time_s,tip_x_mm,tip_y_mm,tip_z_mm");
  int particle = 0, replay = 0;
  while (std::getline(in, line)) {
    particle += line.find(",particle,") != std::string::npos;
    replay += line.find(",replay,") != std::string::npos;
  }
  EXPECT_GT(particle, 10);
  EXPECT_GT(replay, 2 * 10);
}

// A recorded execution is re-created as it was replayed: open loop when rcap-evaluate --execution
// open-loop replayed goal-held plans, and held to the plan's end when the outcomes' scenario said so
// (rcap-evaluate --scenario with goal.end_when_held = false). An outcomes file replayed with another
// INI than the scenario's own is refused naming it, and so is a --scenario whose ending differs.
TEST_F(RenderCliTest, ReCreatesAnExecutionAsItWasReplayed) {
  const std::string plans = PlanFile("replayed.h5", 2500);
  ASSERT_EQ(ReadPlanFile(plans).header.execution, "goal-held") << "peg.ini's default";
  const std::string dir = testing::FreshTempDir("rcap_render_test", "replayed");
  // A copy of the scenario whose goal-held executions are held to the plan's end.
  fs::create_directories(dir + "/scenarios");
  fs::copy(std::string(RCAP_TEST_DATA_DIR) + "/scenarios/peg", dir + "/scenarios/peg", fs::copy_options::recursive);
  fs::copy(std::string(RCAP_TEST_DATA_DIR) + "/robots", dir + "/robots", fs::copy_options::recursive);
  const std::string copy = dir + "/scenarios/peg";
  {
    std::stringstream ini;
    ini << std::ifstream(copy + "/peg.ini").rdbuf();
    std::string text = ini.str();
    const std::size_t at = text.find("\nhold = true\n");
    ASSERT_NE(at, std::string::npos);
    text.insert(at + 13, "end_when_held = false\n");
    std::ofstream(copy + "/peg.ini") << text;
  }
  const std::string common = std::string(RCAP_EVALUATE_EXE) + " --plans " + plans + " --vary friction --executions 16 --seed 5 ";
  const std::string held = dir + "/held.h5", open = dir + "/open.h5", to_end = dir + "/to_end.h5";
  ASSERT_EQ(Shell(common + "--out " + held).code, 0);
  ASSERT_EQ(Shell(common + "--execution open-loop --out " + open).code, 0);
  ASSERT_EQ(Shell(common + "--scenario " + copy + " --out " + to_end).code, 0);
  const OutcomeTable h = ReadOutcomeFile(held), o = ReadOutcomeFile(open), t = ReadOutcomeFile(to_end);
  ASSERT_EQ(o.header.execution, "open-loop");
  ASSERT_EQ(t.header.ends_at_insertion, 0);
  // A row whose record differs between the three ways of replaying it (one that inserted).
  int e = -1;
  for (std::size_t i = 0; i < h.rows.size() && e < 0; ++i) {
    if (h.rows[i].success && h.rows[i].goal_distance_m != o.rows[i].goal_distance_m &&
        h.rows[i].goal_distance_m != t.rows[i].goal_distance_m) {
      e = static_cast<int>(i);
    }
  }
  ASSERT_GE(e, 0) << "the check needs an execution that inserted";
  auto render = [&](const std::string& outcomes, const std::string& extra, const std::string& name) {
    return Shell(Render("--outcomes " + outcomes + " --execution " + std::to_string(e) + extra +
                        " --fps 2 --size 96x72 --no-video --out " + dir + "/" + name));
  };
  auto expect_row = [&](const std::string& name, const ExecutionOutcome& row, const char* mode, const char* ends) {
    const std::map<std::string, std::string> info = ReadInfo(dir + "/" + name + "/render.txt");
    EXPECT_EQ(info.at("execution_mode"), mode) << name;
    EXPECT_EQ(info.at("ends_at_insertion"), ends) << name;
    EXPECT_EQ(info.at("success"), row.success ? "1" : "0") << name;
    EXPECT_EQ(info.at("goal_distance_mm"), rcap::cli::Format("%.6f", 1e3 * row.goal_distance_m)) << name;
  };
  ShellResult r = render(held, "", "held");
  ASSERT_EQ(r.code, 0) << r.output;
  expect_row("held", h.rows[e], "goal-held", "1");
  r = render(open, "", "open");
  ASSERT_EQ(r.code, 0) << r.output;
  expect_row("open", o.rows[e], "open-loop", "0");
  // Replayed with the copy's INI: refused without it, named; re-created with it.
  r = render(to_end, "", "refused");
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find(to_end + ": its executions were replayed with a different version of scenario 'peg'"),
            std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir + "/refused") || fs::exists(dir + "/refused.tmp"));
  r = render(to_end, " --scenario " + copy, "to_end");
  ASSERT_EQ(r.code, 0) << r.output;
  expect_row("to_end", t.rows[e], "goal-held", "0");
  // A --scenario whose executions end otherwise than the outcomes' is refused, naming both.
  r = render(to_end, " --scenario peg", "other");
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find(to_end + ": its goal-held executions were held to the plan's end "
                                   "(execution_ends_at_insertion = 0), but scenario "),
            std::string::npos) << r.output;
  EXPECT_NE(r.output.find("says goal.end_when_held = true"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir + "/other") || fs::exists(dir + "/other.tmp"));
  // Goal-held outcomes that do not record how they ended (written before 2026-12-22): re-created as the
  // scenario says, with a warning naming the file.
  const std::string unrecorded = dir + "/unrecorded.h5";
  fs::copy_file(held, unrecorded);
  {
    const h5::Node f = h5::OpenFile(unrecorded, /*writable=*/true);
    ASSERT_GE(H5Adelete(f.id(), "execution_ends_at_insertion"), 0);
  }
  ASSERT_EQ(ReadOutcomeFile(unrecorded).header.ends_at_insertion, -1);
  r = render(unrecorded, "", "unrecorded");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("warning: " + unrecorded + " does not record how its goal-held executions ended"),
            std::string::npos) << r.output;
  EXPECT_NE(r.output.find("(goal.end_when_held = true)"), std::string::npos) << r.output;
  expect_row("unrecorded", h.rows[e], "goal-held", "1");
  r = render(held, "", "recorded");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(r.output.find("warning"), std::string::npos) << r.output;
  // Rows held to the plan's end with the record stripped: -1 is neither ending, so a scenario whose
  // executions end at the insertion is not refused for its ending; it warns, and the re-simulation,
  // ended otherwise than the row was, is refused as differing from its record.
  const std::string unrecorded_to_end = dir + "/unrecorded_to_end.h5";
  fs::copy_file(to_end, unrecorded_to_end);
  {
    const h5::Node f = h5::OpenFile(unrecorded_to_end, /*writable=*/true);
    ASSERT_GE(H5Adelete(f.id(), "execution_ends_at_insertion"), 0);
  }
  r = render(unrecorded_to_end, " --scenario peg", "unrecorded_to_end");
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("warning: " + unrecorded_to_end + " does not record how its goal-held executions ended"),
            std::string::npos) << r.output;
  EXPECT_NE(r.output.find(unrecorded_to_end + ": the re-simulated execution " + std::to_string(e) +
                          " differs from its record"),
            std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir + "/unrecorded_to_end") || fs::exists(dir + "/unrecorded_to_end.tmp"));
  // A plan is rendered as it was made to be executed, as rcap-evaluate replays it by default.
  const std::string open_plans = PlanFile("replayed_open.h5", 2500, " --execution open-loop");
  for (const auto& [plans_file, mode] : {std::pair{plans, "goal-held"}, {open_plans, "open-loop"}}) {
    const std::string name = std::string("plan_") + mode;
    r = Shell(Render("--plans " + plans_file + " --fps 2 --size 96x72 --no-video --out " + dir + "/" + name));
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_EQ(ReadInfo(dir + "/" + name + "/render.txt").at("execution_mode"), mode) << plans_file;
  }
}

// --max-frames caps the frames of a long replay (a lower frame rate) and leaves a short one alone.
TEST_F(RenderCliTest, MaxFramesCapsTheFrameCount) {
  const std::string plans = PlanFile("capped.h5", 2500);
  const std::string dir = testing::FreshTempDir("rcap_render_test", "capped");
  ShellResult r = Shell(Render("--plans " + plans + " --fps 30 --max-frames 7 --size 96x72 --no-video --out " + dir + "/a"));
  ASSERT_EQ(r.code, 0) << r.output;
  std::map<std::string, std::string> info = ReadInfo(dir + "/a/render.txt");
  const int frames = std::stoi(info["frames"]);
  EXPECT_LE(frames, 7);
  EXPECT_GE(frames, 6) << "the cap is used, not undershot";
  EXPECT_LT(std::stod(info["fps"]), 30.0);
  int pngs = 0;
  for (const auto& e : fs::directory_iterator(dir + "/a/frames")) pngs += e.path().extension() == ".png";
  EXPECT_EQ(pngs, frames);
  // The last frame is the replay's end either way.
  std::stringstream csv;
  csv << std::ifstream(dir + "/a/frames.csv").rdbuf();
  EXPECT_NE(csv.str().find("," + info["steps"] + ","), std::string::npos) << csv.str();
  // A cap above the frame count changes nothing.
  r = Shell(Render("--plans " + plans + " --fps 2 --max-frames 100000 --size 96x72 --no-video --out " + dir + "/b"));
  ASSERT_EQ(r.code, 0) << r.output;
  info = ReadInfo(dir + "/b/render.txt");
  EXPECT_EQ(info["fps"], "2");
  EXPECT_GT(std::stoi(info["frames"]), 7) << "2 frames per second of a replay of several seconds";
}

TEST_F(RenderCliTest, BadInputIsRefusedAndLeavesNothing) {
  const std::string plans = PlanFile("good.h5", 2500), unsolved = PlanFile("unsolved.h5", 1);
  const std::string parent = testing::FreshTempDir("rcap_render_test", "bad"), out = parent + "/r";
  const struct {
    std::string args;
    int code;
    std::string message;
  } cases[] = {
      {"--plans " + parent + "/missing.h5 --out " + out, 1, parent + "/missing.h5"},
      {"--plans " + plans + " --trajectory 3 --out " + out, 1, "--trajectory 3 is out of range (the file has 1"},
      {"--plans " + unsolved + " --out " + out, 1, "trajectory 0 is not solved"},
      {"--plans " + plans + " --size 640 --out " + out, 2, "--size must be WxH"},
      {"--plans " + plans + " --size 8x8 --out " + out, 2, "--size must be WxH"},
      {"--plans " + plans + " --camera top --out " + out, 2, "--camera must be 'part' or 'wide'"},
      {"--plans " + plans + " --offset 1 --out " + out, 2, "--offset must be X,Y"},
      {"--plans " + plans + " --friction -1 --out " + out, 2, "--friction must be"},
      {"--plans " + plans + " --fps 0 --out " + out, 2, "--fps must be"},
      {"--plans " + plans + " --max-frames 2 --out " + out, 2, "--max-frames must be 0 (no limit) or in [3, "},
      {"--plans " + plans, 2, "--out DIR is required"},
      {"--outcomes " + parent + "/none.h5 --execution 0 --out " + out, 1, parent + "/none.h5"},
      {"--outcomes " + parent + "/none.h5 --out " + out, 2, "--outcomes and --execution go together"},
      {"--plans " + unsolved + " --trace " + parent + "/t.csv", 1, "no solved trajectory"},
  };
  for (const auto& c : cases) {
    const ShellResult r = Shell(Render(c.args));
    EXPECT_EQ(r.code, c.code) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.message), std::string::npos) << c.args << "\n" << r.output;
    EXPECT_TRUE(testing::DirEntries(parent).empty()) << c.args << ": left output behind";
  }
}

}  // namespace
}  // namespace rcap
