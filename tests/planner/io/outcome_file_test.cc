// The outcomes file: round trip and atomic rename.
#include "planner/io/outcome_file.h"

#include <cstdio>
#include <filesystem>
#include <cmath>
#include <fstream>
#include <iterator>

#include <gtest/gtest.h>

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
