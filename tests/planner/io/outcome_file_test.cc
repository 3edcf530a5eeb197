// The outcomes file: round trip and atomic rename.
#include "planner/io/outcome_file.h"

#include <cstdio>
#include <filesystem>
#include <cmath>
#include <fstream>
#include <iterator>

#include <gtest/gtest.h>

#include "planner/io/conditions.h"
#include "tests/planner/io/sample_provenance.h"
#include "tests/support/shell.h"

namespace rcap {
namespace {

namespace fs = std::filesystem;

using testing::ExpectSameProvenance;
using testing::SampleProvenance;

std::string Temp(const std::string& name) { return testing::TempPath("outcome_file_test", name); }

ExecutionOutcome Row(int i) {
  ExecutionOutcome o;
  o.plan = i / 3;
  o.draw = i % 3;
  o.params = ModelParams{1e-4 * i, -2e-4 * i, 0.1 + i, 0, 0};
  o.success = i % 2 == 0;
  o.failure = o.success ? Failure::kNone : Failure::kTorqueLimit;
  o.goal_distance_m = 0.001 * i;
  o.peak_torque_ratio = 0.5;
  o.max_penetration_m = 2e-5;
  o.first_goal_time_s = i % 2 ? NAN : 1.5;
  o.condition = i % 2;
  o.peak_contact_force_N = 12.5 * i;
  return o;
}

TEST(OutcomeFileTest, RoundTripAndAtomicRename) {
  OutcomeFileHeader h;
  h.provenance = SampleProvenance();
  h.plans_hash = "0123456789abcdef";
  h.plans_model_fingerprint = "fedcba9876543210";
  h.vary = "friction";
  h.executions_per_plan = 3;
  h.conditions = "condition,friction,note\nwet,0.1,\ndry,0.5,\n";
  h.executions_per_condition = 2;
  h.total = 7;
  h.intervals = {{"friction", 0.5, 0.0625, 4.0}, {"stiffness", 1.0, 0.125, 8.0}};
  const std::string path = Temp("round_trip.h5");
  fs::remove(path);
  OutcomeWriter w(path, h, false);
  std::vector<ExecutionOutcome> rows;
  for (int i = 0; i < 7; ++i) rows.push_back(Row(i));
  w.Append({rows.begin(), rows.begin() + 4});
  EXPECT_FALSE(fs::exists(path)) << "only PATH.tmp exists until the file is complete";
  EXPECT_THROW(w.Finish(), std::logic_error);
  w.Append({rows.begin() + 4, rows.end()});
  w.Finish();
  EXPECT_FALSE(fs::exists(path + ".tmp"));
  const OutcomeTable t = ReadOutcomeFile(path);
  EXPECT_EQ(t.header.plans_hash, h.plans_hash);
  EXPECT_EQ(t.header.format_version, kOutcomesFormatVersion);
  ExpectSameProvenance(t.header.provenance, h.provenance);
  EXPECT_EQ(t.header.plans_model_fingerprint, "fedcba9876543210");
  EXPECT_EQ(t.header.conditions, h.conditions);
  EXPECT_EQ(t.header.executions_per_condition, 2);
  ASSERT_EQ(t.header.intervals.size(), 2u);
  EXPECT_EQ(t.header.Interval("stiffness", path).max, 8.0);
  EXPECT_EQ(t.header.Interval("friction", path).min, 0.0625);
  EXPECT_EQ(t.header.Interval("friction", path).nominal, 0.5);
  try {
    t.header.Interval("damping", path);
    ADD_FAILURE() << "no damping interval";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no parameter 'damping'"), std::string::npos) << e.what();
  }
  ASSERT_EQ(t.rows.size(), 7u);
  for (int i = 0; i < 7; ++i) {
    EXPECT_EQ(t.rows[i].plan, rows[i].plan);
    EXPECT_EQ(t.rows[i].params.friction, rows[i].params.friction);
    EXPECT_EQ(t.rows[i].failure, rows[i].failure);
    EXPECT_EQ(t.rows[i].success, rows[i].success);
    EXPECT_EQ(t.rows[i].condition, rows[i].condition);
    EXPECT_EQ(std::isnan(t.rows[i].first_goal_time_s), std::isnan(rows[i].first_goal_time_s));
    EXPECT_EQ(t.rows[i].peak_contact_force_N, rows[i].peak_contact_force_N);
    EXPECT_EQ(t.rows[i].params.offset_y_m, rows[i].params.offset_y_m);
    EXPECT_EQ(t.rows[i].draw, rows[i].draw);
  }
}

// Every header field and every column reads back equal, with values that differ from their defaults
// and from row to row; a shard (2/3 of 21 executions: rows 7 to 13) keeps its range.
TEST(OutcomeFileTest, RoundTripsEveryHeaderFieldAndColumn) {
  OutcomeFileHeader h;
  h.provenance = SampleProvenance();
  h.plans_file = "/some/where/plans_mbest_N3.h5";
  h.plans_hash = "0123456789abcdef";
  h.plans_model_fingerprint = "fedcba9876543210";
  h.method = "mbest";
  h.particles = 3;
  h.seed = 987654321;
  h.vary = "stiffness";
  h.executions_per_plan = 7;
  h.conditions = "condition,friction,note\nwet,0.1,oil\ndry,0.5,\n";
  h.executions_per_condition = 3;
  h.settle_time_s = 0.75;
  h.execution = "goal-held";
  h.ends_at_insertion = 1;
  h.total = 7;
  h.shard = Shard{2, 3};
  h.first_execution = 7;
  h.executions_total = 21;
  h.intervals = {{"friction", 0.5, 0.0625, 4.0}, {"stiffness", 1.5, 0.125, 8.0}, {"damping", 0.25, 0.01, 2.0}};
  std::vector<ExecutionOutcome> rows;
  for (int i = 7; i < 14; ++i) {
    ExecutionOutcome o = Row(i);
    o.params.stiffness_Nm_per_rad = 3.0 + i;
    o.params.damping_Nms_per_rad = 0.01 * i;
    o.goal_distance_m = 1e-3 * i + 1e-5;
    o.peak_torque_ratio = 0.05 * i;
    o.max_penetration_m = 1e-6 * i;
    o.first_goal_time_s = i % 2 ? NAN : 0.25 * i;
    o.failure = static_cast<Failure>(i % 4);
    rows.push_back(o);
  }
  const std::string path = Temp("round_trip_every_field.h5");
  fs::remove(path);
  OutcomeWriter w(path, h, false);
  w.Append(rows);
  w.Finish();
  const OutcomeTable t = ReadOutcomeFile(path);
  const OutcomeFileHeader& g = t.header;
  ExpectSameProvenance(g.provenance, h.provenance);
  EXPECT_EQ(g.plans_file, h.plans_file);
  EXPECT_EQ(g.plans_hash, h.plans_hash);
  EXPECT_EQ(g.plans_model_fingerprint, h.plans_model_fingerprint);
  EXPECT_EQ(g.method, h.method);
  EXPECT_EQ(g.particles, h.particles);
  EXPECT_EQ(g.seed, h.seed);
  EXPECT_EQ(g.vary, h.vary);
  EXPECT_EQ(g.executions_per_plan, h.executions_per_plan);
  EXPECT_EQ(g.conditions, h.conditions);
  EXPECT_EQ(g.executions_per_condition, h.executions_per_condition);
  EXPECT_EQ(g.settle_time_s, h.settle_time_s);
  EXPECT_EQ(g.execution, h.execution);
  EXPECT_EQ(g.ends_at_insertion, 1);
  EXPECT_EQ(g.total, h.total);
  EXPECT_EQ(g.shard, h.shard);
  EXPECT_EQ(g.first_execution, h.first_execution);
  EXPECT_EQ(g.executions_total, h.executions_total);
  EXPECT_EQ(g.format_version, kOutcomesFormatVersion);
  ASSERT_EQ(g.intervals.size(), h.intervals.size());
  for (std::size_t i = 0; i < h.intervals.size(); ++i) {
    EXPECT_EQ(g.intervals[i].parameter, h.intervals[i].parameter);
    EXPECT_EQ(g.intervals[i].nominal, h.intervals[i].nominal);
    EXPECT_EQ(g.intervals[i].min, h.intervals[i].min);
    EXPECT_EQ(g.intervals[i].max, h.intervals[i].max);
  }
  // The header alone reads the same.
  EXPECT_EQ(ReadOutcomeHeader(path).first_execution, h.first_execution);
  ASSERT_EQ(t.rows.size(), rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const ExecutionOutcome &a = rows[i], &b = t.rows[i];
    SCOPED_TRACE("row " + std::to_string(i));
    EXPECT_EQ(b.plan, a.plan);
    EXPECT_EQ(b.draw, a.draw);
    EXPECT_EQ(b.params.offset_x_m, a.params.offset_x_m);
    EXPECT_EQ(b.params.offset_y_m, a.params.offset_y_m);
    EXPECT_EQ(b.params.friction, a.params.friction);
    EXPECT_EQ(b.params.stiffness_Nm_per_rad, a.params.stiffness_Nm_per_rad);
    EXPECT_EQ(b.params.damping_Nms_per_rad, a.params.damping_Nms_per_rad);
    EXPECT_EQ(b.success, a.success);
    EXPECT_EQ(b.failure, a.failure);
    EXPECT_EQ(b.goal_distance_m, a.goal_distance_m);
    EXPECT_EQ(b.peak_torque_ratio, a.peak_torque_ratio);
    EXPECT_EQ(b.max_penetration_m, a.max_penetration_m);
    if (std::isnan(a.first_goal_time_s)) {
      EXPECT_TRUE(std::isnan(b.first_goal_time_s));
    } else {
      EXPECT_EQ(b.first_goal_time_s, a.first_goal_time_s);
    }
    EXPECT_EQ(b.peak_contact_force_N, a.peak_contact_force_N);
    EXPECT_EQ(b.condition, a.condition);
  }
}

// The conditions text an outcomes file stores parses back to the same conditions, in order.
TEST(OutcomeFileTest, ConditionsRoundTripThroughTheirText) {
  const std::vector<Condition> c = {{"lubricated_plastic", 0.1, "oil film (a note)"},
                                    {"dry_steel", 0.5, ""},
                                    {"rubber", 1.0 / 3.0, "third"}};
  const std::string text = FormatConditions(c);
  const std::vector<Condition> back = ParseConditions(text, "conditions.csv");
  ASSERT_EQ(back.size(), c.size()) << text;
  for (std::size_t i = 0; i < c.size(); ++i) {
    EXPECT_EQ(back[i].name, c[i].name);
    EXPECT_EQ(back[i].friction, c[i].friction) << text;
    EXPECT_EQ(back[i].note, c[i].note) << text;
  }
  const std::string path = Temp("conditions.csv");
  std::ofstream(path) << text;
  const std::vector<Condition> file = ReadConditionsFile(path);
  ASSERT_EQ(file.size(), c.size());
  EXPECT_EQ(file[2].friction, c[2].friction);
  EXPECT_EQ(file[0].note, c[0].note);
}

// Version 2 files (before the intervals) are read; asking them for an interval names the file and
// says to re-run the evaluation. Unknown versions are refused.
TEST(OutcomeFileTest, OlderVersionIsReadWithoutIntervalsNewerIsRefused) {
  OutcomeFileHeader h;
  h.provenance = SampleProvenance();
  h.total = 1;
  h.intervals = {{"friction", 0.5, 0.0625, 4.0}};
  const std::string path = Temp("v2.h5");
  fs::remove(path);
  OutcomeWriter w(path, h, false);
  w.Append({Row(0)});
  w.Finish();
  {
    const h5::Node f = h5::OpenFile(path, /*writable=*/true);
    f.SetAttr("format_version", std::int64_t{2});
  }
  const OutcomeTable t = ReadOutcomeFile(path);
  EXPECT_EQ(t.header.format_version, 2);
  EXPECT_TRUE(t.header.intervals.empty());
  EXPECT_FALSE(t.header.provenance.model.recorded());
  EXPECT_EQ(t.header.plans_model_fingerprint, "");
  ASSERT_EQ(t.rows.size(), 1u);
  EXPECT_TRUE(std::isnan(t.rows[0].peak_contact_force_N)) << "version 2 had no contact-force column";
  EXPECT_EQ(t.rows[0].params.friction, Row(0).params.friction);
  try {
    t.header.Interval("friction", path);
    ADD_FAILURE() << "a v2 file records no intervals";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(path), std::string::npos) << m;
    EXPECT_NE(m.find("re-run rcap-evaluate"), std::string::npos) << m;
  }
  {
    const h5::Node f = h5::OpenFile(path, /*writable=*/true);
    f.SetAttr("format_version", kOutcomesFormatVersion + 1);
  }
  EXPECT_THROW(ReadOutcomeFile(path), std::runtime_error);
}

// Version 3 files (intervals, no model) are read without the model: no fingerprint attributes and no
// /mjcf group, as rcap wrote them then.
TEST(OutcomeFileTest, VersionThreeIsReadWithoutAModel) {
  OutcomeFileHeader h;
  h.provenance = SampleProvenance();
  h.plans_model_fingerprint = h.provenance.model.fingerprint;
  h.total = 1;
  h.intervals = {{"friction", 0.5, 0.0625, 4.0}};
  const std::string path = Temp("v3.h5");
  fs::remove(path);
  OutcomeWriter w(path, h, false);
  w.Append({Row(0)});
  w.Finish();
  {
    const h5::Node f = h5::OpenFile(path, /*writable=*/true);
    ASSERT_GE(H5Adelete(f.id(), "model_fingerprint_fnv1a64"), 0);
    ASSERT_GE(H5Adelete(f.id(), "plans_model_fingerprint_fnv1a64"), 0);
    ASSERT_GE(H5Ldelete(f.id(), "mjcf", H5P_DEFAULT), 0);
  }
  EXPECT_THROW(ReadOutcomeFile(path), std::runtime_error) << "version 4 requires the model";
  {
    const h5::Node f = h5::OpenFile(path, /*writable=*/true);
    f.SetAttr("format_version", std::int64_t{3});
  }
  const OutcomeTable t = ReadOutcomeFile(path);
  EXPECT_EQ(t.header.format_version, 3);
  EXPECT_FALSE(t.header.provenance.model.recorded());
  EXPECT_EQ(t.header.plans_model_fingerprint, "");
  EXPECT_EQ(t.header.provenance.scenario_ini, h.provenance.scenario_ini);
  EXPECT_EQ(t.header.Interval("friction", path).max, 4.0);
  ASSERT_EQ(t.rows.size(), 1u);
  EXPECT_EQ(t.rows[0].peak_contact_force_N, Row(0).peak_contact_force_N);
}

// A goal-held run of two executions, interrupted after the first (PATH.tmp stays); returns its header.
OutcomeFileHeader InterruptedGoalHeldRun(const std::string& path, std::int64_t ends_at_insertion) {
  OutcomeFileHeader h;
  h.provenance = SampleProvenance();
  h.plans_model_fingerprint = h.provenance.model.fingerprint;
  h.total = 2;
  h.execution = "goal-held";
  h.ends_at_insertion = ends_at_insertion;
  h.intervals = {{"friction", 0.5, 0.0625, 4.0}};
  fs::remove(path);
  OutcomeWriter w(path, h, false);
  w.Append({Row(0)});
  return h;
}

// The execution mode: files from before goal-held execution read as open loop; an unknown mode is
// refused naming the attribute; a resume under another mode is refused.
TEST(OutcomeFileTest, TheExecutionModeIsReadCheckedAndDefaultsToOpenLoop) {
  const std::string path = Temp("execution.h5");
  const OutcomeFileHeader h = InterruptedGoalHeldRun(path, 0);
  OutcomeFileHeader other = h;
  other.execution = "open-loop";
  try {
    OutcomeWriter resumed(path, other, /*resume=*/true);
    ADD_FAILURE() << "a resume under another execution mode must be refused";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("'execution'"), std::string::npos) << e.what();
  }
  {
    OutcomeWriter resumed(path, h, /*resume=*/true);
    resumed.Append({Row(1)});
    resumed.Finish();
  }
  EXPECT_EQ(ReadOutcomeFile(path).header.execution, "goal-held");
  {
    const h5::Node f = h5::OpenFile(path, /*writable=*/true);
    f.SetAttr("execution", std::string("closed-loop"));
  }
  try {
    ReadOutcomeFile(path);
    ADD_FAILURE() << "an unknown execution mode must be refused";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("attribute 'execution'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  {
    const h5::Node f = h5::OpenFile(path, /*writable=*/true);
    ASSERT_GE(H5Adelete(f.id(), "execution"), 0);
  }
  EXPECT_EQ(ReadOutcomeFile(path).header.execution, "open-loop");
}

// Whether goal-held executions ended at the insertion: recorded, compared on resume, checked on read
// (0 or 1, and 1 only with goal-held); when absent, 0 open loop and -1 (not recorded) goal-held, and
// a header that does not record it writes no attribute.
TEST(OutcomeFileTest, WhetherExecutionsEndedAtTheInsertionIsRecordedCheckedAndComparedOnResume) {
  const std::string path = Temp("ends_at_insertion.h5");
  const OutcomeFileHeader h = InterruptedGoalHeldRun(path, 1);
  OutcomeFileHeader held_to_end = h;
  held_to_end.ends_at_insertion = 0;
  try {
    OutcomeWriter resumed(path, held_to_end, /*resume=*/true);
    ADD_FAILURE() << "a resume with executions that end otherwise must be refused";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot resume: 'execution_ends_at_insertion' differs"), std::string::npos)
        << e.what();
  }
  {
    OutcomeWriter resumed(path, h, /*resume=*/true);
    resumed.Append({Row(1)});
    resumed.Finish();
  }
  EXPECT_EQ(ReadOutcomeFile(path).header.ends_at_insertion, 1);
  auto refused = [&](const std::string& what) {
    try {
      ReadOutcomeFile(path);
      ADD_FAILURE() << what << ": read";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("attribute 'execution_ends_at_insertion' " + what), std::string::npos)
          << e.what();
    }
  };
  h5::OpenFile(path, /*writable=*/true).SetAttr("execution_ends_at_insertion", std::int64_t{2});
  refused("must be 0 or 1, got 2");
  {
    const h5::Node f = h5::OpenFile(path, /*writable=*/true);
    f.SetAttr("execution_ends_at_insertion", std::int64_t{1});
    f.SetAttr("execution", std::string("open-loop"));
  }
  refused("is 1, but 'execution' is not goal-held");
  {
    const h5::Node f = h5::OpenFile(path, /*writable=*/true);
    f.SetAttr("execution", std::string("goal-held"));
    f.RemoveAttr("execution_ends_at_insertion");
  }
  const OutcomeFileHeader old = ReadOutcomeFile(path).header;
  EXPECT_EQ(old.execution, "goal-held");
  EXPECT_EQ(old.ends_at_insertion, -1);  // written before 2026-12-22: not recorded
  h5::OpenFile(path, /*writable=*/true).SetAttr("execution", std::string("open-loop"));
  EXPECT_EQ(ReadOutcomeFile(path).header.ends_at_insertion, 0);  // open loop nothing ends early
  // A header that does not record it is written without the attribute, and read back so.
  const std::string unrecorded = Temp("ends_unrecorded.h5");
  fs::remove(unrecorded);
  OutcomeFileHeader u = h;
  u.ends_at_insertion = -1;
  u.total = 1;
  {
    OutcomeWriter w(unrecorded, u, false);
    w.Append({Row(0)});
    w.Finish();
  }
  EXPECT_FALSE(h5::OpenFile(unrecorded).HasAttr("execution_ends_at_insertion"));
  EXPECT_EQ(ReadOutcomeFile(unrecorded).header.ends_at_insertion, -1);
  // What the reader refuses is not written: 1 with open loop, or a value other than -1, 0, 1;
  // refused before any file is touched.
  const std::string never = Temp("ends_never_written.h5");
  fs::remove(never);
  for (auto [execution, ends] : {std::pair<const char*, std::int64_t>{"open-loop", 1}, {"open-loop", -1}, {"goal-held", 2}, {"goal-held", -2},
                               {"goal_held", 0}}) {
    OutcomeFileHeader bad = u;
    bad.execution = execution;
    bad.ends_at_insertion = ends;
    try {
      OutcomeWriter w(never, bad, false);
      ADD_FAILURE() << execution << " " << ends << ": written";
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()).rfind(never + ": execution", 0), 0u) << e.what();  // the file, then the field
    }
    EXPECT_FALSE(fs::exists(never) || fs::exists(never + ".tmp")) << execution << " " << ends;
  }
}

// docs/FORMATS.md lists every dataset the outcomes file writes.
TEST(OutcomeFileTest, FormatsDocListsEveryColumn) {
  std::ifstream in(std::string(RCAP_SOURCE_DIR) + "/docs/FORMATS.md");
  const std::string doc((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_FALSE(doc.empty());
  const std::string section = doc.substr(doc.find("`/outcomes/`"));
  for (const std::string& name : OutcomeColumns()) {
    EXPECT_NE(section.find("`" + name + "`"), std::string::npos) << name << " is not documented";
  }
}

}  // namespace
}  // namespace rcap
