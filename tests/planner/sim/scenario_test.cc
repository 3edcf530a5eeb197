#include "planner/sim/scenario.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "planner/sim/scenario_report.h"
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

// Replaces the first occurrence of `from` in `text`; fails the test if there is none.
void ReplaceFirst(std::string& text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  ASSERT_NE(at, std::string::npos) << "'" << from << "' not in peg.ini";
  text.replace(at, from.size(), to);
}

// A copy of peg.ini with (the first) `from` replaced by `to`, its MJCF path made absolute.
std::string WriteVariant(const std::string& name, const std::string& from, const std::string& to,
                         const std::string& mjcf = std::string(RCAP_TEST_DATA_DIR) + "/scenarios/peg/peg.xml") {
  std::string text = ReadFile(PegIni());
  ReplaceFirst(text, "mjcf = peg.xml", "mjcf = " + mjcf);
  if (!from.empty()) ReplaceFirst(text, from, to);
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
    {"gamma_one", "gamma = 0.9", "gamma = 1", "goal.gamma", "must be in [0, 1)"},
    {"offset_min_gt_max", "x_min_m = -0.002", "x_min_m = 0.003", "grasp_offset.x_min_m", "min > max"},
    {"stiffness_on_rigid", "[friction]", "[stiffness]\nnominal = 1\n[damping]\nnominal = 1\n[friction]",
     "stiffness.nominal", "is rigid"},
    {"duplicate", "gamma = 0.9", "gamma = 0.9\ngamma = 0.8", "goal.gamma", "more than once"},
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
    {"press_on_uniform", "[move.uniform]\nweight = 0.6", "[move.uniform]\nweight = 0.6\npress_force_N = 2",
     "move.uniform.press_force_N", "unknown key for a move of type uniform"},
    {"move_unknown_type", "[move.search]", "[move.search]\ntype = spiral", "move.search.type", "unknown move type 'spiral'"},
    {"move_without_weight", "[move.search]\nweight = 0.15", "[move.search]", "move.search.weight", "missing (required)"},
    {"old_sampler_key", "[move.uniform]", "goal_bias = 0.1\n[move.uniform]", "sampler.goal_bias",
     "now the weight of a [move.NAME] section of type plunge"},
    {"validation_rounds_without_particles", "particles = 30\nscale", "particles = 0\nscale", "validation.rounds",
     "augmentation rounds need validation.particles > 0"},
    {"belief_design_unknown", "design = random", "design = sobol", "belief.design", "particle design must be random or lhs"},
    {"validation_bar_range", "bar = 0.95", "bar = 1.5", "validation.bar", "must be in [0, 1], got 1.5"},
    {"shorten_checks_integer", "checks = 60", "checks = 6.5", "shorten.checks", "must be an integer"},
    {"keep_goal_not_bool", "contact_force_max_N = 150", "contact_force_max_N = 150\nkeep_goal = yes", "validity.keep_goal",
     "must be true or false, got 'yes'"},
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

TEST_F(ScenarioTest, CheckAcceptsTheShippedScenario) {
  const testing::ShellResult cli = RunCheck("peg");
  EXPECT_EQ(cli.code, 0) << cli.output;
  EXPECT_NE(cli.output.find("peg.ini: OK"), std::string::npos) << cli.output;
  EXPECT_NE(cli.output.find("state 14"), std::string::npos) << cli.output;
}

}  // namespace
}  // namespace rcap
