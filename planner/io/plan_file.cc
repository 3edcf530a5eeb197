#include "planner/io/plan_file.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <set>
#include <sstream>
#include <stdexcept>
#include <tuple>
#include <type_traits>
#include <utility>
#include <variant>

#include "planner/io/h5.h"

namespace rcap {
namespace {

// Root attribute of an unfinished file (PATH.tmp): the trajectories written so far.
const char* const kCompletedAttr = "completed";

// A double in full precision (17 significant digits: the same text only for the same value).
std::string Exact(double v) {
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.17g", v);
  return buf;
}

std::string TrajectoryName(std::uint64_t k) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%06llu", static_cast<unsigned long long>(k));
  return buf;
}

PlannerStatus ParseStatus(const h5::Node& g, const std::string& s) {
  if (s == "exact") return PlannerStatus::kExactSolution;
  if (s == "timeout") return PlannerStatus::kTimeout;
  if (s == "invalid_start") return PlannerStatus::kInvalidStart;
  g.Fail("unknown status '" + s + "'");
}

// ---- The schema: one table per kind of row drives writing, reading and the listing docs/FORMATS.md
// is checked against (PlanSummaryColumns and friends).

// A column's values (float64, int64 or uint8) and how to reach them: get(row, j) is the row's j-th
// value (j < the column's width), set(row, j, v) stores it; `set` is empty for a value derived from
// other fields (written, not read back).
template <typename Row, typename T>
struct Access {
  using Value = T;
  std::function<T(const Row&, int)> get;
  std::function<void(Row&, int, T)> set;
};
template <typename Row>
using AnyAccess = std::variant<Access<Row, double>, Access<Row, std::int64_t>, Access<Row, std::uint8_t>>;
template <typename A>
using ValueOf = typename std::decay_t<A>::Value;

// A dataset of a trajectory's group (controls, reference, particles, validation, progress): one row
// per element of the vector the group stores.
template <typename Row>
struct Column {
  std::string name;
  AnyAccess<Row> access;
  int width = 1;        // 1: a dataset of n rows; else n x width
  bool finite = false;  // replayed as it is: a NaN or infinity is a damaged file, named on reading
};
template <typename Row>
using Table = std::vector<Column<Row>>;

// A value per trajectory: a dataset of /summary, an attribute of /trajectories/NNNNNN, or both.
enum Where : unsigned { kSummary = 1, kAttribute = 2, kBoth = 3 };
struct PlanField {
  std::string name;
  AnyAccess<StoredPlan> access;
  unsigned where = kBoth;
  std::int64_t since_version = 1;  // files of older versions lack the attribute: it reads as the default
  bool optional = false;           // it may be absent (added without a version step): the default
};

// A member stored as it is; ELEMENT: component j of a vector member; DERIVED: written, not read.
#define RCAP_FIELD(Row, T, member)                                                          \
  AnyAccess<Row>(Access<Row, T>{[](const Row& r, int) { return static_cast<T>(r.member); }, \
                                [](Row& r, int, T v) { r.member = static_cast<decltype(r.member)>(v); }})
#define RCAP_ELEMENT(Row, member)                                                         \
  AnyAccess<Row>(Access<Row, double>{[](const Row& r, int j) { return r.member[j]; }, \
                                     [](Row& r, int j, double v) { r.member[j] = v; }})
#define RCAP_DERIVED(T, expression) \
  AnyAccess<StoredPlan>(             \
      Access<StoredPlan, T>{[](const StoredPlan& r, int) { return static_cast<T>(expression); }, {}})
#define RCAP_PLAN(T, member) RCAP_FIELD(StoredPlan, T, member)

// In /summary's column order; the trajectory attributes are those with kAttribute (and `status` as text).
const std::vector<PlanField> kPlanFields = [] {
  using I = std::int64_t;
  std::vector<PlanField> f = {
      {"trajectory", RCAP_DERIVED(I, r.index), kSummary},
      {"index", RCAP_PLAN(I, index), kAttribute},
      {"status", RCAP_DERIVED(I, r.status), kSummary},  // the attribute `status` holds it as text
      {"solved", RCAP_DERIVED(std::uint8_t, r.solved()), kSummary},
      {"wall_time_s", RCAP_PLAN(double, metrics.wall_time_s)},
      {"iterations", RCAP_PLAN(I, metrics.iterations)},
      {"nodes", RCAP_PLAN(I, metrics.nodes)},
      {"grid_cells", RCAP_PLAN(I, metrics.grid_cells)},
      {"simulated_steps", RCAP_PLAN(I, metrics.simulated_steps)},
      {"goal_fraction", RCAP_PLAN(double, metrics.goal_fraction)},
      {"controls", RCAP_DERIVED(I, r.controls.size()), kSummary},
      {"duration_s", RCAP_DERIVED(double, r.reference.duration_s())},
      {"searched_duration_s",  // before shortening
       RCAP_DERIVED(double, r.metrics.shorten.checks > 0 ? r.metrics.shorten.duration_before_s
                                                         : r.reference.duration_s()),
       kSummary},
      {"particles", RCAP_DERIVED(I, r.particles.size()), kSummary},
      {"particles_added", RCAP_PLAN(I, metrics.particles_added), kBoth, 2},
      {"validations", RCAP_DERIVED(I, r.metrics.validation.size()), kSummary},
      {"estimate_successes", RCAP_PLAN(I, estimate.successes), kBoth, 2},
      {"estimate_trials", RCAP_PLAN(I, estimate.trials), kBoth, 2},
      {"estimate_rate", RCAP_DERIVED(double, r.estimate.rate()), kSummary},
      {"estimate_lower", RCAP_PLAN(double, estimate.lower), kBoth, 2},
      {"estimate_upper", RCAP_PLAN(double, estimate.upper), kBoth, 2},
      {"nodes_pruned", RCAP_PLAN(I, metrics.nodes_pruned), kAttribute, 2},
      {"restarts", RCAP_PLAN(I, metrics.restarts), kBoth, 2, true},
      {"solution_validation", RCAP_PLAN(I, metrics.solution_validation), kAttribute, 2, true},
      {"shorten_checks", RCAP_PLAN(I, metrics.shorten.checks), kAttribute, 2, true},
      {"shorten_accepted", RCAP_PLAN(I, metrics.shorten.accepted), kAttribute, 2, true},
      {"shorten_duration_before_s", RCAP_PLAN(double, metrics.shorten.duration_before_s), kAttribute, 2, true},
      {"shorten_check_trials", RCAP_PLAN(I, metrics.shorten.check_trials), kAttribute, 2, true},
      {"shorten_check_successes_before", RCAP_PLAN(I, metrics.shorten.check_successes_before), kAttribute, 2, true},
      {"shorten_check_successes_after", RCAP_PLAN(I, metrics.shorten.check_successes_after), kAttribute, 2, true},
      {"shorten_guard_trials", RCAP_PLAN(I, metrics.shorten.guard.trials), kAttribute, 2, true},
      {"shorten_guard_successes_searched", RCAP_PLAN(I, metrics.shorten.guard.searched_successes), kAttribute, 2, true},
      {"shorten_guard_successes_shortened", RCAP_PLAN(I, metrics.shorten.guard.shortened_successes), kAttribute, 2,
       true},
      {"shorten_reverted", RCAP_PLAN(std::uint8_t, metrics.shorten.guard.reverted), kBoth, 2, true},
  };
  // One count per reason; files written before a reason existed lack it: none were counted.
  for (const RejectionReason& reason : kRejectionReasons) {
    const int i = static_cast<int>(reason.reason);
    f.push_back({std::string("rejected_") + reason.name,
                 Access<StoredPlan, I>{[i](const StoredPlan& p, int) { return p.metrics.rejected[i]; },
                                       [i](StoredPlan& p, int, I v) { p.metrics.rejected[i] = v; }},
                 kBoth, 1, /*optional=*/true});
  }
  return f;
}();

// The groups of a trajectory; the first column of each gives the row count.
const Table<Control> kControls = {
    {"target_position_m", RCAP_ELEMENT(Control, target_position_m), 3},
    {"target_rotation_vector_rad", RCAP_ELEMENT(Control, target_rotation_vector), 3},
    {"q_target_rad", RCAP_ELEMENT(Control, q_target_rad), kArmDof},
    {"duration_s", RCAP_FIELD(Control, double, duration_s)},
    {"goal_biased", RCAP_FIELD(Control, std::uint8_t, goal_biased)},
    {"settle", RCAP_FIELD(Control, std::uint8_t, settle)},
};
const Table<ReferencePoint> kReference = {  // the group's attribute dt_s is written and checked apart
    {"q_rad", RCAP_ELEMENT(ReferencePoint, q), kArmDof, true},
    {"qd_rad_per_s", RCAP_ELEMENT(ReferencePoint, qd), kArmDof, true},
    {"qdd_rad_per_s2", RCAP_ELEMENT(ReferencePoint, qdd), kArmDof, true},
};
const Table<ModelParams> kParticles = [] {  // kModelParamFields, each a finite column
  Table<ModelParams> t;
  for (const ModelParamField& field : kModelParamFields) {
    const auto member = field.member;
    t.push_back({field.name,
                 AnyAccess<ModelParams>(Access<ModelParams, double>{
                     [member](const ModelParams& r, int) { return r.*member; },
                     [member](ModelParams& r, int, double v) { r.*member = v; }}),
                 1, true});
  }
  return t;
}();
// Per particle too, but not of ModelParams: the planner's final dist(q) (of its own length, read
// without a check, as before) and the round each particle joined in (derived, not read back).
const char* const kParticleExtras[] = {"final_goal_distance_m", "added_in_round"};
const Table<ValidationRecord> kValidation = {
    {"iteration", RCAP_FIELD(ValidationRecord, std::int64_t, iteration)},
    {"round", RCAP_FIELD(ValidationRecord, std::int64_t, round)},
    {"particles", RCAP_FIELD(ValidationRecord, std::int64_t, particles)},
    {"successes", RCAP_FIELD(ValidationRecord, std::int64_t, successes)},
    {"trials", RCAP_FIELD(ValidationRecord, std::int64_t, trials)},
    {"passed", RCAP_FIELD(ValidationRecord, std::uint8_t, passed)},
};
// The progress group: these columns, then the key matrix and its names (WriteProgress).
const Table<ProgressRecord> kProgress = {
    {"iteration", RCAP_FIELD(ProgressRecord, std::int64_t, iteration)},
    {"elapsed_s", RCAP_FIELD(ProgressRecord, double, elapsed_s)},
    {"node", RCAP_FIELD(ProgressRecord, std::int64_t, node)},
};
const char* const kProgressKeys = "keys";                                  // r x K float64
const char* const kProgressKeyAttributes[] = {"key_names", "key_senses"};  // of the group, comma-separated
// Before version 4 the ranking's four keys were columns of their own; they read as keys of these names.
const std::vector<ProgressKey> kLegacyProgressKeys = {
    {"entered_count", ProgressKey::Sense::kLargerIsBetter},
    {"near_count", ProgressKey::Sense::kLargerIsBetter},
    {"goal_fraction", ProgressKey::Sense::kLargerIsBetter},
    {"mean_goal_distance_m", ProgressKey::Sense::kSmallerIsBetter},
};
template <typename T>
AnyAccess<ProgressRecord> LegacyKey(int key) {
  return Access<ProgressRecord, T>{
      [key](const ProgressRecord& r, int) { return static_cast<T>(r.keys.at(key)); },
      [key](ProgressRecord& r, int, T v) {
        r.keys.resize(kLegacyProgressKeys.size());
        r.keys[key] = static_cast<double>(v);
      }};
}
const Table<ProgressRecord> kLegacyProgress = {
    kProgress[0],
    kProgress[1],
    kProgress[2],
    {"entered_count", LegacyKey<std::int64_t>(0)},
    {"near_count", LegacyKey<std::int64_t>(1)},
    {"goal_fraction", LegacyKey<double>(2)},
    {"mean_goal_distance_m", LegacyKey<double>(3)},
};

// The root header (PlanFileHeader): one row per root attribute of the request, the execution and the
// shard, and per provenance field that PlanRunFields compares. This one table drives WriteHeader,
// ReadHeader and PlanRunFields, in its order: PlanRunFields' order (the first field that differs is
// the one rcap-merge and rcap-plan --resume name), which is also the order of writing and reading.
// Kept as code of their own, where a row would not fit: `format` and `format_version` (written first,
// checked before anything else is read); the provenance, written and read whole by WriteProvenance and
// ReadProvenance (with `command_line`, which is not compared, and the group /mjcf) before the table's
// other rows, so its rows here are compared only (kCompared) and come first; the check of `execution`
// (ReadExecution, shared with the outcomes file, as the row's `read`); the shard attributes' range
// check (ReadHeader); and `trajectories` and `completed`, which the writer sets as the file fills.
using AnyHeaderAccess = std::variant<Access<PlanFileHeader, double>, Access<PlanFileHeader, std::int64_t>,
                                     Access<PlanFileHeader, std::uint64_t>, Access<PlanFileHeader, std::string>>;
// kStored: a root attribute the table writes and reads; kCompared: one of PlanRunFields.
enum HeaderUse : unsigned { kStored = 1, kCompared = 2, kStoredAndCompared = 3 };
// Whether a file may lack the attribute (of a version that has it); an absent one leaves the member
// at PlanFileHeader's default (`trajectories_total`: -1, see ReadHeader). kWithShard: the shard
// attributes, all present or all absent (a whole run): read, and then required, when the file has
// `shard_count`.
enum Presence { kRequired, kOptional, kWithShard };
struct HeaderField {
  std::string name;
  // An integer is stored as int64 (the uint64 seed as its bits), compared as std::to_string's text; a
  // double is compared in full precision (Exact).
  AnyHeaderAccess access;
  unsigned use = kStoredAndCompared;
  std::int64_t since_version = 1;  // files of older versions lack it: the default
  Presence presence = kRequired;
  // Empty: always written; else written only when it returns true (otherwise absent: not recorded).
  std::function<bool(const PlanFileHeader&)> written = {};
  // Empty: read by the access's type as `presence` says; else reads (and checks) the member itself.
  std::function<void(const h5::Node&, PlanFileHeader&)> read = {};
};

#define RCAP_HEADER(T, member)                                                                   \
  AnyHeaderAccess(Access<PlanFileHeader, T>{                                                     \
      [](const PlanFileHeader& h, int) { return static_cast<T>(h.member); },                     \
      [](PlanFileHeader& h, int, T v) { h.member = static_cast<decltype(h.member)>(std::move(v)); }})
#define RCAP_PROVENANCE(member) \
  AnyHeaderAccess(                \
      Access<PlanFileHeader, std::string>{[](const PlanFileHeader& h, int) { return h.provenance.member; }, {}})

const std::vector<HeaderField> kHeaderFields = [] {
  using I = std::int64_t;
  using S = std::string;
  return std::vector<HeaderField>{
      {"scenario", RCAP_PROVENANCE(scenario), kCompared},
      {"scenario_ini", RCAP_PROVENANCE(scenario_ini), kCompared},
      {kModelFingerprintAttr, RCAP_PROVENANCE(model.fingerprint), kCompared},
      {"rcap_version", RCAP_PROVENANCE(rcap_version), kCompared},
      {"mujoco_version", RCAP_PROVENANCE(mujoco_version), kCompared},
      {"method", RCAP_HEADER(S, method)},
      {"particles", RCAP_HEADER(I, particles)},
      {"seed", RCAP_HEADER(std::uint64_t, seed)},
      {"time_budget_s", RCAP_HEADER(double, time_budget_s)},
      {"max_iterations", RCAP_HEADER(I, max_iterations)},
      {"draw_scale", RCAP_HEADER(S, draw_scale)},
      {"design", RCAP_HEADER(S, design), kStoredAndCompared, 2},
      {"validation_particles", RCAP_HEADER(I, validation_particles), kStoredAndCompared, 2},
      {"validation_scale", RCAP_HEADER(S, validation_scale), kStoredAndCompared, 2, kOptional},
      {"validation_rounds", RCAP_HEADER(I, validation_rounds), kStoredAndCompared, 2},
      {"estimate_particles", RCAP_HEADER(I, estimate_particles), kStoredAndCompared, 2},
      {"shorten_checks", RCAP_HEADER(I, shorten_checks), kStoredAndCompared, 1, kOptional,
       [](const PlanFileHeader& h) { return h.shorten_checks >= 0; }},  // -1: not recorded
      {"shorten_guard", RCAP_HEADER(I, shorten_guard), kStoredAndCompared, 1, kOptional,
       [](const PlanFileHeader& h) { return h.shorten_guard >= 0; }},  // -1: not recorded
      {"config", RCAP_HEADER(S, config_text)},
      {"execution", RCAP_HEADER(S, execution), kStoredAndCompared, 1, kOptional, {},
       [](const h5::Node& f, PlanFileHeader& h) { h.execution = ReadExecution(f); }},  // checked; absent: open-loop
      {"execution_ends_at_insertion", RCAP_HEADER(I, ends_at_insertion), kStoredAndCompared, 1, kOptional,
       [](const PlanFileHeader& h) { return h.ends_at_insertion >= 0; },  // -1: not recorded
       [](const h5::Node& f, PlanFileHeader& h) { h.ends_at_insertion = ReadEndsAtInsertion(f); }},
      // A resumed run must have the same shard_index too (PlanWriter::OpenForResume); shards of one
      // run differ in it (rcap-merge).
      {"shard_index", RCAP_HEADER(I, shard.index), kStored, 1, kWithShard},
      {"trajectories_total", RCAP_HEADER(I, trajectories_total), kStoredAndCompared, 1, kWithShard},
      {"shard_count", RCAP_HEADER(I, shard.count), kStoredAndCompared, 1, kWithShard},
  };
}();
#undef RCAP_HEADER
#undef RCAP_PROVENANCE
#undef RCAP_FIELD
#undef RCAP_ELEMENT
#undef RCAP_DERIVED
#undef RCAP_PLAN

// ---- Writing and reading by the tables.

const char* SenseName(ProgressKey::Sense sense) {
  return sense == ProgressKey::Sense::kLargerIsBetter ? "larger" : "smaller";
}

std::vector<std::string> SplitList(const std::string& text) {
  std::vector<std::string> out;
  if (text.empty()) return out;
  std::size_t from = 0;
  for (std::size_t at; (at = text.find(',', from)) != std::string::npos; from = at + 1) {
    out.push_back(text.substr(from, at - from));
  }
  out.push_back(text.substr(from));
  return out;
}

template <typename Row>
void WriteTable(const h5::Node& g, const Table<Row>& table, const std::vector<Row>& rows) {
  for (const Column<Row>& c : table) {
    std::visit([&](const auto& a) {
      std::vector<ValueOf<decltype(a)>> v;
      for (const Row& r : rows) {
        for (int j = 0; j < c.width; ++j) v.push_back(a.get(r, j));
      }
      const hsize_t n = rows.size(), w = c.width;
      g.Write(c.name, v, w == 1 ? std::vector<hsize_t>{n} : std::vector<hsize_t>{n, w});
    }, c.access);
  }
}

// Every column must have the first one's row count and its own width.
template <typename Row>
std::vector<Row> ReadTable(const h5::Node& g, const Table<Row>& table) {
  std::vector<Row> rows;
  for (const Column<Row>& c : table) {
    std::visit([&](const auto& a) {
      using T = ValueOf<decltype(a)>;
      std::vector<hsize_t> dims;
      std::vector<T> v;
      if constexpr (std::is_same_v<T, double>) {
        v = g.ReadDoubles(c.name, &dims);
      } else {
        const std::vector<std::int64_t> ints = g.ReadInts(c.name, &dims);
        v.assign(ints.begin(), ints.end());
      }
      if (&c == &table.front()) rows.resize(dims.empty() ? 0 : dims[0]);
      const std::string n = std::to_string(rows.size()), w = std::to_string(c.width);
      if (c.width == 1 && dims != std::vector<hsize_t>{rows.size()}) {
        g.Fail("dataset '" + c.name + "' must have " + n + " rows");
      }
      if (c.width > 1 && dims != std::vector<hsize_t>{rows.size(), hsize_t(c.width)}) {
        g.Fail("dataset '" + c.name + "' has the wrong shape (expected " + n + " x " + w + ")");
      }
      for (std::size_t i = 0; i < v.size(); ++i) {
        if constexpr (std::is_same_v<T, double>) {
          if (c.finite && !std::isfinite(v[i])) {
            g.Fail("dataset '" + c.name + "' holds a non-finite value at row " + std::to_string(i / c.width) +
                   (c.width > 1 ? ", column " + std::to_string(i % c.width) : std::string()));
          }
        }
        a.set(rows[i / c.width], static_cast<int>(i % c.width), v[i]);
      }
    }, c.access);
  }
  return rows;
}

// The progress group (version 4): the record columns, the r x K key matrix, the keys' names and senses.
void WriteProgress(const h5::Node& g, const PlannerMetrics& m) {
  WriteTable(g, kProgress, m.progress);
  std::string names, senses;
  for (const ProgressKey& k : m.progress_keys) {
    if (k.name.empty() || k.name.find(',') != std::string::npos) {
      g.Fail("progress key name '" + k.name + "' must be non-empty and without commas");
    }
    names += (names.empty() ? "" : ",") + k.name;
    senses += (senses.empty() ? "" : ",") + std::string(SenseName(k.sense));
  }
  const std::size_t width = m.progress_keys.size();
  std::vector<double> keys;
  for (const ProgressRecord& r : m.progress) {
    if (r.keys.size() != width) {
      g.Fail("a progress record holds " + std::to_string(r.keys.size()) + " keys, not " + std::to_string(width));
    }
    keys.insert(keys.end(), r.keys.begin(), r.keys.end());
  }
  g.Write(kProgressKeys, keys, {m.progress.size(), width});
  g.SetAttr(kProgressKeyAttributes[0], names);
  g.SetAttr(kProgressKeyAttributes[1], senses);
}

// The progress group of a file of format `version`: before 4, the four legacy key columns (or, in a
// file whose version attribute was set back, the key matrix).
void ReadProgress(const h5::Node& g, std::int64_t version, PlannerMetrics* m) {
  if (version >= 4 && !g.Has(kProgressKeys)) g.Fail("missing dataset '" + std::string(kProgressKeys) + "'");
  if (!g.Has(kProgressKeys)) {
    m->progress = ReadTable(g, kLegacyProgress);
    m->progress_keys = kLegacyProgressKeys;
    return;
  }
  m->progress = ReadTable(g, kProgress);
  const std::vector<std::string> names = SplitList(g.StringAttr(kProgressKeyAttributes[0]));
  const std::vector<std::string> senses = SplitList(g.StringAttr(kProgressKeyAttributes[1]));
  if (senses.size() != names.size()) {
    g.Fail("attribute 'key_senses' lists " + std::to_string(senses.size()) + " senses for " +
           std::to_string(names.size()) + " key names");
  }
  m->progress_keys.clear();
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i].empty()) g.Fail("attribute 'key_names': key " + std::to_string(i) + " has no name");
    for (std::size_t j = 0; j < i; ++j) {
      if (names[j] == names[i]) g.Fail("attribute 'key_names' lists '" + names[i] + "' twice");
    }
    if (senses[i] != SenseName(ProgressKey::Sense::kLargerIsBetter) &&
        senses[i] != SenseName(ProgressKey::Sense::kSmallerIsBetter)) {
      g.Fail("attribute 'key_senses': key '" + names[i] + "' has sense '" + senses[i] + "' (larger or smaller)");
    }
    m->progress_keys.push_back({names[i], senses[i] == SenseName(ProgressKey::Sense::kLargerIsBetter)
                                              ? ProgressKey::Sense::kLargerIsBetter
                                              : ProgressKey::Sense::kSmallerIsBetter});
  }
  std::vector<hsize_t> dims;
  const std::vector<double> keys = g.ReadDoubles(kProgressKeys, &dims);
  const std::size_t rows = m->progress.size(), width = names.size();
  if (dims != std::vector<hsize_t>{rows, width}) {
    g.Fail("dataset '" + std::string(kProgressKeys) + "' has the wrong shape (expected " + std::to_string(rows) +
           " x " + std::to_string(width) + ", one column per name of 'key_names')");
  }
  for (std::size_t r = 0; r < rows; ++r) {
    m->progress[r].keys.assign(keys.begin() + r * width, keys.begin() + (r + 1) * width);
  }
}

void WriteSummary(const h5::Node& f, const std::vector<StoredPlan>& plans) {
  // A flat table, one row per trajectory (pandas: pd.DataFrame({k: f["summary"][k][:] ...})).
  const h5::Node summary = f.CreateGroup("summary");
  for (const PlanField& c : kPlanFields) {
    if (!(c.where & kSummary)) continue;
    std::visit([&](const auto& a) {
      std::vector<ValueOf<decltype(a)>> v;
      for (const StoredPlan& p : plans) v.push_back(a.get(p, 0));
      summary.Write(c.name, v, {plans.size()});
    }, c.access);
  }
  summary.SetAttr("status_codes", std::string("0 exact, 1 timeout, 2 invalid_start"));
}

void WriteTrajectory(const h5::Node& all, const StoredPlan& p) {
  const h5::Node g = all.CreateGroup(TrajectoryName(p.index));
  g.SetAttr("status", std::string(StatusName(p.status)));
  for (const PlanField& c : kPlanFields) {
    if (!(c.where & kAttribute)) continue;
    std::visit([&](const auto& a) {
      if constexpr (std::is_same_v<ValueOf<decltype(a)>, double>) {
        g.SetAttr(c.name, a.get(p, 0));
      } else {
        g.SetAttr(c.name, static_cast<std::int64_t>(a.get(p, 0)));
      }
    }, c.access);
  }
  WriteTable(g.CreateGroup("validation"), kValidation, p.metrics.validation);
  WriteProgress(g.CreateGroup("progress"), p.metrics);
  WriteTable(g.CreateGroup("controls"), kControls, p.controls);
  const h5::Node ref = g.CreateGroup("reference");
  ref.SetAttr("dt_s", p.reference.dt_s);
  WriteTable(ref, kReference, p.reference.points);
  const h5::Node parts = g.CreateGroup("particles");
  WriteTable(parts, kParticles, p.particles);
  parts.Write(kParticleExtras[0], p.final_goal_distance_m, {p.final_goal_distance_m.size()});
  const std::vector<int> round = p.AddedInRound();
  parts.Write(kParticleExtras[1], std::vector<std::int64_t>(round.begin(), round.end()), {round.size()});
}

// Root attributes: format and version, the provenance, then the rows of kHeaderFields; `trajectories`
// is written when the file is finished.
void WriteHeader(const h5::Node& f, const PlanFileHeader& h) {
  f.SetAttr("format", std::string(kPlansFormat));
  f.SetAttr("format_version", kPlansFormatVersion);
  WriteProvenance(f, h.provenance);
  for (const HeaderField& c : kHeaderFields) {
    if (!(c.use & kStored) || (c.written && !c.written(h))) continue;
    std::visit([&](const auto& a) {
      using T = ValueOf<decltype(a)>;
      if constexpr (std::is_same_v<T, double> || std::is_same_v<T, std::string>) {
        f.SetAttr(c.name, a.get(h, 0));
      } else {
        f.SetAttr(c.name, static_cast<std::int64_t>(a.get(h, 0)));
      }
    }, c.access);
  }
}

// The root attributes (format, version, provenance, then the rows of kHeaderFields, the request and
// the shard). `trajectories_total` is -1 in files without the shard attributes (ReadPlanFile makes it
// the file's trajectory count).
PlanFileHeader ReadHeader(const h5::Node& f) {
  if (!f.HasAttr("format") || f.StringAttr("format") != kPlansFormat) {
    f.Fail("not an rcap plans file (root attribute 'format' is not '" + std::string(kPlansFormat) + "')");
  }
  const std::int64_t version = f.IntAttr("format_version");
  if (version < kPlansOldestReadableVersion || version > kPlansFormatVersion) {
    f.Fail("plans format version " + std::to_string(version) + " is not supported (this rcap reads versions " +
           std::to_string(kPlansOldestReadableVersion) + " to " + std::to_string(kPlansFormatVersion) +
           "; re-run rcap-plan)");
  }
  PlanFileHeader h;
  h.format_version = version;
  h.provenance = ReadProvenance(f, /*with_model=*/version >= 3);
  h.trajectories_total = -1;
  const bool sharded = f.HasAttr("shard_count");  // optional: files without them are whole runs
  for (const HeaderField& c : kHeaderFields) {
    if (!(c.use & kStored) || version < c.since_version) continue;
    if (c.presence == kOptional && !c.read && !f.HasAttr(c.name)) continue;
    if (c.presence == kWithShard && !sharded) continue;
    if (c.read) {
      c.read(f, h);
      continue;
    }
    std::visit([&](const auto& a) {
      using T = ValueOf<decltype(a)>;
      if constexpr (std::is_same_v<T, double>) {
        a.set(h, 0, f.DoubleAttr(c.name));
      } else if constexpr (std::is_same_v<T, std::string>) {
        a.set(h, 0, f.StringAttr(c.name));
      } else {
        a.set(h, 0, static_cast<T>(f.IntAttr(c.name)));
      }
    }, c.access);
  }
  if (sharded &&
      (h.shard.count < 1 || h.shard.index < 1 || h.shard.index > h.shard.count || h.trajectories_total < 0)) {
    f.Fail("attributes 'shard_index' / 'shard_count' / 'trajectories_total' out of range: shard " + h.shard.Name() +
           " of " + std::to_string(h.trajectories_total));
  }
  return h;
}

// One /trajectories/NNNNNN group of a file of format `version`.
StoredPlan ReadTrajectory(const h5::Node& g, std::int64_t version) {
  StoredPlan p;
  p.status = ParseStatus(g, g.StringAttr("status"));
  for (const PlanField& c : kPlanFields) {
    if (!(c.where & kAttribute) || version < c.since_version || (c.optional && !g.HasAttr(c.name))) continue;
    std::visit([&](const auto& a) {
      using T = ValueOf<decltype(a)>;
      if (!a.set) return;  // derived
      if constexpr (std::is_same_v<T, double>) {
        a.set(p, 0, g.DoubleAttr(c.name));
      } else {
        a.set(p, 0, static_cast<T>(g.IntAttr(c.name)));
      }
    }, c.access);
  }
  if (version >= 2) p.metrics.validation = ReadTable(g.OpenGroup("validation"), kValidation);
  if (g.Has("progress")) ReadProgress(g.OpenGroup("progress"), version, &p.metrics);  // not before it existed
  p.controls = ReadTable(g.OpenGroup("controls"), kControls);
  const h5::Node ref = g.OpenGroup("reference");
  p.reference.dt_s = ref.DoubleAttr("dt_s");
  if (!(p.reference.dt_s > 0 && p.reference.dt_s < 1)) ref.Fail("attribute 'dt_s' must be in (0, 1) s");
  p.reference.points = ReadTable(ref, kReference);
  const h5::Node parts = g.OpenGroup("particles");
  p.particles = ReadTable(parts, kParticles);
  p.final_goal_distance_m = parts.ReadDoubles(kParticleExtras[0]);
  return p;
}

}  // namespace

std::vector<std::string> PlanSummaryColumns() {
  std::vector<std::string> names;
  for (const PlanField& c : kPlanFields) {
    if (c.where & kSummary) names.push_back(c.name);
  }
  return names;
}

std::vector<std::string> PlanTrajectoryAttributes() {
  std::vector<std::string> names = {"status"};
  for (const PlanField& c : kPlanFields) {
    if (c.where & kAttribute) names.push_back(c.name);
  }
  return names;
}

std::vector<std::string> PlanTrajectoryDatasets() {
  std::vector<std::string> names;
  auto add = [&](const std::string& group, const auto& table) {
    for (const auto& c : table) names.push_back(group + "/" + c.name);
  };
  add("controls", kControls);
  add("reference", kReference);
  add("particles", kParticles);
  for (const char* extra : kParticleExtras) names.push_back(std::string("particles/") + extra);
  add("validation", kValidation);
  add("progress", kProgress);
  names.push_back(std::string("progress/") + kProgressKeys);
  return names;
}

std::vector<std::string> PlanProgressAttributes() {
  return {std::begin(kProgressKeyAttributes), std::end(kProgressKeyAttributes)};
}

std::vector<std::string> PlanLegacyProgressColumns() {
  std::vector<std::string> names;
  for (const ProgressKey& k : kLegacyProgressKeys) names.push_back(k.name);
  return names;
}

std::vector<int> StoredPlan::AddedInRound() const {
  std::vector<int> out(particles.size(), -1);
  // Validation record r saw the belief before round r's additions.
  for (std::size_t r = 0; r < metrics.validation.size(); ++r) {
    const std::size_t from = static_cast<std::size_t>(metrics.validation[r].particles);
    const std::size_t to = r + 1 < metrics.validation.size() ? static_cast<std::size_t>(metrics.validation[r + 1].particles)
                                                              : particles.size();
    for (std::size_t i = from; i < std::min(to, particles.size()); ++i) out[i] = metrics.validation[r].round;
  }
  return out;
}

PlanFile ReadPlanFile(const std::string& path) {
  const h5::Node f = h5::OpenFile(path);
  PlanFile out;
  out.header = ReadHeader(f);
  PlanFileHeader& h = out.header;
  if (f.HasAttr(kCompletedAttr)) {
    f.Fail("an unfinished plans file (the .tmp of a run that stopped after " +
           std::to_string(f.IntAttr(kCompletedAttr)) + " trajectories: finish it with rcap-plan --resume)");
  }
  const h5::Node all = f.OpenGroup("trajectories");
  for (const std::string& name : all.Children()) out.plans.push_back(ReadTrajectory(all.OpenGroup(name), h.format_version));
  if (static_cast<std::int64_t>(out.plans.size()) != f.IntAttr("trajectories")) {
    f.Fail("file holds " + std::to_string(out.plans.size()) + " trajectories, its header says " +
           std::to_string(f.IntAttr("trajectories")));
  }
  if (h.trajectories_total < 0) {  // a file without the shard attributes: a whole run
    h.trajectories_total = static_cast<std::int64_t>(out.plans.size());
    return out;
  }
  const auto [begin, end] = ShardRange(h.trajectories_total, h.shard);
  bool match = static_cast<std::int64_t>(out.plans.size()) == end - begin;
  for (std::size_t i = 0; match && i < out.plans.size(); ++i) {
    match = static_cast<std::int64_t>(out.plans[i].index) == begin + static_cast<std::int64_t>(i);
  }
  if (!match) {
    f.Fail("its trajectories are not shard " + h.shard.Name() + " of " + std::to_string(h.trajectories_total) +
           " (trajectories " + std::to_string(begin) + " to " + std::to_string(end - 1) + ")");
  }
  return out;
}

std::vector<std::pair<std::string, std::string>> PlanRunFields(const PlanFileHeader& h) {
  std::vector<std::pair<std::string, std::string>> fields;
  for (const HeaderField& c : kHeaderFields) {
    if (!(c.use & kCompared)) continue;
    std::visit([&](const auto& a) {
      using T = ValueOf<decltype(a)>;
      if constexpr (std::is_same_v<T, double>) {
        fields.emplace_back(c.name, Exact(a.get(h, 0)));
      } else if constexpr (std::is_same_v<T, std::string>) {
        fields.emplace_back(c.name, a.get(h, 0));
      } else {
        fields.emplace_back(c.name, std::to_string(a.get(h, 0)));
      }
    }, c.access);
  }
  return fields;
}

PlanWriter::PlanWriter(const std::string& path, const PlanFileHeader& h, bool resume) : output_(path) {
  if (h.trajectories_total < 0) throw std::logic_error("PlanWriter: trajectories_total must be set");
  CheckEndsAtInsertion(path, h.execution, h.ends_at_insertion);  // before any file is touched
  std::tie(begin_, end_) = ShardRange(h.trajectories_total, h.shard);
  if (output_.TmpExists()) {
    if (!resume) {
      replaced_ = true;
    } else {
      // A .tmp that HDF5 cannot open was cut off while being created or flushed (a kill at that
      // moment): it is started over, which gives the same plans (each trajectory has its own streams).
      try {
        file_ = std::make_unique<h5::Node>(h5::OpenFile(output_.tmp(), /*writable=*/true));
      } catch (const std::runtime_error& e) {
        damaged_ = e.what();
        output_.Discard();
      }
    }
  }
  if (file_) {
    OpenForResume(h);
    return;
  }
  file_ = std::make_unique<h5::Node>(h5::CreateFile(output_.tmp()));
  try {
    WriteHeader(*file_, h);
    file_->SetAttr(kCompletedAttr, std::int64_t{0});
    file_->CreateGroup("trajectories");
    file_->Flush();  // from here on, a killed run leaves a .tmp that --resume can open
  } catch (const std::runtime_error& e) {
    Abandon(e);
  }
}

void PlanWriter::OpenForResume(const PlanFileHeader& h) {
  const h5::Node& f = *file_;
  const PlanFileHeader old = ReadHeader(f);
  if (!f.HasAttr(kCompletedAttr)) {
    f.Fail("cannot resume: not the .tmp of an unfinished run (no attribute '" + std::string(kCompletedAttr) + "')");
  }
  auto differs = [&](const std::string& name, const std::string& mine, const std::string& theirs) {
    if (mine == theirs) return;
    const bool shown = mine.size() <= 40 && theirs.size() <= 40 && mine.find('\n') == std::string::npos &&
                       theirs.find('\n') == std::string::npos;
    f.Fail("cannot resume: '" + name + "' differs from this run's" +
           (shown ? " (file: '" + theirs + "', this run: '" + mine + "')" : std::string()) +
           "; run without --resume to start over");
  };
  differs("format_version", std::to_string(kPlansFormatVersion), std::to_string(old.format_version));
  const auto mine = PlanRunFields(h), theirs = PlanRunFields(old);
  for (std::size_t i = 0; i < mine.size(); ++i) differs(mine[i].first, mine[i].second, theirs[i].second);
  differs("shard_index", std::to_string(h.shard.index), std::to_string(old.shard.index));

  const std::int64_t completed = f.IntAttr(kCompletedAttr);
  if (completed < 0 || completed > end_ - begin_) {
    f.Fail("cannot resume: attribute '" + std::string(kCompletedAttr) + "' is " + std::to_string(completed) +
           ", out of range for " + std::to_string(end_ - begin_) + " trajectories");
  }
  const h5::Node all = f.OpenGroup("trajectories");
  std::set<std::string> kept;
  for (std::int64_t i = 0; i < completed; ++i) {
    const std::string name = TrajectoryName(static_cast<std::uint64_t>(begin_ + i));
    if (!all.Has(name)) {
      all.Fail("cannot resume: group '" + name + "' of the " + std::to_string(completed) +
               " completed trajectories is missing (a damaged file: remove it and start over)");
    }
    StoredPlan p = ReadTrajectory(all.OpenGroup(name), old.format_version);
    if (static_cast<std::int64_t>(p.index) != begin_ + i) {
      all.Fail("cannot resume: group '" + name + "' holds trajectory " + std::to_string(p.index));
    }
    plans_.push_back(std::move(p));
    kept.insert(name);
  }
  // A trajectory that was being written when the run stopped is not counted: it is planned again.
  for (const std::string& name : all.Children()) {
    if (!kept.count(name)) all.Remove(name);
  }
  resumed_ = completed;
}

PlanWriter::~PlanWriter() = default;  // an unfinished PATH.tmp stays: --resume continues it

void PlanWriter::Append(const StoredPlan& p) {
  if (static_cast<std::int64_t>(p.index) != next() || next() >= end_) {
    throw std::logic_error("PlanWriter::Append: trajectory " + std::to_string(p.index) + ", expected " +
                           std::to_string(next()) + " of [" + std::to_string(begin_) + ", " + std::to_string(end_) + ")");
  }
  try {
    WriteTrajectory(file_->OpenGroup("trajectories"), p);
    // The trajectory reaches the disk before the count that declares it complete.
    file_->Flush();
    file_->SetAttr(kCompletedAttr, static_cast<std::int64_t>(plans_.size() + 1));
    file_->Flush();
  } catch (const std::runtime_error& e) {
    Abandon(e);
  }
  plans_.push_back(p);
}

void PlanWriter::Finish() {
  if (next() != end_) throw std::logic_error("PlanWriter::Finish before every trajectory was written");
  try {
    WriteSummary(*file_, plans_);
    file_->SetAttr("trajectories", static_cast<std::int64_t>(plans_.size()));
    file_->RemoveAttr(kCompletedAttr);
    file_->CloseFile();
  } catch (const std::runtime_error& e) {
    Abandon(e);
  }
  file_.reset();
  output_.Commit();
}

void PlanWriter::Abandon(const std::runtime_error& e) {
  // After a failed write (a full disk) HDF5 cannot open the file again, so it cannot be resumed.
  file_.reset();
  output_.Discard();
  throw std::runtime_error(std::string(e.what()) + "; " + output_.tmp() +
                           " cannot be continued and was removed: free space and run again");
}

void WritePlanFile(const std::string& path, const PlanFileHeader& header, const std::vector<StoredPlan>& plans) {
  PlanFileHeader h = header;
  if (h.trajectories_total <= 0) h.trajectories_total = static_cast<std::int64_t>(plans.size());
  auto writer = std::make_unique<PlanWriter>(path, h, /*resume=*/false);
  try {
    for (const StoredPlan& p : plans) writer->Append(p);
    writer->Finish();
  } catch (...) {
    writer.reset();
    AtomicOutput(path).Discard();
    throw;
  }
}

std::string ReferenceCsv(const StoredPlan& plan) {
  std::ostringstream out;
  out << "# rcap joint reference at the control rate: dt = " << plan.reference.dt_s
      << " s; t in s, q in rad, qd in rad/s, qdd in rad/s^2 (joints 1..7)\n";
  out << "t_s";
  for (const char* name : {"q", "qd", "qdd"}) {
    for (int j = 1; j <= kArmDof; ++j) out << "," << name << j << (name[1] == 'd' ? (name[2] == 'd' ? "_rad_per_s2" : "_rad_per_s") : "_rad");
  }
  out << "\n";
  char buf[64];
  for (std::size_t t = 0; t < plan.reference.points.size(); ++t) {
    const ReferencePoint& p = plan.reference.points[t];
    std::snprintf(buf, sizeof(buf), "%.6f", (t + 1) * plan.reference.dt_s);
    out << buf;
    for (const Vector7* v : {&p.q, &p.qd, &p.qdd}) {
      for (int j = 0; j < kArmDof; ++j) {
        std::snprintf(buf, sizeof(buf), ",%.17g", (*v)[j]);
        out << buf;
      }
    }
    out << "\n";
  }
  return out.str();
}

}  // namespace rcap
