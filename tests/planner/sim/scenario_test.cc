#include "planner/sim/scenario.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "planner/sim/scenario_report.h"
#include "tests/support/ini_edit.h"
#include "tests/support/peg_fixture.h"
#include "tests/support/shell.h"

namespace rcap {
namespace {

namespace fs = std::filesystem;
using testing::MujocoTest;

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

std::string PegIni() { return std::string(RCAP_TEST_DATA_DIR) + "/scenarios/peg/peg.ini"; }

// A copy of peg.ini with (the first, outside comments) `from` replaced by `to`, its MJCF path made absolute.
std::string WriteVariant(const std::string& name, const std::string& from, const std::string& to,
                         const std::string& mjcf = std::string(RCAP_TEST_DATA_DIR) + "/scenarios/peg/peg.xml") {
  std::string text = ReadFile(PegIni());
  testing::ReplaceFirstInIni(text, "mjcf = peg.xml", "mjcf = " + mjcf, "peg.ini");
  if (!from.empty()) testing::ReplaceFirstInIni(text, from, to, "peg.ini");
  const fs::path dir = fs::path(testing::TempPath("scenario_test", ""));
  fs::create_directories(dir);
  const std::string path = (dir / (name + ".ini")).string();
  std::ofstream(path) << text;
  return path;
}

testing::ShellResult RunCheck(const std::string& arg) {
  return testing::Shell(std::string(RCAP_SCENARIO_EXE) + " --check '" + arg + "'");
}

class ScenarioTest : public MujocoTest {};

TEST_F(ScenarioTest, PegLoadsWithDocumentedDimensionsAndParameters) {
  const Scenario s = LoadScenario("peg");
  EXPECT_EQ(s.name(), "peg");
  EXPECT_EQ(s.robot_dof(), 7);
  EXPECT_EQ(s.object_dof(), 0);
  EXPECT_EQ(s.state_dim(), 14);
  EXPECT_FALSE(s.elastic());
  EXPECT_EQ(s.model().opt.timestep, 0.005);
  const ScenarioConfig& c = s.config();
  EXPECT_EQ(c.friction.nominal, 0.5);
  EXPECT_EQ(c.friction.eval_min, 0.5 / 8);  // default evaluation interval nominal/8 .. 8 nominal
  EXPECT_EQ(c.friction.eval_max, 4.0);
  EXPECT_EQ(c.grasp_offset.x_min_m, -0.002);
  EXPECT_EQ(c.grasp_offset.y_max_m, 0.002);
  const Vector7 limits = (Vector7() << 176, 176, 110, 110, 110, 40, 40).finished();
  EXPECT_EQ(s.torque_limits_Nm(), limits);
  // Nominal friction is written into the part's geoms.
  for (int g : s.part_geoms()) EXPECT_EQ(s.model().geom_friction[3 * g], 0.5);
}

TEST_F(ScenarioTest, PegClearanceIsHalfAMillimetre) {
  const Scenario s = LoadScenario("peg");
  const mjModel& m = s.model();
  const int peg = RequireId(m, mjOBJ_GEOM, "peg", "geom");
  const int px = RequireId(m, mjOBJ_GEOM, "wall_px", "geom"), nx = RequireId(m, mjOBJ_GEOM, "wall_nx", "geom");
  const int py = RequireId(m, mjOBJ_GEOM, "wall_py", "geom"), ny = RequireId(m, mjOBJ_GEOM, "wall_ny", "geom");
  const double hole_x = (m.geom_pos[3 * px] - m.geom_size[3 * px]) - (m.geom_pos[3 * nx] + m.geom_size[3 * nx]);
  const double hole_y = (m.geom_pos[3 * py + 1] - m.geom_size[3 * py + 1]) -
                        (m.geom_pos[3 * ny + 1] + m.geom_size[3 * ny + 1]);
  EXPECT_NEAR(hole_x - 2 * m.geom_size[3 * peg], 0.0005, 1e-12);
  EXPECT_NEAR(hole_y - 2 * m.geom_size[3 * peg + 1], 0.0005, 1e-12);
}

TEST_F(ScenarioTest, ApplyParamsWritesDocumentedFields) {
  const Scenario s = LoadScenario("peg");
  UniqueMjModel m = CopyModel(s.model());
  ModelParams p = s.NominalParams();
  p.offset_x_m = 0.0015;
  p.offset_y_m = -0.001;
  p.friction = 2.5;
  s.ApplyParams(p, m.get());
  const int b = s.part_body();
  EXPECT_DOUBLE_EQ(m->body_pos[3 * b] - s.model().body_pos[3 * b], 0.0015);
  EXPECT_DOUBLE_EQ(m->body_pos[3 * b + 1] - s.model().body_pos[3 * b + 1], -0.001);
  EXPECT_EQ(m->body_pos[3 * b + 2], s.model().body_pos[3 * b + 2]);
  for (int g : s.part_geoms()) EXPECT_EQ(m->geom_friction[3 * g], 2.5);
  // Fixture geoms keep their model friction: the part's priority decides the contact.
  const int wall = RequireId(*m, mjOBJ_GEOM, "wall_px", "geom");
  EXPECT_EQ(m->geom_friction[3 * wall], s.model().geom_friction[3 * wall]);
  EXPECT_GT(m->geom_priority[s.part_geoms()[0]], m->geom_priority[wall]);
  // Re-applying nominal restores the nominal model exactly.
  s.ApplyParams(s.NominalParams(), m.get());
  EXPECT_EQ(m->body_pos[3 * b], s.model().body_pos[3 * b]);
}

TEST_F(ScenarioTest, GoalDistanceIsRemainingInsertionDepth) {
  const Scenario s = LoadScenario("peg");
  const Eigen::Vector3d goal = testing::SitePosition(s, "hole_goal");
  const Eigen::Vector3d top = testing::SitePosition(s, "hole_top");
  EXPECT_NEAR(top.z() - goal.z(), 0.02, 1e-12);
  const mjModel& m = s.model();
  UniqueMjData d = MakeData(m);
  for (double depth : {-0.005, 0.0, 0.01, 0.019, 0.021}) {  // tip depth below the hole top
    std::copy(m.qpos0, m.qpos0 + m.nq, d->qpos);
    const Vector7 q = testing::TipAt(s, top - Eigen::Vector3d(0, 0, depth));
    std::copy(q.data(), q.data() + kArmDof, d->qpos);
    mj_kinematics(&m, d.get());
    EXPECT_NEAR(s.GoalDistance(*d), std::max(0.0, 0.02 - depth), 2e-5) << "depth " << depth;
    EXPECT_EQ(s.InGoal(*d), 0.02 - depth < 0.002);
  }
  // Lateral excess beyond the tolerance counts.
  const Vector7 q = testing::TipAt(s, goal + Eigen::Vector3d(0.005, 0, 0));
  std::copy(q.data(), q.data() + kArmDof, d->qpos);
  mj_kinematics(&m, d.get());
  EXPECT_NEAR(s.GoalDistance(*d), 0.005 - 0.002, 2e-5);
}

TEST_F(ScenarioTest, ListAndTableCoverEveryScenario) {
  // The four benchmarks, sorted; each loads and has its row. ELASTIC's wire of 8 cylinders with
  // 2-DoF joints adds 16 DoF: the paper's 46-D state (2 x (7 + 16)); the rigid parts have 14.
  const std::vector<std::string> names = ListScenarioNames();
  EXPECT_EQ(names, (std::vector<std::string>{"elastic", "gear", "peg", "puzzle"}));
  std::vector<Scenario> loaded;
  loaded.reserve(names.size());
  for (const std::string& name : names) loaded.push_back(LoadScenario(name));
  std::vector<const Scenario*> all;
  for (const Scenario& s : loaded) all.push_back(&s);
  const std::string table = FormatScenarioTable(all);
  EXPECT_NE(table.find("elastic            7         16          7        46"), std::string::npos) << table;
  EXPECT_NE(table.find("gear               7          0          7        14"), std::string::npos) << table;
  EXPECT_NE(table.find("peg                7          0          7        14"), std::string::npos) << table;
  EXPECT_NE(table.find("puzzle             7          0          7        14"), std::string::npos) << table;
  // Every scenario's friction row; only ELASTIC has stiffness and damping.
  std::size_t rows = 0;
  for (std::size_t at = table.find("friction 0.5 [plan 0.0625..4, eval 0.0625..4]"); at != std::string::npos;
       at = table.find("friction 0.5 [plan 0.0625..4, eval 0.0625..4]", at + 1)) {
    ++rows;
  }
  EXPECT_EQ(rows, 4u) << table;
  EXPECT_NE(table.find("stiffness 1 [plan 0.125..8, eval 0.125..8] Nm/rad"), std::string::npos) << table;
  EXPECT_NE(table.find("damping 0.25 [plan 0.03125..2, eval 0.03125..2] Nms/rad"), std::string::npos) << table;
  EXPECT_EQ(table.find("stiffness"), table.rfind("stiffness")) << "stiffness belongs to ELASTIC only";
}

TEST_F(ScenarioTest, ResolvesNamesDirectoriesAndFiles) {
  const std::string dir = std::string(RCAP_TEST_DATA_DIR) + "/scenarios/peg";
  EXPECT_EQ(ResolveScenarioPath("peg"), dir + "/peg.ini");
  EXPECT_EQ(ResolveScenarioPath(dir), dir + "/peg.ini");
  EXPECT_EQ(ResolveScenarioPath(dir + "/peg.ini"), dir + "/peg.ini");
}

// An execution given to the loader sets goal.hold either way; none leaves the INI's. The INI text
// is the file's in every case.
TEST_F(ScenarioTest, AnExecutionGivenToTheLoaderSetsTheHoldAndKeepsTheIniText) {
  const Scenario as_written = LoadScenario("peg");
  ASSERT_TRUE(as_written.config().goal.hold) << "peg.ini holds";
  const Scenario open = LoadScenario("peg", Execution::kOpenLoop);
  EXPECT_FALSE(open.config().goal.hold);
  EXPECT_EQ(open.config().ini_text, as_written.config().ini_text);
  EXPECT_TRUE(LoadScenario("peg", std::nullopt).config().goal.hold);
  const std::string open_ini = WriteVariant("open", "hold = true\n", "hold = false\n");
  EXPECT_FALSE(LoadScenario(open_ini).config().goal.hold);
  const Scenario held = LoadScenario(open_ini, Execution::kGoalHeld);
  EXPECT_TRUE(held.config().goal.hold);
  EXPECT_EQ(held.config().ini_text, ReadFile(open_ini));
}

// Each bad file: the loader names the file and the field; `rcap-scenario --check` exits non-zero
// with the same message.
struct BadCase {
  const char* name;
  const char* from;  // text in peg.ini (its first occurrence)
  const char* to;
  const char* field;
  const char* problem;
};

const BadCase kBadCases[] = {
    {"unknown_key", "[goal]", "[goal]\nthreshhold_m = 0.002", "goal.threshhold_m", "unknown key"},
    {"min_gt_max", "nominal = 0.5", "nominal = 0.5\nplan_min = 2\nplan_max = 1", "friction.plan_min", "min 2 > max 1"},
    {"nan", "nominal = 0.5", "nominal = nan", "friction.nominal", "must be finite"},
    {"infinite", "nominal = 0.5", "nominal = inf", "friction.nominal", "must be finite"},
    {"huge_nominal", "nominal = 0.5", "nominal = 1e308", "friction.nominal", "1e+308 is above 100"},
    {"huge_derived_max", "nominal = 0.5", "nominal = 20", "friction.plan_max", "160 is above 100 (derived as 8 x nominal)"},
    {"not_a_number", "timestep_s = 0.005", "timestep_s = fast", "model.timestep_s", "is not a number"},
    {"unknown_body", "body = peg", "body = pegg", "part.body", "no body 'pegg'"},
    {"unknown_site", "site = hole_goal", "site = hole_gaol", "goal.site", "no site 'hole_gaol'"},
    {"missing_field", "tip_site = peg_tip", "", "part.tip_site", "missing (required)"},
    {"wrong_count", "initial_q_rad = 0 0.5 0 -1.6 0 1.0416 0", "initial_q_rad = 0 0.5 0", "robot.initial_q_rad",
     "expected 7 numbers, got 3"},
    {"out_of_joint_range", "initial_q_rad = 0 0.5 0 -1.6 0 1.0416 0", "initial_q_rad = 0 0.5 0 -2.5 0 1.0416 0",
     "robot.initial_q_rad", "joint 4 = -2.5 outside its range"},
    {"gamma_one", "gamma = 0.95", "gamma = 1", "goal.gamma", "must be in [0, 1)"},
    {"offset_min_gt_max", "x_min_m = -0.002", "x_min_m = 0.003", "grasp_offset.x_min_m", "min > max"},
    {"stiffness_on_rigid", "[friction]", "[stiffness]\nnominal = 1\n[damping]\nnominal = 1\n[friction]",
     "stiffness.nominal", "is rigid"},
    {"duplicate", "gamma = 0.95", "gamma = 0.95\ngamma = 0.8", "goal.gamma", "more than once"},
    {"search_box_count", "height_m = 0.0185\ntilt_rad = 0.06\n\n[move.align]", "boxes_m = 0 0 0 0.001 0.001\n[move.align]",
     "move.search.boxes_m", "expected boxes of 6 numbers (x y z min, x y z max), got 5 numbers"},
    {"search_box_min_gt_max", "height_m = 0.0185\ntilt_rad = 0.06\n\n[move.align]",
     "boxes_m = 0 0 0 0.001 0.001 0.001  0 0.002 0 0.001 0.001 0.001\n[move.align]", "move.search.boxes_m",
     "box 2: min > max"},
    {"search_tilt_range", "tilt_rad = 0.06", "tilt_rad = 0.7", "move.search.tilt_rad", "must be in [0, 0.5], got 0.7"},
    {"entry_height_range", "progress_pool = 10", "progress_pool = 10\nprogress_entry_height_m = 2",
     "selection.progress_entry_height_m", "must be in [-0.5, 0.5], got 2"},
    {"align_outside_range", "max_outside = 1", "max_outside = 0", "move.align.max_outside", "must be in [1, 1e+06], got 0"},
    {"align_outside_integer", "max_outside = 1", "max_outside = 1.5", "move.align.max_outside", "must be an integer"},
    {"move_key_of_another_type", "depth_m = 0.008", "depth_m = 0.008\ntilt_rad = 0.1", "move.plunge.tilt_rad",
     "unknown key for a move of type plunge"},
    {"press_count", "depth_m = 0.008", "depth_m = 0.008\npress_force_N = 1 2 3", "move.plunge.press_force_N",
     "expected one force or 'min max' (N), got 3 numbers"},
    {"press_negative", "depth_m = 0.008", "depth_m = 0.008\npress_force_N = -1", "move.plunge.press_force_N",
     "must be in [0, 1000], got -1"},
    {"press_min_gt_max", "depth_m = 0.008", "depth_m = 0.008\npress_force_N = 5 2", "move.plunge.press_force_N",
     "min > max"},
    {"descend_key_of_another_type", "[move.descend]\nweight = 0.15", "[move.descend]\nweight = 0.15\nheight_m = 0.01",
     "move.descend.height_m", "unknown key for a move of type descend"},
    {"descend_depth_range", "[move.descend]\nweight = 0.15\ndepth_m = 0.008", "[move.descend]\nweight = 0.15\ndepth_m = 0.2",
     "move.descend.depth_m", "must be in [-0.1, 0.1], got 0.2"},
    {"press_on_uniform", "[move.uniform]\nweight = 0.6", "[move.uniform]\nweight = 0.6\npress_force_N = 2",
     "move.uniform.press_force_N", "unknown key for a move of type uniform"},
    {"move_unknown_type", "[move.search]", "[move.search]\ntype = spiral", "move.search.type", "unknown move type 'spiral'"},
    {"move_without_weight", "[move.search]\nweight = 0.15", "[move.search]", "move.search.weight", "missing (required)"},
    {"old_sampler_key", "[move.uniform]", "goal_bias = 0.1\n[move.uniform]", "sampler.goal_bias",
     "now the weight of a [move.NAME] section of type plunge"},
    {"validation_rounds_without_particles", "particles = 30\nscale", "particles = 0\nscale", "validation.rounds",
     "augmentation rounds need validation.particles > 0"},
    {"belief_design_unknown", "design = random", "design = sobol", "belief.design", "particle design must be random or lhs"},
    {"validation_bar_range", "bar = 1.0", "bar = 1.5", "validation.bar", "must be in [0, 1], got 1.5"},
    {"validation_pick_unknown", "bar = 1.0", "bar = 1.0\npick = farthest", "validation.pick",
     "counterexample pick must be nearest, novel or mixed, got 'farthest'"},
    {"restart_after_negative", "bar = 1.0", "bar = 1.0\nrestart_after = -5", "validation.restart_after",
     "must be in [0, 1e+09], got -5"},
    {"shorten_checks_integer", "checks = 20", "checks = 6.5", "shorten.checks", "must be an integer"},
    {"shorten_guard_range", "checks = 20", "checks = 20\nguard = -3", "shorten.guard", "must be in [0, 100000], got -3"},
    {"budget_both_zero", "max_iterations = 6000", "max_iterations = 0", "budget.max_iterations",
     "budget.max_iterations and budget.time_s are both 0"},
    {"budget_time_negative", "\ntime_s = 0", "\ntime_s = -1", "budget.time_s", "got -1"},
    {"budget_iterations_integer", "max_iterations = 6000", "max_iterations = 60.5", "budget.max_iterations",
     "must be an integer"},
    {"keep_goal_not_bool", "contact_force_max_N = 150", "contact_force_max_N = 150\nkeep_goal = yes", "validity.keep_goal",
     "must be true or false, got 'yes'"},
    {"max_plan_duration_negative", "contact_force_max_N = 150", "contact_force_max_N = 150\nmax_plan_duration_s = -30",
     "validity.max_plan_duration_s", "must be in [0, 1e+06], got -30"},
};

TEST_F(ScenarioTest, BadFilesNameFileAndField) {
  for (const BadCase& c : kBadCases) {
    const std::string path = WriteVariant(c.name, c.from, c.to);
    try {
      LoadScenario(path);
      ADD_FAILURE() << c.name << ": loaded without error";
    } catch (const ScenarioError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(path), std::string::npos) << c.name << ": " << msg;
      EXPECT_NE(msg.find("'" + std::string(c.field) + "'"), std::string::npos) << c.name << ": " << msg;
      EXPECT_NE(msg.find(c.problem), std::string::npos) << c.name << ": " << msg;
    }
    const testing::ShellResult cli = RunCheck(path);
    EXPECT_EQ(cli.code, 1) << c.name << ": " << cli.output;
    EXPECT_NE(cli.output.find(c.field), std::string::npos) << c.name << ": " << cli.output;
  }
}

// The INI text is stored as a UTF-8 attribute of every plans and outcomes file: a Latin-1 byte is
// refused at load, naming the file and line.
TEST_F(ScenarioTest, ANonUtf8IniIsRefusedNamingTheLine) {
  const std::string path =
      WriteVariant("latin1", "description = 20 mm square peg", "description = 20 mm square peg, \xe9paisseur 3 mm,");
  try {
    LoadScenario(path);
    ADD_FAILURE() << "a Latin-1 INI loaded";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find(path + ":4: not valid UTF-8"), std::string::npos) << e.what();
  }
  const std::string utf8 = WriteVariant("utf8", "description = 20 mm square peg", "description = 20 mm \xc3\xa9paisseur");
  EXPECT_NO_THROW(LoadScenario(utf8));
}

TEST_F(ScenarioTest, MissingFileAndBadMjcf) {
  const std::string missing = testing::TempPath("scenario_test", "no_such_scenario.ini");
  try {
    LoadScenario(missing);
    ADD_FAILURE() << "missing file loaded";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find(missing + ": cannot open"), std::string::npos) << e.what();
  }
  testing::ShellResult cli = RunCheck(missing);
  EXPECT_EQ(cli.code, 1) << cli.output;
  EXPECT_NE(cli.output.find("cannot open scenario file"), std::string::npos) << cli.output;

  const fs::path dir = fs::path(testing::TempPath("scenario_test", ""));
  fs::create_directories(dir);
  std::ofstream(dir / "broken.xml") << "<mujoco><worldbody><body><geom type='sphere' size='-1'/></body>";
  const std::string ini = WriteVariant("bad_mjcf", "", "", "broken.xml");
  try {
    LoadScenario(ini);
    ADD_FAILURE() << "bad MJCF loaded";
  } catch (const ScenarioError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("'scenario.mjcf'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("broken.xml"), std::string::npos) << msg;
    EXPECT_NE(msg.find("MuJoCo could not load"), std::string::npos) << msg;
  }
  cli = RunCheck(ini);
  EXPECT_EQ(cli.code, 1) << cli.output;
}

// A config edited or built in code is checked like a loaded one: the Scenario constructor validates
// it, naming the field (and the file it came from, or "scenario config").
TEST_F(ScenarioTest, ConfigsEditedInCodeAreValidatedByTheScenario) {
  const ScenarioConfig peg = LoadScenarioConfig(PegIni());
  struct Edit {
    const char* name;
    std::function<void(ScenarioConfig&)> apply;
    const char* field;
    const char* problem;
  };
  const std::vector<Edit> edits = {
      {"gamma", [](ScenarioConfig& c) { c.goal.gamma = 1.0; }, "goal.gamma", "must be in [0, 1)"},
      {"threshold", [](ScenarioConfig& c) { c.goal.threshold_m = 0.0; }, "goal.threshold_m", "must be in [1e-06, 0.1]"},
      {"stiffness", [](ScenarioConfig& c) { c.controller.stiffness_Nm_per_rad[3] = -1.0; },
       "controller.stiffness_Nm_per_rad", "must be > 0, got -1"},
      {"timestep_nan", [](ScenarioConfig& c) { c.timestep_s = std::nan(""); }, "model.timestep_s", "must be finite"},
      {"pool", [](ScenarioConfig& c) { c.selection.progress_pool = 0; }, "selection.progress_pool", "must be in [1, 1e+06]"},
      {"box", [](ScenarioConfig& c) { c.sampler.task_box_min_m.x() = 0.01; }, "sampler.task_box_min_m", "min > max"},
      {"rounds", [](ScenarioConfig& c) { c.validation.particles = 0; }, "validation.rounds",
       "augmentation rounds need validation.particles > 0"},
      {"friction", [](ScenarioConfig& c) { c.friction.plan_min = 5.0; }, "friction.plan_min", "min 5 > max 4"},
      {"no_moves", [](ScenarioConfig& c) { c.sampler.moves.clear(); }, "move", "no move primitives"},
      {"move_tilt", [](ScenarioConfig& c) { c.sampler.moves[2].tilt_rad = 0.7; }, "move.search.tilt_rad",
       "must be in [0, 0.5], got 0.7"},
      {"move_press", [](ScenarioConfig& c) { c.sampler.moves[1].press_force_min_N = 3.0; }, "move.plunge.press_force_N",
       "min > max"},
      {"elastic_half", [](ScenarioConfig& c) { c.stiffness_Nm_per_rad = ParameterRange{}; }, "damping.nominal",
       "needs both [stiffness] and [damping]"},
      {"part", [](ScenarioConfig& c) { c.part_body.clear(); }, "part.body", "missing (required)"},
  };
  for (const Edit& e : edits) {
    ScenarioConfig c = peg;
    e.apply(c);
    try {
      Scenario s(c);
      ADD_FAILURE() << e.name << ": constructed without error";
    } catch (const ScenarioError& err) {
      const std::string msg = err.what();
      EXPECT_EQ(msg.rfind(PegIni() + ": field '" + e.field + "': ", 0), 0u) << e.name << ": " << msg;
      EXPECT_NE(msg.find(e.problem), std::string::npos) << e.name << ": " << msg;
    }
  }
  ScenarioConfig built = peg;  // without a file, the message says where the config came from
  built.ini_path.clear();
  built.goal.gamma = -0.5;
  try {
    ValidateScenarioConfig(built);
    ADD_FAILURE() << "a negative gamma passed";
  } catch (const ScenarioError& err) {
    EXPECT_EQ(std::string(err.what()).rfind("scenario config: field 'goal.gamma': must be in [0, 1)", 0), 0u) << err.what();
  }
  ScenarioConfig fine = peg;  // a valid edit is used as given
  fine.goal.gamma = 0.75;
  fine.sampler.moves[0].weight = 2.0;
  const Scenario s(fine);
  EXPECT_EQ(s.config().goal.gamma, 0.75);
  EXPECT_EQ(s.config().sampler.moves[0].weight, 2.0);
}

// The dump writes every field: read back, it is the same config (the dump of the reread config is
// the same text), for every shipped scenario and for values edited in code.
TEST_F(ScenarioTest, TheDumpReadsBackToTheSameConfig) {
  const fs::path dir = fs::path(testing::TempPath("scenario_test", "dump"));
  fs::create_directories(dir);
  auto body = [](const std::string& ini) { return ini.substr(ini.find('\n') + 1); };  // past the header
  std::vector<ScenarioConfig> configs;
  for (const std::string& name : ListScenarioNames()) configs.push_back(LoadScenarioConfig(ResolveScenarioPath(name)));
  ASSERT_EQ(configs.size(), 4u);
  ScenarioConfig edited = configs[2];  // peg
  ASSERT_EQ(edited.name, "peg");
  edited.goal.gamma = 0.8;
  edited.validity.keep_goal = true;
  edited.validity.max_plan_duration_s = 42.5;
  edited.belief.design = Design::kLatinHypercube;
  edited.shorten.particles = 7;
  edited.shorten.guard = 0;
  edited.budget.max_iterations = 123;
  edited.budget.time_s = 4.5;
  edited.controller.stiffness_Nm_per_rad << 210, 220, 230, 240, 250, 260, 270.5;
  edited.validation.scale = DrawScale::kUniform;
  edited.selection.progress_entry_height_m = 0.0123;
  edited.sampler.moves[1].press_force_min_N = 2.5;
  edited.sampler.moves[1].press_force_max_N = 7.25;
  edited.sampler.moves[2].boxes_m = {GoalFrameBox{Eigen::Vector3d(-1e-3, -2e-3, 0.0185), Eigen::Vector3d(1e-3, 2e-3, 0.019)}};
  edited.sampler.moves[3].duration_min_s = 0.3;
  edited.sampler.moves[3].duration_max_s = 0.9;
  edited.friction.eval_max = 1.0 / 3.0;
  configs.push_back(edited);
  for (std::size_t i = 0; i < configs.size(); ++i) {
    const std::string text = ScenarioConfigIni(configs[i]);
    const std::string path = (dir / ("dump" + std::to_string(i) + ".ini")).string();
    std::ofstream(path) << text;
    const ScenarioConfig back = LoadScenarioConfig(path);
    EXPECT_EQ(body(ScenarioConfigIni(back)), body(text)) << configs[i].name;
    EXPECT_EQ(back.name, configs[i].name);
    EXPECT_EQ(back.sampler.moves.size(), configs[i].sampler.moves.size());
  }
  const ScenarioConfig back = LoadScenarioConfig((dir / "dump4.ini").string());
  EXPECT_EQ(back.goal.gamma, 0.8);
  EXPECT_TRUE(back.validity.keep_goal);
  EXPECT_EQ(back.validity.max_plan_duration_s, 42.5);
  EXPECT_EQ(back.belief.design, Design::kLatinHypercube);
  EXPECT_EQ(back.shorten.particles, 7);
  EXPECT_EQ(back.shorten.guard, 0);
  EXPECT_EQ(back.budget.max_iterations, 123);
  EXPECT_EQ(back.budget.time_s, 4.5);
  EXPECT_EQ(back.controller.stiffness_Nm_per_rad[6], 270.5);
  EXPECT_EQ(back.validation.scale, DrawScale::kUniform);
  EXPECT_EQ(back.selection.progress_entry_height_m, 0.0123);
  EXPECT_EQ(back.sampler.moves[1].press_force_max_N, 7.25);
  ASSERT_EQ(back.sampler.moves[2].boxes_m.size(), 1u);
  EXPECT_EQ(back.sampler.moves[2].boxes_m[0].max_m.z(), 0.019);
  EXPECT_EQ(back.sampler.moves[3].duration_max_s, 0.9);
  EXPECT_EQ(back.friction.eval_max, 1.0 / 3.0);  // 17 digits where 15 do not read back
  EXPECT_EQ(back.mjcf_path, configs[2].mjcf_path);
  // The scenario built from the dump is the shipped one: same model, same nominal parameters.
  const std::string peg_dump = (dir / "dump2.ini").string();
  EXPECT_EQ(Scenario(LoadScenarioConfig(peg_dump)).model().nq, LoadScenario("peg").model().nq);
  EXPECT_NE(ReadFile(peg_dump).find("\n[goal]\nsite = hole_goal\nthreshold_m = 0.002\n"), std::string::npos)
      << ReadFile(peg_dump);
}

// The one field list and the INI reference agree: every key is documented in docs/SCENARIOS.md's
// table, and every key the table names exists. (A cell lists keys in backticks; `task_box_max_m`
// after `sampler.task_box_min_m` is in the same section, {x,y} expands, `stiffness.*` is every
// range key.)
TEST(ScenarioKeysTest, EveryKeyIsDocumentedAndEveryDocumentedKeyExists) {
  const std::string doc = ReadFile(std::string(RCAP_SOURCE_DIR) + "/docs/SCENARIOS.md");
  ASSERT_FALSE(doc.empty());
  const std::vector<std::string> keys = ScenarioKeys();
  std::set<std::string> documented;
  std::function<void(const std::string&)> expand = [&](const std::string& k) {
    const size_t open = k.find('{');
    if (open == std::string::npos) {
      documented.insert(k);
      return;
    }
    const size_t close = k.find('}', open);
    std::istringstream alts(k.substr(open + 1, close - open - 1));
    for (std::string a; std::getline(alts, a, ',');) expand(k.substr(0, open) + a + k.substr(close + 1));
  };
  std::istringstream lines(doc);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("| `", 0) != 0) continue;
    const std::string cell = line.substr(2, line.find(" |", 2) - 2);
    std::string section;
    for (size_t at = cell.find('`'); at != std::string::npos; at = cell.find('`', cell.find('`', at + 1) + 1)) {
      std::string k = cell.substr(at + 1, cell.find('`', at + 1) - at - 1);
      if (k.front() == '[') break;  // [move.NAME]
      if (k.find('.') == std::string::npos) k = section + "." + k;
      section = k.substr(0, k.find('.'));
      if (k.substr(k.find('.') + 1) == "*") {
        for (const char* r : {"nominal", "plan_min", "plan_max", "eval_min", "eval_max"}) documented.insert(section + "." + r);
      } else {
        expand(k);
      }
    }
  }
  for (const std::string& k : keys) EXPECT_TRUE(documented.count(k)) << k << " is not in docs/SCENARIOS.md's table";
  const std::set<std::string> known(keys.begin(), keys.end());
  for (const std::string& k : documented) EXPECT_TRUE(known.count(k)) << k << " is documented but not a key";
  EXPECT_GT(keys.size(), 60u);
}

// `rcap-scenario --dump` prints the dump; the printed file checks as the same scenario.
TEST_F(ScenarioTest, TheToolDumpsAFileThatChecks) {
  const fs::path dir = fs::path(testing::TempPath("scenario_test", "tool_dump"));
  fs::create_directories(dir);
  const std::string out = (dir / "peg_dump.ini").string();
  const testing::ShellResult dump =
      testing::Shell(std::string(RCAP_SCENARIO_EXE) + " --dump peg > '" + out + "'");
  ASSERT_EQ(dump.code, 0) << dump.output;
  const std::string text = ReadFile(out);
  EXPECT_EQ(text.substr(text.find('\n')), ScenarioConfigIni(LoadScenarioConfig(PegIni())).substr(text.find('\n')));
  const testing::ShellResult check = RunCheck(out);
  EXPECT_EQ(check.code, 0) << check.output;
  const testing::ShellResult bad = testing::Shell(std::string(RCAP_SCENARIO_EXE) + " --dump " + (dir / "missing.ini").string());
  EXPECT_EQ(bad.code, 1) << bad.output;
  EXPECT_NE(bad.output.find("cannot open scenario file"), std::string::npos) << bad.output;
}

TEST_F(ScenarioTest, CheckAcceptsTheShippedScenario) {
  const testing::ShellResult cli = RunCheck("peg");
  EXPECT_EQ(cli.code, 0) << cli.output;
  EXPECT_NE(cli.output.find("peg.ini: OK"), std::string::npos) << cli.output;
  EXPECT_NE(cli.output.find("state 14"), std::string::npos) << cli.output;
}

}  // namespace
}  // namespace rcap
