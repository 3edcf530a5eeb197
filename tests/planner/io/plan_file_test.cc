// Plans file: round trip, bad files, and the rcap-plan / rcap-export command lines.
#include "planner/io/plan_file.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>

#include <gtest/gtest.h>

#include "planner/base/hash.h"
#include "planner/io/h5.h"
#include "planner/sim/model_source.h"
#include "tests/planner/io/sample_provenance.h"
#include "tests/support/peg_fixture.h"
#include "tests/support/shell.h"

namespace rcap {
namespace {

namespace fs = std::filesystem;

using testing::Shell;
using testing::ShellResult;
using testing::ExpectSameProvenance;
using testing::SampleProvenance;

std::string Temp(const std::string& name) { return testing::TempPath("plan_file_test", name); }

StoredPlan SamplePlan(std::uint64_t index, int controls, int points) {
  StoredPlan p;
  p.index = index;
  p.status = index % 2 ? PlannerStatus::kTimeout : PlannerStatus::kExactSolution;
  p.metrics.wall_time_s = 1.25 + index;
  p.metrics.iterations = 100 + index;
  p.metrics.nodes = 90;
  p.metrics.simulated_steps = 123456789012LL;
  p.metrics.goal_fraction = 0.7;
  p.metrics.grid_cells = 17;
  p.metrics.rejected[static_cast<int>(Rejection::kContactForce)] = 3;
  p.metrics.rejected[static_cast<int>(Rejection::kLeftGoal)] = 5 + static_cast<int>(index);
  p.metrics.progress_keys = {{"entered_count", ProgressKey::Sense::kLargerIsBetter},
                             {"near_count", ProgressKey::Sense::kLargerIsBetter},
                             {"goal_fraction", ProgressKey::Sense::kLargerIsBetter},
                             {"mean_goal_distance_m", ProgressKey::Sense::kSmallerIsBetter}};
  for (int i = 0; i < controls; ++i) {
    p.metrics.progress.push_back(
        ProgressRecord{10 * i, 0.125 * i, 3 * i, {1.0 * i, 2.0 * i, 0.1 * i, 0.02 - 0.001 * i}});
  }
  for (int i = 0; i < controls; ++i) {
    Control u;
    u.target_position_m = Eigen::Vector3d(0.5 + i, -0.1 * i, 0.25);
    u.target_rotation_vector = Eigen::Vector3d(0.01, -0.02, 0.003 * i);
    u.q_target_rad.setLinSpaced(-1.0 + i, 1.0);
    u.duration_s = 0.5 + i;
    u.goal_biased = i == 1;
    u.settle = i + 1 == controls;
    p.controls.push_back(u);
  }
  p.reference.dt_s = 0.005;
  for (int k = 0; k < points; ++k) {
    ReferencePoint pt;
    pt.q.setConstant(1e-3 * k);
    pt.qd.setConstant(-2e-3 * k);
    pt.qdd.setConstant(1.0 / (k + 3));
    p.reference.points.push_back(pt);
  }
  p.particles = {ModelParams{0.001, -0.0015, 0.3, 0, 0}, ModelParams{-0.002, 0.0005, 3.5, 1.5, 0.25},
                 ModelParams{0.002, 0.002, 4.0, 0, 0}, ModelParams{-0.002, 0.001, 0.0625, 0, 0}};
  p.final_goal_distance_m = {0.0005, 0.02, 0.001, 0.0};
  // Two validations: the first failed and added particles 2 and 3, the second passed.
  p.metrics.validation = {ValidationRecord{40, 0, 2, 31, 40, false}, ValidationRecord{95, 1, 4, 39, 40, true}};
  p.metrics.particles_added = 2;
  p.metrics.solution_validation = 1;
  p.metrics.nodes_pruned = 5 + static_cast<std::int64_t>(index);
  p.metrics.restarts = 3 + static_cast<std::int64_t>(index);
  p.estimate = RobustnessEstimate{93, 100, 0.862, 0.9656};
  return p;
}

TEST(PlanFileTest, RoundTripsEveryField) {
  PlanFileHeader h;
  h.provenance = SampleProvenance();
  h.method = "mbest";
  h.particles = 2;
  h.seed = 42;
  h.time_budget_s = 60;
  h.max_iterations = 0;
  h.draw_scale = "uniform";
  h.design = "lhs";
  h.validation_particles = 40;
  h.validation_scale = "log-uniform";
  h.validation_rounds = 6;
  h.estimate_particles = 100;
  h.config_text = "";
  std::vector<StoredPlan> plans = {SamplePlan(0, 3, 2500), SamplePlan(1, 1, 7)};
  // Keys are the evaluator's: any names, either sense, in any number (here one, smaller is better).
  plans[1].metrics.progress_keys = {{"lateral_error_m", ProgressKey::Sense::kSmallerIsBetter}};
  plans[1].metrics.progress[0].keys = {0.0042};
  const std::string path = Temp("round_trip.h5");
  WritePlanFile(path, h, plans);
  EXPECT_FALSE(fs::exists(path + ".tmp"));

  const PlanFile f = ReadPlanFile(path);
  EXPECT_EQ(f.header.format_version, kPlansFormatVersion);
  ExpectSameProvenance(f.header.provenance, h.provenance);
  EXPECT_EQ(f.header.seed, 42u);
  EXPECT_EQ(f.header.config_text, "");
  EXPECT_EQ(f.header.design, "lhs");
  EXPECT_EQ(f.header.validation_particles, 40);
  EXPECT_EQ(f.header.validation_scale, "log-uniform");
  EXPECT_EQ(f.header.validation_rounds, 6);
  EXPECT_EQ(f.header.estimate_particles, 100);
  ASSERT_EQ(f.plans.size(), 2u);
  for (size_t i = 0; i < plans.size(); ++i) {
    const StoredPlan &a = plans[i], &b = f.plans[i];
    EXPECT_EQ(a.index, b.index);
    EXPECT_EQ(a.status, b.status);
    EXPECT_EQ(a.metrics.wall_time_s, b.metrics.wall_time_s);
    EXPECT_EQ(a.metrics.simulated_steps, b.metrics.simulated_steps);
    EXPECT_EQ(a.metrics.rejected, b.metrics.rejected);
    ASSERT_EQ(a.metrics.progress.size(), b.metrics.progress.size());
    for (size_t r = 0; r < a.metrics.progress.size(); ++r) {
      const ProgressRecord &x = a.metrics.progress[r], &y = b.metrics.progress[r];
      EXPECT_EQ(x.iteration, y.iteration);
      EXPECT_EQ(x.elapsed_s, y.elapsed_s);
      EXPECT_EQ(x.node, y.node);
      EXPECT_EQ(x.keys, y.keys);
    }
    ASSERT_EQ(a.metrics.progress_keys.size(), b.metrics.progress_keys.size());
    for (size_t k = 0; k < a.metrics.progress_keys.size(); ++k) {
      EXPECT_EQ(a.metrics.progress_keys[k].name, b.metrics.progress_keys[k].name);
      EXPECT_EQ(a.metrics.progress_keys[k].sense, b.metrics.progress_keys[k].sense);
    }
    ASSERT_EQ(a.controls.size(), b.controls.size());
    for (size_t c = 0; c < a.controls.size(); ++c) {
      EXPECT_EQ(a.controls[c].target_position_m, b.controls[c].target_position_m);
      EXPECT_EQ(a.controls[c].target_rotation_vector, b.controls[c].target_rotation_vector);
      EXPECT_EQ(a.controls[c].q_target_rad, b.controls[c].q_target_rad);
      EXPECT_EQ(a.controls[c].duration_s, b.controls[c].duration_s);
      EXPECT_EQ(a.controls[c].goal_biased, b.controls[c].goal_biased);
      EXPECT_EQ(a.controls[c].settle, b.controls[c].settle);
    }
    ASSERT_EQ(a.reference.points.size(), b.reference.points.size());
    EXPECT_EQ(a.reference.dt_s, b.reference.dt_s);
    for (size_t k = 0; k < a.reference.points.size(); ++k) {
      ASSERT_EQ(a.reference.points[k].q, b.reference.points[k].q);
      ASSERT_EQ(a.reference.points[k].qd, b.reference.points[k].qd);
      ASSERT_EQ(a.reference.points[k].qdd, b.reference.points[k].qdd);
    }
    ASSERT_EQ(a.particles.size(), b.particles.size());
    EXPECT_EQ(a.particles[1].friction, b.particles[1].friction);
    EXPECT_EQ(a.particles[1].damping_Nms_per_rad, b.particles[1].damping_Nms_per_rad);
    EXPECT_EQ(a.final_goal_distance_m, b.final_goal_distance_m);
    ASSERT_EQ(b.metrics.validation.size(), 2u);
    for (size_t r = 0; r < 2; ++r) {
      const ValidationRecord &x = a.metrics.validation[r], &y = b.metrics.validation[r];
      EXPECT_EQ(x.iteration, y.iteration);
      EXPECT_EQ(x.round, y.round);
      EXPECT_EQ(x.particles, y.particles);
      EXPECT_EQ(x.successes, y.successes);
      EXPECT_EQ(x.trials, y.trials);
      EXPECT_EQ(x.passed, y.passed);
    }
    EXPECT_EQ(a.metrics.particles_added, b.metrics.particles_added);
    EXPECT_EQ(b.metrics.solution_validation, 1);
    EXPECT_EQ(a.metrics.nodes_pruned, b.metrics.nodes_pruned);
    EXPECT_EQ(a.metrics.restarts, b.metrics.restarts);
    EXPECT_EQ(a.estimate.successes, b.estimate.successes);
    EXPECT_EQ(a.estimate.trials, b.estimate.trials);
    EXPECT_EQ(a.estimate.lower, b.estimate.lower);
    EXPECT_EQ(a.estimate.upper, b.estimate.upper);
    EXPECT_EQ(b.AddedInRound(), (std::vector<int>{-1, -1, 0, 0}));
  }
  // The flat summary table has one row per trajectory.
  const h5::Node raw = h5::OpenFile(path);
  const h5::Node summary = raw.OpenGroup("summary");
  EXPECT_EQ(summary.ReadInts("solved"), (std::vector<std::int64_t>{1, 0}));
  EXPECT_EQ(summary.ReadDoubles("wall_time_s"), (std::vector<double>{1.25, 2.25}));
  EXPECT_EQ(summary.ReadDoubles("estimate_rate"), (std::vector<double>{0.93, 0.93}));
  EXPECT_EQ(summary.ReadInts("particles"), (std::vector<std::int64_t>{4, 4}));
  EXPECT_EQ(raw.OpenGroup("trajectories").OpenGroup("000000").OpenGroup("particles").ReadInts("added_in_round"),
            (std::vector<std::int64_t>{-1, -1, 0, 0}));
}

// Every field the header, the metrics and the particles carry reads back equal, with values that
// differ from their defaults (a field the reader dropped or swapped with another would show). A
// sharded file (shard 2/3 of 6 trajectories: indices 2 and 3) keeps its shard and run size.
TEST(PlanFileTest, RoundTripsEveryHeaderFieldMetricAndParticle) {
  PlanFileHeader h;
  h.provenance = SampleProvenance();
  h.method = "best";
  h.particles = 7;
  h.seed = 0xfedcba9876ull;
  h.time_budget_s = 12.5;
  h.max_iterations = 3456;
  h.draw_scale = "log-uniform";
  h.design = "random";
  h.validation_particles = 41;
  h.validation_scale = "uniform";
  h.validation_rounds = 5;
  h.estimate_particles = 123;
  h.shorten_checks = 9;
  h.shorten_guard = 77;
  h.config_text = "[planner]\nmax_iterations = 3456\n";
  h.execution = "goal-held";
  h.shard = Shard{2, 3};
  h.trajectories_total = 6;
  std::vector<StoredPlan> plans = {SamplePlan(2, 3, 5), SamplePlan(3, 2, 4)};
  for (StoredPlan& p : plans) {
    p.metrics.iterations = 1000 + 7 * p.index;
    p.metrics.nodes = 333 + p.index;
    p.metrics.goal_fraction = 0.25 + 0.125 * p.index;
    p.metrics.grid_cells = 29 + p.index;
    for (int r = 1; r < static_cast<int>(Rejection::kCount); ++r) p.metrics.rejected[r] = 10 * r + p.index;
    p.metrics.shorten = ShortenRecord{4, 2, 3.75, 40, 37, 38, ShortenGuard{100, 61, 60, true}};
    // Distinct values in every field of every particle.
    for (std::size_t i = 0; i < p.particles.size(); ++i) {
      p.particles[i].stiffness_Nm_per_rad = 10.0 + i + p.index;
      p.particles[i].damping_Nms_per_rad = 0.5 + 0.25 * i;
    }
  }
  const std::string path = Temp("round_trip_every_field.h5");
  WritePlanFile(path, h, plans);
  const PlanFile f = ReadPlanFile(path);
  const PlanFileHeader& g = f.header;
  EXPECT_EQ(g.method, h.method);
  EXPECT_EQ(g.particles, h.particles);
  EXPECT_EQ(g.seed, h.seed);
  EXPECT_EQ(g.time_budget_s, h.time_budget_s);
  EXPECT_EQ(g.max_iterations, h.max_iterations);
  EXPECT_EQ(g.draw_scale, h.draw_scale);
  EXPECT_EQ(g.design, h.design);
  EXPECT_EQ(g.validation_particles, h.validation_particles);
  EXPECT_EQ(g.validation_scale, h.validation_scale);
  EXPECT_EQ(g.validation_rounds, h.validation_rounds);
  EXPECT_EQ(g.estimate_particles, h.estimate_particles);
  EXPECT_EQ(g.shorten_checks, 9);
  EXPECT_EQ(g.shorten_guard, 77);
  EXPECT_EQ(g.config_text, h.config_text);
  EXPECT_EQ(g.execution, "goal-held");
  EXPECT_EQ(g.shard, h.shard);
  EXPECT_EQ(g.trajectories_total, h.trajectories_total);
  EXPECT_EQ(g.format_version, kPlansFormatVersion);
  ASSERT_EQ(f.plans.size(), plans.size());
  for (std::size_t i = 0; i < plans.size(); ++i) {
    const StoredPlan &a = plans[i], &b = f.plans[i];
    EXPECT_EQ(b.index, a.index);
    EXPECT_EQ(b.status, a.status);
    EXPECT_EQ(b.metrics.iterations, a.metrics.iterations);
    EXPECT_EQ(b.metrics.nodes, a.metrics.nodes);
    EXPECT_EQ(b.metrics.goal_fraction, a.metrics.goal_fraction);
    EXPECT_EQ(b.metrics.grid_cells, a.metrics.grid_cells);
    EXPECT_EQ(b.metrics.rejected, a.metrics.rejected);
    EXPECT_EQ(b.metrics.shorten.checks, 4);
    EXPECT_EQ(b.metrics.shorten.accepted, 2);
    EXPECT_EQ(b.metrics.shorten.duration_before_s, 3.75);
    EXPECT_EQ(b.metrics.shorten.check_trials, 40);
    EXPECT_EQ(b.metrics.shorten.check_successes_before, 37);
    EXPECT_EQ(b.metrics.shorten.check_successes_after, 38);
    EXPECT_EQ(b.metrics.shorten.guard.trials, 100);
    EXPECT_EQ(b.metrics.shorten.guard.searched_successes, 61);
    EXPECT_EQ(b.metrics.shorten.guard.shortened_successes, 60);
    EXPECT_TRUE(b.metrics.shorten.guard.reverted);
    ASSERT_EQ(b.particles.size(), a.particles.size());
    for (std::size_t k = 0; k < a.particles.size(); ++k) {
      EXPECT_EQ(b.particles[k].offset_x_m, a.particles[k].offset_x_m) << "particle " << k;
      EXPECT_EQ(b.particles[k].offset_y_m, a.particles[k].offset_y_m) << "particle " << k;
      EXPECT_EQ(b.particles[k].friction, a.particles[k].friction) << "particle " << k;
      EXPECT_EQ(b.particles[k].stiffness_Nm_per_rad, a.particles[k].stiffness_Nm_per_rad) << "particle " << k;
      EXPECT_EQ(b.particles[k].damping_Nms_per_rad, a.particles[k].damping_Nms_per_rad) << "particle " << k;
    }
    EXPECT_EQ(b.final_goal_distance_m, a.final_goal_distance_m);
  }
}

// A header for the PlanWriter tests: shard 2/3 of 9 trajectories (indices 3 to 5).
PlanFileHeader WriterHeader() {
  PlanFileHeader h;
  h.provenance = SampleProvenance();
  h.method = "mbest";
  h.particles = 4;
  h.seed = 11;
  h.time_budget_s = 0;
  h.max_iterations = 500;
  h.draw_scale = "log-uniform";
  h.design = "lhs";
  h.validation_particles = 40;
  h.validation_scale = "uniform";
  h.validation_rounds = 2;
  h.estimate_particles = 100;
  h.shorten_checks = 3;
  h.shorten_guard = 50;
  h.config_text = "particles = 4\n";
  h.execution = "goal-held";
  h.ends_at_insertion = 0;  // held to the plan's end
  h.shard = Shard{2, 3};
  h.trajectories_total = 9;
  return h;
}

// A run stopped after one trajectory, with the next one half written: the .tmp is no plans file yet,
// --resume gets the finished trajectory back, drops the half-written one, and the finished file equals
// one written at once (every dataset and attribute, reports/h5_compare.py).
TEST(PlanWriterTest, AStoppedFileResumesToTheFileWrittenAtOnce) {
  const PlanFileHeader h = WriterHeader();
  const std::vector<StoredPlan> plans = {SamplePlan(3, 3, 5), SamplePlan(4, 2, 4), SamplePlan(5, 1, 3)};
  const std::string whole = Temp("writer_whole.h5"), path = Temp("writer_resumed.h5");
  WritePlanFile(whole, h, plans);
  {
    PlanWriter w(path, h, /*resume=*/false);
    EXPECT_EQ(w.begin(), 3);
    EXPECT_EQ(w.end(), 6);
    EXPECT_THROW(w.Append(plans[1]), std::logic_error);  // not the next trajectory
    w.Append(plans[0]);
    EXPECT_THROW(w.Finish(), std::logic_error);
  }  // stopped: PATH.tmp stays
  EXPECT_FALSE(fs::exists(path));
  ASSERT_TRUE(fs::exists(path + ".tmp"));
  try {
    ReadPlanFile(path + ".tmp");
    ADD_FAILURE() << "an unfinished file was read";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path + ".tmp: /: an unfinished plans file"), std::string::npos) << e.what();
  }
  {  // a kill while trajectory 4 was written: its group is there, the count is not raised
    const h5::Node f = h5::OpenFile(path + ".tmp", /*writable=*/true);
    const h5::Node g = f.OpenGroup("trajectories").CreateGroup("000004");
    g.Write("junk", std::vector<double>{1, 2, 3}, {3});
  }
  PlanWriter w(path, h, /*resume=*/true);
  EXPECT_EQ(w.resumed(), 1);
  EXPECT_EQ(w.next(), 4);
  ASSERT_EQ(w.plans().size(), 1u);
  EXPECT_EQ(w.plans()[0].reference.points.size(), plans[0].reference.points.size());
  EXPECT_EQ(w.plans()[0].particles.size(), plans[0].particles.size());
  w.Append(plans[1]);
  w.Append(plans[2]);
  w.Finish();
  EXPECT_FALSE(fs::exists(path + ".tmp"));
  const ShellResult r = Shell("/usr/bin/python3 " + std::string(RCAP_SOURCE_DIR) + "/reports/h5_compare.py " + whole +
                              " " + path);
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(ReadPlanFile(path).plans.size(), 3u);
  // Negative control: the comparison sees a trajectory planned differently.
  std::vector<StoredPlan> other = plans;
  other[1].reference.points[2].q(3) += 1e-12;
  const std::string changed = Temp("writer_changed.h5");
  WritePlanFile(changed, h, other);
  EXPECT_EQ(Shell("/usr/bin/python3 " + std::string(RCAP_SOURCE_DIR) + "/reports/h5_compare.py " + whole + " " +
                  changed).code, 1);
}

// Resuming a .tmp made by another run is refused for every setting that changes results, naming the
// .tmp and the attribute; the .tmp is left as it was.
TEST(PlanWriterTest, ResumeRefusesATmpOfAnotherRunNamingTheAttribute) {
  const PlanFileHeader h = WriterHeader();
  const std::string path = Temp("writer_other_run.h5");
  {
    PlanWriter w(path, h, /*resume=*/false);
    w.Append(SamplePlan(3, 3, 5));
  }
  using Edit = void (*)(PlanFileHeader&);
  const std::vector<std::pair<std::string, Edit>> cases = {
      {"scenario", [](PlanFileHeader& x) { x.provenance.scenario = "gear"; }},
      {"scenario_ini", [](PlanFileHeader& x) { x.provenance.scenario_ini += "# edited\n"; }},
      {"model_fingerprint_fnv1a64", [](PlanFileHeader& x) { x.provenance.model.fingerprint = "fedcba9876543210"; }},
      {"rcap_version", [](PlanFileHeader& x) { x.provenance.rcap_version = "0.2.0 (other)"; }},
      {"mujoco_version", [](PlanFileHeader& x) { x.provenance.mujoco_version = "2.3.0"; }},
      {"method", [](PlanFileHeader& x) { x.method = "best"; }},
      {"particles", [](PlanFileHeader& x) { x.particles = 5; }},
      {"seed", [](PlanFileHeader& x) { x.seed = 12; }},
      {"time_budget_s", [](PlanFileHeader& x) { x.time_budget_s = 1e-9; }},
      {"max_iterations", [](PlanFileHeader& x) { x.max_iterations = 501; }},
      {"draw_scale", [](PlanFileHeader& x) { x.draw_scale = "uniform"; }},
      {"design", [](PlanFileHeader& x) { x.design = "random"; }},
      {"validation_particles", [](PlanFileHeader& x) { x.validation_particles = 41; }},
      {"validation_scale", [](PlanFileHeader& x) { x.validation_scale = "log-uniform"; }},
      {"validation_rounds", [](PlanFileHeader& x) { x.validation_rounds = 3; }},
      {"estimate_particles", [](PlanFileHeader& x) { x.estimate_particles = 99; }},
      {"shorten_checks", [](PlanFileHeader& x) { x.shorten_checks = 0; }},
      {"shorten_guard", [](PlanFileHeader& x) { x.shorten_guard = 7; }},
      {"config", [](PlanFileHeader& x) { x.config_text = "particles = 5\n"; }},
      {"execution", [](PlanFileHeader& x) { x.execution = "open-loop"; }},
      {"execution_ends_at_insertion", [](PlanFileHeader& x) { x.ends_at_insertion = 1; }},
      {"trajectories_total", [](PlanFileHeader& x) { x.trajectories_total = 10; }},
      {"shard_count", [](PlanFileHeader& x) { x.shard = Shard{2, 4}; }},
      {"shard_index", [](PlanFileHeader& x) { x.shard = Shard{3, 3}; }},
  };
  const std::string before = FileHash(path + ".tmp");
  for (const auto& [attribute, edit] : cases) {
    PlanFileHeader other = h;
    edit(other);
    try {
      PlanWriter w(path, other, /*resume=*/true);
      ADD_FAILURE() << attribute << ": resumed";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(path + ".tmp: /: cannot resume: '" + attribute + "' differs"),
                std::string::npos) << e.what();
    }
    EXPECT_FALSE(fs::exists(path));
    EXPECT_EQ(FileHash(path + ".tmp"), before) << attribute;
  }
  // The command line is no setting: a resumed run is typed with --resume.
  PlanFileHeader typed = h;
  typed.provenance.command_line += " --resume";
  EXPECT_EQ(PlanWriter(path, typed, /*resume=*/true).resumed(), 1);
}

// What the reader refuses is not written: execution_ends_at_insertion 1 with open loop, or a value
// other than -1, 0, 1; refused before any file is touched.
TEST(PlanWriterTest, RefusesAnEndingTheReaderWouldRefuse) {
  const std::string path = Temp("writer_bad_ending.h5");
  fs::remove(path);
  for (auto [execution, ends] : {std::pair<const char*, std::int64_t>{"open-loop", 1}, {"open-loop", -1}, {"goal-held", 2}, {"goal-held", -2},
                               {"goal_held", 0}}) {
    PlanFileHeader h = WriterHeader();
    h.execution = execution;
    h.ends_at_insertion = ends;
    try {
      PlanWriter w(path, h, /*resume=*/false);
      ADD_FAILURE() << execution << " " << ends << ": written";
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()).rfind(path + ": execution", 0), 0u) << e.what();  // the file, then the field
    }
    EXPECT_FALSE(fs::exists(path) || fs::exists(path + ".tmp")) << execution << " " << ends;
  }
  PlanFileHeader ok = WriterHeader();
  ok.ends_at_insertion = 1;  // goal-held
  WritePlanFile(path, ok, {SamplePlan(3, 3, 5), SamplePlan(4, 2, 4), SamplePlan(5, 1, 3)});
  EXPECT_EQ(ReadPlanFile(path).header.ends_at_insertion, 1);
}

// The run fields rcap-merge and --resume compare, in the order they name the first that differs, as
// text: integers in decimal (the seed as unsigned, even above 2^63), doubles in full precision,
// shorten_checks -1 when not recorded; a file read back gives the same fields.
TEST(PlanFileTest, RunFieldsKeepTheirOrderAndText) {
  PlanFileHeader h = WriterHeader();
  h.seed = 0xfedcba9876543210ull;
  h.time_budget_s = 0.1;
  h.shorten_checks = -1;
  h.shorten_guard = -1;
  h.execution = "goal-held";
  h.ends_at_insertion = 1;
  const auto fields = PlanRunFields(h);
  const std::vector<std::string> names = {
      "scenario", "scenario_ini", "model_fingerprint_fnv1a64", "rcap_version", "mujoco_version", "method",
      "particles", "seed", "time_budget_s", "max_iterations", "draw_scale", "design", "validation_particles",
      "validation_scale", "validation_rounds", "estimate_particles", "shorten_checks", "shorten_guard", "config", "execution",
      "execution_ends_at_insertion", "trajectories_total", "shard_count"};
  ASSERT_EQ(fields.size(), names.size());
  std::map<std::string, std::string> text;
  for (std::size_t i = 0; i < names.size(); ++i) {
    EXPECT_EQ(fields[i].first, names[i]);
    text[fields[i].first] = fields[i].second;
  }
  EXPECT_EQ(text["scenario"], h.provenance.scenario);
  EXPECT_EQ(text["model_fingerprint_fnv1a64"], h.provenance.model.fingerprint);
  EXPECT_EQ(text["method"], "mbest");
  EXPECT_EQ(text["particles"], "4");
  EXPECT_EQ(text["seed"], "18364758544493064720");
  EXPECT_EQ(text["time_budget_s"], "0.10000000000000001");
  EXPECT_EQ(text["validation_scale"], "uniform");
  EXPECT_EQ(text["shorten_checks"], "-1");
  EXPECT_EQ(text["config"], "particles = 4\n");
  EXPECT_EQ(text["execution"], "goal-held");
  EXPECT_EQ(text["execution_ends_at_insertion"], "1");
  EXPECT_EQ(text["trajectories_total"], "9");
  EXPECT_EQ(text["shard_count"], "3");

  const std::string path = Temp("run_fields.h5");
  WritePlanFile(path, h, {SamplePlan(3, 3, 5), SamplePlan(4, 2, 4), SamplePlan(5, 1, 3)});
  const PlanFile f = ReadPlanFile(path);
  EXPECT_EQ(f.header.seed, h.seed);
  EXPECT_EQ(f.header.shorten_checks, -1);
  EXPECT_FALSE(h5::OpenFile(path).HasAttr("shorten_checks"));  // not recorded: absent
  EXPECT_EQ(f.header.shorten_guard, -1);
  EXPECT_FALSE(h5::OpenFile(path).HasAttr("shorten_guard"));
  EXPECT_EQ(PlanRunFields(f.header), fields);
}

// A .tmp HDF5 cannot open is started over with --resume (damaged_tmp() says why); one that opens but
// is no unfinished plans file (a finished plans file, an outcomes file) is refused naming it.
TEST(PlanWriterTest, ADamagedTmpIsStartedOverAForeignOneRefused) {
  const PlanFileHeader h = WriterHeader();
  const std::string path = Temp("writer_damaged.h5");
  std::ofstream(path + ".tmp") << "not an HDF5 file";
  {
    PlanWriter w(path, h, /*resume=*/true);
    EXPECT_NE(w.damaged_tmp().find(path + ".tmp: not an HDF5 file"), std::string::npos) << w.damaged_tmp();
    EXPECT_EQ(w.resumed(), 0);
    EXPECT_EQ(w.next(), 3);
  }
  WritePlanFile(path + ".tmp", h, {SamplePlan(3, 3, 5), SamplePlan(4, 2, 4), SamplePlan(5, 1, 3)});
  ASSERT_TRUE(fs::exists(path + ".tmp"));
  try {
    PlanWriter w(path, h, /*resume=*/true);
    ADD_FAILURE() << "a finished file was resumed";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path + ".tmp: /: cannot resume: not the .tmp of an unfinished run"),
              std::string::npos) << e.what();
  }
  {  // without --resume, an existing .tmp is replaced
    PlanWriter w(path, h, /*resume=*/false);
    EXPECT_TRUE(w.replaced_tmp());
    EXPECT_EQ(w.resumed(), 0);
  }
}

// The rejection reasons' names live in one table: RejectionName and the plans file's columns derive
// from it, one `rejected_NAME` summary column and trajectory attribute per counted reason.
TEST(PlanFileTest, RejectionNamesComeFromOneTable) {
  EXPECT_STREQ(RejectionName(Rejection::kNone), "none");
  ASSERT_EQ(kRejectionReasons.size(), static_cast<std::size_t>(Rejection::kCount) - 1);
  const std::vector<std::string> summary = PlanSummaryColumns(), attributes = PlanTrajectoryAttributes();
  std::set<std::string> names;
  for (const RejectionReason& r : kRejectionReasons) {
    EXPECT_STREQ(RejectionName(r.reason), r.name);
    EXPECT_TRUE(names.insert(r.name).second) << r.name << " twice";
    const std::string column = std::string("rejected_") + r.name;
    EXPECT_EQ(std::count(summary.begin(), summary.end(), column), 1) << column;
    EXPECT_EQ(std::count(attributes.begin(), attributes.end(), column), 1) << column;
  }
  EXPECT_STREQ(RejectionName(Rejection::kContactForce), "contact_force");
  EXPECT_STREQ(RejectionName(Rejection::kIkFailure), "ik_failure");
}

herr_t CollectAttribute(hid_t, const char* name, const H5A_info_t*, void* out) {
  static_cast<std::vector<std::string>*>(out)->push_back(name);
  return 0;
}
std::vector<std::string> Sorted(std::vector<std::string> v) {
  std::sort(v.begin(), v.end());
  return v;
}

// The file holds exactly what the tables list (so the listing the doc is checked against is the
// file's): /summary's datasets, a trajectory's attributes and its groups' datasets.
TEST(PlanFileTest, TheFileHoldsExactlyTheTablesColumns) {
  PlanFileHeader h;
  h.provenance = SampleProvenance();
  h.method = "mbest";
  const std::string path = Temp("schema.h5");
  WritePlanFile(path, h, {SamplePlan(0, 3, 5), SamplePlan(1, 2, 4)});
  const h5::Node f = h5::OpenFile(path);
  EXPECT_EQ(Sorted(f.OpenGroup("summary").Children()), Sorted(PlanSummaryColumns()));
  const h5::Node all = f.OpenGroup("trajectories");
  for (const std::string& name : all.Children()) {
    const h5::Node g = all.OpenGroup(name);
    std::vector<std::string> attributes;
    hsize_t at = 0;
    ASSERT_GE(H5Aiterate2(g.id(), H5_INDEX_NAME, H5_ITER_INC, &at, CollectAttribute, &attributes), 0);
    EXPECT_EQ(Sorted(attributes), Sorted(PlanTrajectoryAttributes())) << name;
    std::vector<std::string> datasets;
    for (const std::string& group : g.Children()) {
      for (const std::string& d : g.OpenGroup(group).Children()) datasets.push_back(group + "/" + d);
    }
    EXPECT_EQ(Sorted(datasets), Sorted(PlanTrajectoryDatasets())) << name;
  }
}

// Every column round-trips: a file read and written again equals the file (every dataset and
// attribute, reports/h5_compare.py; derived columns are recomputed from what was read).
TEST(PlanFileTest, AFileReadAndWrittenAgainIsTheSame) {
  PlanFileHeader h;
  h.provenance = SampleProvenance();
  h.method = "mbest";
  h.shorten_checks = 4;
  h.shard = Shard{2, 2};
  h.trajectories_total = 4;
  std::vector<StoredPlan> plans = {SamplePlan(2, 3, 2500), SamplePlan(3, 1, 7)};
  for (StoredPlan& p : plans) {
    for (int r = 1; r < static_cast<int>(Rejection::kCount); ++r) p.metrics.rejected[r] = 7 * r + p.index;
    p.metrics.shorten = ShortenRecord{4, 2, 3.75, 40, 37, 38, ShortenGuard{}};
  }
  plans[1].estimate = RobustnessEstimate{};  // trials 0: NaN bounds
  const std::string first = Temp("again_1.h5"), second = Temp("again_2.h5");
  WritePlanFile(first, h, plans);
  const PlanFile f = ReadPlanFile(first);
  WritePlanFile(second, f.header, f.plans);
  const ShellResult r = Shell("/usr/bin/python3 " + std::string(RCAP_SOURCE_DIR) + "/reports/h5_compare.py " + first +
                              " " + second);
  EXPECT_EQ(r.code, 0) << r.output;
  for (std::size_t i = 0; i < plans.size(); ++i) {  // the timings h5_compare skips
    EXPECT_EQ(f.plans[i].metrics.wall_time_s, plans[i].metrics.wall_time_s);
    ASSERT_EQ(f.plans[i].metrics.progress.size(), plans[i].metrics.progress.size());
    for (std::size_t k = 0; k < plans[i].metrics.progress.size(); ++k) {
      EXPECT_EQ(f.plans[i].metrics.progress[k].elapsed_s, plans[i].metrics.progress[k].elapsed_s);
    }
  }
}

// docs/FORMATS.md lists every dataset and trajectory attribute the plans file writes.
TEST(PlanFileTest, FormatsDocListsEveryColumn) {
  std::ifstream in(std::string(RCAP_SOURCE_DIR) + "/docs/FORMATS.md");
  const std::string doc((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_FALSE(doc.empty());
  const std::size_t summary_at = doc.find("`/summary/`"), trajectories_at = doc.find("`/trajectories/NNNNNN/`");
  const std::size_t table_at = doc.find("| dataset | shape |", trajectories_at), end = doc.find("## Provenance");
  ASSERT_TRUE(summary_at < trajectories_at && trajectories_at < table_at && table_at < end);
  const std::string summary = doc.substr(summary_at, trajectories_at - summary_at);
  const std::string attributes = doc.substr(trajectories_at, table_at - trajectories_at);
  const std::string groups = doc.substr(table_at, end - table_at);
  const std::vector<std::string> columns = PlanSummaryColumns();
  for (const std::string& name : columns) {
    EXPECT_NE(summary.find("`" + name + "`"), std::string::npos) << "summary/" << name << " is not documented";
  }
  // A trajectory's attributes repeat the summary row; the others are listed with the group.
  for (const std::string& name : PlanTrajectoryAttributes()) {
    if (std::count(columns.begin(), columns.end(), name)) continue;
    EXPECT_NE(attributes.find("`" + name + "`"), std::string::npos) << "attribute " << name << " is not documented";
  }
  // A group's datasets: in the table rows of the group, as `group/name` or `name`.
  for (const std::string& path : PlanTrajectoryDatasets()) {
    const std::string group = path.substr(0, path.find('/')), name = path.substr(path.find('/') + 1);
    bool found = false;
    std::istringstream lines(groups);
    for (std::string line; std::getline(lines, line);) {
      if (line.rfind("| `" + group + "/", 0) != 0) continue;
      found = found || line.find("`" + path + "`") != std::string::npos ||
              line.find("`" + name + "`") != std::string::npos;
    }
    EXPECT_TRUE(found) << path << " is not documented";
  }
  // The progress group's attributes (the key matrix's names and senses) and the columns older
  // versions held the keys in: in the group's rows.
  std::vector<std::string> progress_names = PlanProgressAttributes();
  for (const std::string& name : PlanLegacyProgressColumns()) progress_names.push_back(name);
  for (const std::string& name : progress_names) {
    bool found = false;
    std::istringstream lines(groups);
    for (std::string line; std::getline(lines, line);) {
      found = found || (line.rfind("| `progress/", 0) == 0 && line.find("`" + name + "`") != std::string::npos);
    }
    EXPECT_TRUE(found) << "progress/" << name << " is not documented";
  }
}

// The progress group stores the key matrix with the keys' names and senses, as the plan has them.
TEST(PlanFileTest, ProgressKeysAreAMatrixWithTheirNamesAndSenses) {
  PlanFileHeader h;
  h.provenance = SampleProvenance();
  h.method = "mbest";
  const std::string path = Temp("progress_keys.h5");
  WritePlanFile(path, h, {SamplePlan(0, 3, 4)});
  {
    const h5::Node g = h5::OpenFile(path).OpenGroup("trajectories/000000/progress");
    EXPECT_EQ(g.StringAttr("key_names"), "entered_count,near_count,goal_fraction,mean_goal_distance_m");
    EXPECT_EQ(g.StringAttr("key_senses"), "larger,larger,larger,smaller");
    std::vector<hsize_t> dims;
    const std::vector<double> keys = g.ReadDoubles("keys", &dims);
    EXPECT_EQ(dims, (std::vector<hsize_t>{3, 4}));
    EXPECT_EQ(keys[4 * 2 + 1], 4.0) << "row 2, key near_count";
    EXPECT_EQ(keys[4 * 2 + 3], 0.02 - 0.001 * 2) << "row 2, key mean_goal_distance_m";
    EXPECT_FALSE(g.Has("goal_fraction")) << "no key has a column of its own";
  }
  // A damaged group is refused, naming the group and what is wrong.
  auto refusal = [&](const std::function<void(const h5::Node&)>& damage) {
    const std::string bad = Temp("progress_keys_bad.h5");
    fs::copy_file(path, bad, fs::copy_options::overwrite_existing);
    damage(h5::OpenFile(bad, /*writable=*/true).OpenGroup("trajectories/000000/progress"));
    try {
      ReadPlanFile(bad);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("read");
  };
  EXPECT_NE(refusal([](const h5::Node& g) { g.SetAttr("key_senses", std::string("larger,larger,best,smaller")); })
                .find("/trajectories/000000/progress: attribute 'key_senses': key 'goal_fraction' has sense 'best'"),
            std::string::npos);
  EXPECT_NE(refusal([](const h5::Node& g) { g.SetAttr("key_names", std::string("a,b,c")); })
                .find("attribute 'key_senses' lists 4 senses for 3 key names"),
            std::string::npos);
  EXPECT_NE(refusal([](const h5::Node& g) {
              g.SetAttr("key_names", std::string("a,b,c"));
              g.SetAttr("key_senses", std::string("larger,larger,larger"));
            }).find("dataset 'keys' has the wrong shape (expected 3 x 3"),
            std::string::npos);
  EXPECT_NE(refusal([](const h5::Node& g) { g.SetAttr("key_names", std::string("a,b,a,c")); })
                .find("attribute 'key_names' lists 'a' twice"),
            std::string::npos);
  EXPECT_NE(refusal([](const h5::Node& g) { g.Remove("keys"); }).find("missing dataset 'keys'"), std::string::npos);
}

// Version 3 files stored the four keys of the ranking as columns: they read as keys of those names.
TEST(PlanFileTest, VersionThreeProgressColumnsReadAsNamedKeys) {
  PlanFileHeader h;
  h.provenance = SampleProvenance();
  h.method = "mbest";
  const StoredPlan written = SamplePlan(0, 3, 4);
  const std::string path = Temp("v3_progress.h5"), v4 = Temp("v3_progress_as_v4.h5");
  WritePlanFile(path, h, {written});
  fs::copy_file(path, v4, fs::copy_options::overwrite_existing);
  {  // the version 3 layout, written with the h5 helpers
    const h5::Node f = h5::OpenFile(path, /*writable=*/true);
    f.SetAttr("format_version", std::int64_t{3});
    const h5::Node g = f.OpenGroup("trajectories/000000/progress");
    g.Remove("keys");
    g.RemoveAttr("key_names");
    g.RemoveAttr("key_senses");
    std::vector<std::int64_t> entered, near;
    std::vector<double> fraction, mean;
    for (const ProgressRecord& r : written.metrics.progress) {
      entered.push_back(static_cast<std::int64_t>(r.keys[0]));
      near.push_back(static_cast<std::int64_t>(r.keys[1]));
      fraction.push_back(r.keys[2]);
      mean.push_back(r.keys[3]);
    }
    g.Write("entered_count", entered, {entered.size()});
    g.Write("near_count", near, {near.size()});
    g.Write("goal_fraction", fraction, {fraction.size()});
    g.Write("mean_goal_distance_m", mean, {mean.size()});
  }
  const PlanFile v3 = ReadPlanFile(path);
  EXPECT_EQ(v3.header.format_version, 3);
  ASSERT_EQ(v3.plans.size(), 1u);
  const PlannerMetrics& m = v3.plans[0].metrics;
  ASSERT_EQ(m.progress_keys.size(), 4u);
  EXPECT_EQ(PlanLegacyProgressColumns(),
            (std::vector<std::string>{"entered_count", "near_count", "goal_fraction", "mean_goal_distance_m"}));
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_EQ(m.progress_keys[k].name, PlanLegacyProgressColumns()[k]);
    EXPECT_EQ(m.progress_keys[k].sense, written.metrics.progress_keys[k].sense);
  }
  ASSERT_EQ(m.progress.size(), 3u);
  for (std::size_t r = 0; r < 3; ++r) {
    EXPECT_EQ(m.progress[r].iteration, written.metrics.progress[r].iteration);
    EXPECT_EQ(m.progress[r].node, written.metrics.progress[r].node);
    EXPECT_EQ(m.progress[r].keys, written.metrics.progress[r].keys) << "record " << r;
  }
  // reports/h5_compare.py compares the two layouts by content: the same plans.
  const ShellResult same = Shell("/usr/bin/python3 " + std::string(RCAP_SOURCE_DIR) + "/reports/h5_compare.py " + path +
                                 " " + v4);
  EXPECT_EQ(same.code, 0) << same.output;
  EXPECT_NE(same.output.find("old progress columns compared with the new key matrix by name"), std::string::npos)
      << same.output;
  // A version 3 file whose progress group lacks a column is refused, naming it.
  {
    const h5::Node f = h5::OpenFile(path, /*writable=*/true);
    f.OpenGroup("trajectories/000000/progress").Remove("near_count");
  }
  try {
    ReadPlanFile(path);
    ADD_FAILURE() << "a version 3 progress group without near_count was read";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("near_count"), std::string::npos) << e.what();
  }
}

// Version 1 files (before validation and estimates) are read; newer versions are refused.
TEST(PlanFileTest, VersionOneIsReadNewerIsRefused) {
  PlanFileHeader h;
  h.provenance = SampleProvenance();
  h.method = "best";
  const std::string path = Temp("v1.h5");
  WritePlanFile(path, h, {SamplePlan(0, 2, 10)});
  {
    const h5::Node f = h5::OpenFile(path, /*writable=*/true);
    f.SetAttr("format_version", std::int64_t{1});
  }
  const PlanFile v1 = ReadPlanFile(path);
  ASSERT_EQ(v1.plans.size(), 1u);
  EXPECT_EQ(v1.header.design, "");
  EXPECT_TRUE(v1.plans[0].metrics.validation.empty());
  EXPECT_EQ(v1.plans[0].estimate.trials, 0);
  EXPECT_TRUE(std::isnan(v1.plans[0].estimate.rate()));
  EXPECT_EQ(v1.plans[0].particles.size(), 4u);
  EXPECT_FALSE(v1.header.provenance.model.recorded());
  EXPECT_EQ(v1.header.provenance.scenario, "peg");
  {
    const h5::Node f = h5::OpenFile(path, /*writable=*/true);
    f.SetAttr("format_version", kPlansFormatVersion + 1);
  }
  try {
    ReadPlanFile(path);
    ADD_FAILURE() << "a newer version was read";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("format version " + std::to_string(kPlansFormatVersion + 1) + " is not supported"),
              std::string::npos) << e.what();
  }
}

// Root attributes added without a version step may be absent and read as their defaults
// (validation_scale "", shorten_checks not recorded, execution open-loop, a whole run); the shard
// attributes go together: with `shard_count`, the other two are required. A required one is named.
TEST(PlanFileTest, RootAttributesAddedWithoutAVersionStepMayBeAbsent) {
  PlanFileHeader h;
  h.provenance = SampleProvenance();
  h.method = "mbest";
  h.validation_scale = "uniform";
  h.shorten_checks = 5;
  h.execution = "goal-held";
  h.ends_at_insertion = 1;
  const std::string path = Temp("optional_root.h5");
  auto without = [&](const std::vector<std::string>& names) {
    WritePlanFile(path, h, {SamplePlan(0, 2, 10)});
    const h5::Node f = h5::OpenFile(path, /*writable=*/true);
    for (const std::string& name : names) f.RemoveAttr(name);
  };
  without({"validation_scale", "shorten_checks", "execution", "execution_ends_at_insertion", "shard_index",
           "shard_count", "trajectories_total"});
  const PlanFileHeader old = ReadPlanFile(path).header;
  EXPECT_EQ(old.validation_scale, "");
  EXPECT_EQ(old.shorten_checks, -1);
  EXPECT_EQ(old.execution, "open-loop");
  EXPECT_EQ(old.ends_at_insertion, 0);
  EXPECT_EQ(old.shard, Shard{});
  // Goal-held without it: not recorded (-1), and a header that does not record it writes no attribute.
  without({"execution_ends_at_insertion"});
  EXPECT_EQ(ReadPlanFile(path).header.ends_at_insertion, -1);
  {
    PlanFileHeader unrecorded = h;
    unrecorded.ends_at_insertion = -1;
    WritePlanFile(path, unrecorded, {SamplePlan(0, 2, 10)});
    EXPECT_FALSE(h5::OpenFile(path).HasAttr("execution_ends_at_insertion"));
    EXPECT_EQ(ReadPlanFile(path).header.ends_at_insertion, -1);
  }
  EXPECT_EQ(old.trajectories_total, 1);
  EXPECT_EQ(old.method, "mbest");
  without({"shard_count"});  // shard_index and trajectories_total alone are not looked at
  EXPECT_EQ(ReadPlanFile(path).header.shard, Shard{});
  for (const char* name : {"shard_index", "trajectories_total", "config", "method", "seed"}) {
    without({name});
    try {
      ReadPlanFile(path);
      ADD_FAILURE() << name << ": read without it";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("missing attribute '") + name + "'"), std::string::npos)
          << e.what();
    }
  }
}

// Files written before keep_goal existed have no rejected_left_goal attribute: read as none.
TEST(PlanFileTest, ARejectionReasonAFileLacksReadsAsZero) {
  PlanFileHeader h;
  h.provenance = SampleProvenance();
  h.method = "mbest";
  const std::string path = Temp("no_left_goal.h5");
  WritePlanFile(path, h, {SamplePlan(0, 2, 10)});
  EXPECT_EQ(ReadPlanFile(path).plans[0].metrics.rejected[static_cast<int>(Rejection::kLeftGoal)], 5);
  {
    const h5::Node f = h5::OpenFile(path, /*writable=*/true);
    const h5::Node g = f.OpenGroup("trajectories").OpenGroup(f.OpenGroup("trajectories").Children().front());
    ASSERT_GE(H5Adelete(g.id(), "rejected_left_goal"), 0);
  }
  const PlanFile old = ReadPlanFile(path);
  EXPECT_EQ(old.plans[0].metrics.rejected[static_cast<int>(Rejection::kLeftGoal)], 0);
  EXPECT_EQ(old.plans[0].metrics.rejected[static_cast<int>(Rejection::kContactForce)], 3);
}

// Version 2 files (before the model was recorded) are read without it, as rcap 0.x wrote them: no
// fingerprint attribute, no /mjcf group. A version 3 file without them is damaged, and named.
TEST(PlanFileTest, VersionTwoIsReadWithoutAModel) {
  PlanFileHeader h;
  h.provenance = SampleProvenance();
  h.method = "mbest";
  const std::string path = Temp("v2.h5");
  WritePlanFile(path, h, {SamplePlan(0, 2, 10)});
  {
    const h5::Node f = h5::OpenFile(path, /*writable=*/true);
    ASSERT_GE(H5Adelete(f.id(), kModelFingerprintAttr), 0);
  }
  try {
    ReadPlanFile(path);
    ADD_FAILURE() << "a version 3 file without a fingerprint was read";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(path), std::string::npos) << m;
    EXPECT_NE(m.find("missing attribute 'model_fingerprint_fnv1a64'"), std::string::npos) << m;
  }
  {
    const h5::Node f = h5::OpenFile(path, /*writable=*/true);
    ASSERT_GE(H5Ldelete(f.id(), "mjcf", H5P_DEFAULT), 0);
    f.SetAttr("format_version", std::int64_t{2});
  }
  const PlanFile v2 = ReadPlanFile(path);
  EXPECT_EQ(v2.header.format_version, 2);
  EXPECT_FALSE(v2.header.provenance.model.recorded());
  EXPECT_TRUE(v2.header.provenance.model.files.empty());
  EXPECT_EQ(v2.header.provenance.scenario_ini, h.provenance.scenario_ini);
  EXPECT_EQ(v2.header.provenance.command_line, h.provenance.command_line);
  EXPECT_EQ(v2.header.design, h.design);
  ASSERT_EQ(v2.plans.size(), 1u);
  EXPECT_EQ(v2.plans[0].metrics.validation.size(), 2u);
}

TEST(PlanFileTest, BadFilesAreNamed) {
  const std::string text = Temp("not_hdf5.h5");
  std::ofstream(text) << "hello";
  try {
    ReadPlanFile(text);
    ADD_FAILURE() << "read a text file";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(text + ": not an HDF5 file"), std::string::npos) << e.what();
  }
  const std::string other = Temp("other.h5");
  {
    h5::Node f = h5::CreateFile(other);
    f.SetAttr("format", std::string("something-else"));
  }
  try {
    ReadPlanFile(other);
    ADD_FAILURE() << "read a foreign HDF5 file";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("not an rcap plans file"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ReadPlanFile(Temp("missing.h5")), std::runtime_error);
}

TEST(PlanFileTest, CsvHasUnitsAndOneRowPerControlStep) {
  const StoredPlan p = SamplePlan(0, 2, 4);
  const std::string csv = ReferenceCsv(p);
  EXPECT_NE(csv.find("q in rad, qd in rad/s, qdd in rad/s^2"), std::string::npos);
  EXPECT_NE(csv.find("t_s,q1_rad,"), std::string::npos);
  EXPECT_NE(csv.find(",qd7_rad_per_s,qdd1_rad_per_s2,"), std::string::npos);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 2 + 4);
  EXPECT_NE(csv.find("\n0.020000,0.003"), std::string::npos) << csv;  // 4th point at t = 4 dt
}

TEST(PlanFileTest, PlanAndExportCommandLines) {
  const std::string out = Temp("cli_plans.h5");
  fs::remove(out);
  const ShellResult plan = Shell(std::string(RCAP_PLAN_EXE) + " --scenario peg --method est --trajectories 2 --seed 3 " +
                         "--time-budget 0 --max-iterations 2000 --out " + out);
  ASSERT_EQ(plan.code, 0) << plan.output;
  EXPECT_NE(plan.output.find("[rcap-plan] peg est: trajectory 2/2"), std::string::npos) << plan.output;
  const PlanFile f = ReadPlanFile(out);
  ASSERT_EQ(f.plans.size(), 2u);
  EXPECT_EQ(f.header.method, "est");
  EXPECT_NE(f.header.provenance.command_line.find("--max-iterations 2000"), std::string::npos);
  EXPECT_NE(f.header.provenance.scenario_ini.find("[friction]"), std::string::npos);
  // The model it was made on: the fingerprint and MJCF texts of data/scenarios/peg.
  const ModelSource peg = ScenarioModelSource(LoadScenario("peg"));
  EXPECT_EQ(f.header.provenance.model.fingerprint, peg.fingerprint);
  ASSERT_EQ(f.header.provenance.model.files.size(), peg.files.size());
  for (std::size_t i = 0; i < peg.files.size(); ++i) {
    EXPECT_EQ(f.header.provenance.model.files[i].path, peg.files[i].path);
    EXPECT_EQ(f.header.provenance.model.files[i].text, peg.files[i].text);
  }
  // The progress history runs from the root to the confirmed goal node, and reports/plan_progress.py
  // tabulates it.
  for (const StoredPlan& p : f.plans) {
    ASSERT_FALSE(p.metrics.progress.empty());
    EXPECT_EQ(p.metrics.progress.front().iteration, 0);
    ASSERT_TRUE(p.solved()) << "EST solves PEG within 2000 iterations";
    EXPECT_EQ(p.metrics.progress.back().iteration, p.metrics.iterations);
    EXPECT_EQ(p.metrics.progress.back().node + 1, p.metrics.nodes);
    const int fraction = p.metrics.ProgressKeyIndex("goal_fraction");
    ASSERT_GE(fraction, 0);
    EXPECT_EQ(p.metrics.progress.back().keys[fraction], 1.0);
  }
  const ShellResult table = Shell("/usr/bin/python3 " + std::string(RCAP_SOURCE_DIR) + "/reports/plan_progress.py " + out);
  ASSERT_EQ(table.code, 0) << table.output;
  EXPECT_NE(table.output.find("peg est N = 1"), std::string::npos) << table.output;
  const std::string row1 = "| 1 | exact | " + std::to_string(f.plans[1].metrics.iterations) + " |";
  EXPECT_NE(table.output.find(row1), std::string::npos) << table.output;

  const std::string csv = Temp("cli_ref.csv");
  const ShellResult exp = Shell(std::string(RCAP_EXPORT_EXE) + " --plans " + out + " --trajectory 1 --out " + csv +
                        " --allow-unsolved");
  ASSERT_EQ(exp.code, 0) << exp.output;
  EXPECT_NE(exp.output.find("scenario peg, model fingerprint " + peg.fingerprint), std::string::npos) << exp.output;
  std::ifstream in(csv);
  std::string line;
  int lines = 0;
  while (std::getline(in, line)) ++lines;
  EXPECT_EQ(lines, 2 + static_cast<int>(f.plans[1].reference.points.size()));

  const ShellResult bad = Shell(std::string(RCAP_PLAN_EXE) + " --method fastest --out " + Temp("never.h5"));
  EXPECT_EQ(bad.code, 1) << bad.output;
  EXPECT_NE(bad.output.find("unknown method 'fastest'"), std::string::npos) << bad.output;
  EXPECT_FALSE(fs::exists(Temp("never.h5")));
  const ShellResult no_budget =
      Shell(std::string(RCAP_PLAN_EXE) + " --time-budget 0 --max-iterations 0 --out " + Temp("never.h5"));
  EXPECT_EQ(no_budget.code, 2) << no_budget.output;
  EXPECT_NE(no_budget.output.find("both 0"), std::string::npos) << no_budget.output;
  // --max-iterations 0 alone leaves the scenario's time budget, which is 0 in peg.ini: no budget.
  const ShellResult no_iterations = Shell(std::string(RCAP_PLAN_EXE) + " --max-iterations 0 --out " + Temp("never.h5"));
  EXPECT_EQ(no_iterations.code, 2) << no_iterations.output;
  EXPECT_NE(no_iterations.output.find("no search budget"), std::string::npos) << no_iterations.output;
  EXPECT_NE(no_iterations.output.find("budget.time_s"), std::string::npos) << no_iterations.output;
  EXPECT_FALSE(fs::exists(Temp("never.h5")));
  const ShellResult missing = Shell(std::string(RCAP_EXPORT_EXE) + " --plans " + Temp("missing.h5") + " --out " + csv);
  EXPECT_EQ(missing.code, 1) << missing.output;
}

}  // namespace
}  // namespace rcap
