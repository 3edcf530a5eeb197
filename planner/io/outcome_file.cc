#include "planner/io/outcome_file.h"

#include <cstdio>
#include <filesystem>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace rcap {
namespace {

// The outcomes table: one column per dataset of /outcomes, in this order. Write, read, resume and
// docs/FORMATS.md's listing (`rcap-stats` does not print it; the test checks the doc) all use it.
template <typename T>
struct Column {
  const char* name;
  T (*get)(const ExecutionOutcome&);
  void (*set)(ExecutionOutcome&, T);
  std::int64_t since_version;  ///< older files lack the column: it reads as `missing`
  T missing;
};
const double kNaN = std::numeric_limits<double>::quiet_NaN();
const char* const kPlansModelFingerprintAttr = "plans_model_fingerprint_fnv1a64";
#define RCAP_DOUBLE(name, field, since) \
  Column<double> { #name, [](const ExecutionOutcome& o) { return o.field; }, [](ExecutionOutcome& o, double v) { o.field = v; }, since, kNaN }
// The execution's parameters, one column per field of kModelParamFields (since version 1).
template <std::size_t I>
Column<double> ParamColumn() {
  return {kModelParamFields[I].name,
          [](const ExecutionOutcome& o) { return o.params.*(kModelParamFields[I].member); },
          [](ExecutionOutcome& o, double v) { o.params.*(kModelParamFields[I].member) = v; }, 1, kNaN};
}
static_assert(kModelParamFieldCount == 5, "an outcomes column per field of kModelParamFields");
const Column<double> kDoubles[] = {
    ParamColumn<0>(), ParamColumn<1>(), ParamColumn<2>(), ParamColumn<3>(), ParamColumn<4>(),
    RCAP_DOUBLE(goal_distance_m, goal_distance_m, 1),
    RCAP_DOUBLE(peak_torque_ratio, peak_torque_ratio, 1),
    RCAP_DOUBLE(max_penetration_m, max_penetration_m, 1),
    RCAP_DOUBLE(first_goal_time_s, first_goal_time_s, 1),
    RCAP_DOUBLE(peak_contact_force_N, peak_contact_force_N, 3),
};
#undef RCAP_DOUBLE
const Column<std::int64_t> kInts[] = {
    {"plan", [](const ExecutionOutcome& o) { return o.plan; }, [](ExecutionOutcome& o, std::int64_t v) { o.plan = v; }, 1, 0},
    {"draw", [](const ExecutionOutcome& o) { return o.draw; }, [](ExecutionOutcome& o, std::int64_t v) { o.draw = v; }, 1, 0},
    {"failure", [](const ExecutionOutcome& o) { return static_cast<std::int64_t>(o.failure); },
     [](ExecutionOutcome& o, std::int64_t v) { o.failure = static_cast<Failure>(v); }, 1, 0},
    {"condition", [](const ExecutionOutcome& o) { return o.condition; },
     [](ExecutionOutcome& o, std::int64_t v) { o.condition = v; }, 2, -1},
};
const Column<std::uint8_t> kBytes[] = {
    {"success", [](const ExecutionOutcome& o) { return static_cast<std::uint8_t>(o.success); },
     [](ExecutionOutcome& o, std::uint8_t v) { o.success = v != 0; }, 1, 0},
};

template <typename T, std::size_t N, typename F>
void ForColumns(const Column<T> (&columns)[N], F&& f) {
  for (const Column<T>& c : columns) f(c);
}
// Calls f(column) for every column of every type.
template <typename F>
void ForEachColumn(F&& f) {
  ForColumns(kDoubles, f);
  ForColumns(kInts, f);
  ForColumns(kBytes, f);
}

hid_t H5Type(double) { return H5T_NATIVE_DOUBLE; }
hid_t H5Type(std::int64_t) { return H5T_NATIVE_INT64; }
hid_t H5Type(std::uint8_t) { return H5T_NATIVE_UINT8; }

std::vector<double> ReadColumn(const h5::Node& g, const Column<double>& c) { return g.ReadDoubles(c.name); }
std::vector<std::int64_t> ReadColumn(const h5::Node& g, const Column<std::int64_t>& c) { return g.ReadInts(c.name); }
std::vector<std::uint8_t> ReadColumn(const h5::Node& g, const Column<std::uint8_t>& c) {
  const std::vector<std::int64_t> v = g.ReadInts(c.name);
  return std::vector<std::uint8_t>(v.begin(), v.end());
}

void WriteHeader(const h5::Node& f, const OutcomeFileHeader& h) {
  f.SetAttr("format", std::string(kOutcomesFormat));
  f.SetAttr("format_version", kOutcomesFormatVersion);
  WriteProvenance(f, h.provenance);
  f.SetAttr("plans_file", h.plans_file);
  f.SetAttr("plans_hash_fnv1a64", h.plans_hash);
  f.SetAttr(kPlansModelFingerprintAttr, h.plans_model_fingerprint);
  f.SetAttr("method", h.method);
  f.SetAttr("particles", h.particles);
  f.SetAttr("seed", static_cast<std::int64_t>(h.seed));
  f.SetAttr("vary", h.vary);
  f.SetAttr("executions_per_plan", h.executions_per_plan);
  f.SetAttr("conditions", h.conditions);
  f.SetAttr("executions_per_condition", h.executions_per_condition);
  f.SetAttr("settle_time_s", h.settle_time_s);
  f.SetAttr("execution", h.execution);
  if (h.ends_at_insertion >= 0) f.SetAttr("execution_ends_at_insertion", h.ends_at_insertion);  // -1: not recorded
  f.SetAttr("total", h.total);
  f.SetAttr("shard_index", h.shard.index);
  f.SetAttr("shard_count", h.shard.count);
  f.SetAttr("first_execution", h.first_execution);
  f.SetAttr("executions_total", h.executions_total > 0 ? h.executions_total : h.total);  // 0: a whole run
  std::string names;
  for (const EvalInterval& i : h.intervals) {
    names += (names.empty() ? "" : ",") + i.parameter;
    f.SetAttr("nominal_" + i.parameter, i.nominal);
    f.SetAttr("eval_min_" + i.parameter, i.min);
    f.SetAttr("eval_max_" + i.parameter, i.max);
  }
  f.SetAttr("parameters", names);
}

OutcomeFileHeader ReadHeader(const h5::Node& f) {
  if (!f.HasAttr("format") || f.StringAttr("format") != kOutcomesFormat) {
    f.Fail("not an rcap outcomes file (root attribute 'format' is not '" + std::string(kOutcomesFormat) + "')");
  }
  const std::int64_t version = f.IntAttr("format_version");
  if (version < kOutcomesOldestReadableVersion || version > kOutcomesFormatVersion) {
    f.Fail("unsupported outcomes format version " + std::to_string(version) + " (this rcap reads versions " +
           std::to_string(kOutcomesOldestReadableVersion) + " to " + std::to_string(kOutcomesFormatVersion) +
           "; re-run rcap-evaluate)");
  }
  OutcomeFileHeader h;
  h.format_version = version;
  h.provenance = ReadProvenance(f, /*with_model=*/version >= 4);
  h.plans_file = f.StringAttr("plans_file");
  h.plans_hash = f.StringAttr("plans_hash_fnv1a64");
  if (version >= 4) {
    h.plans_model_fingerprint = f.StringAttr(kPlansModelFingerprintAttr);
    if (!h.plans_model_fingerprint.empty() && !IsModelFingerprint(h.plans_model_fingerprint)) {
      f.Fail(std::string("attribute '") + kPlansModelFingerprintAttr + "' must be empty or 16 hex digits, got '" +
             h.plans_model_fingerprint + "'");
    }
  }
  h.method = f.StringAttr("method");
  h.particles = f.IntAttr("particles");
  h.seed = static_cast<std::uint64_t>(f.IntAttr("seed"));
  h.vary = f.StringAttr("vary");
  h.executions_per_plan = f.IntAttr("executions_per_plan");
  h.conditions = f.StringAttr("conditions");
  h.executions_per_condition = f.IntAttr("executions_per_condition");
  h.settle_time_s = f.DoubleAttr("settle_time_s");
  h.execution = ReadExecution(f);
  h.ends_at_insertion = ReadEndsAtInsertion(f);
  h.total = f.IntAttr("total");
  h.executions_total = h.total;
  if (f.HasAttr("shard_count")) {  // optional: files without them are whole runs
    h.shard.index = f.IntAttr("shard_index");
    h.shard.count = f.IntAttr("shard_count");
    h.first_execution = f.IntAttr("first_execution");
    h.executions_total = f.IntAttr("executions_total");
    if (h.shard.count < 1 || h.shard.index < 1 || h.shard.index > h.shard.count) {
      f.Fail("attribute 'shard_index' / 'shard_count' out of range: " + h.shard.Name());
    }
    const auto [begin, end] = ShardRange(h.executions_total, h.shard);
    if (h.first_execution != begin || h.total != end - begin) {
      f.Fail("attributes 'first_execution' " + std::to_string(h.first_execution) + " and 'total' " +
             std::to_string(h.total) + " are not shard " + h.shard.Name() + " of " + std::to_string(h.executions_total) +
             " executions");
    }
  }
  if (version >= 3) {
    std::istringstream names(f.StringAttr("parameters"));
    std::string name;
    while (std::getline(names, name, ',')) {
      h.intervals.push_back(EvalInterval{name, f.DoubleAttr("nominal_" + name), f.DoubleAttr("eval_min_" + name),
                                         f.DoubleAttr("eval_max_" + name)});
    }
  }
  return h;
}

}  // namespace

const EvalInterval& OutcomeFileHeader::Interval(const std::string& parameter, const std::string& file) const {
  for (const EvalInterval& i : intervals) {
    if (i.parameter == parameter) return i;
  }
  if (format_version < 3) {
    throw std::runtime_error(file + ": outcomes format version " + std::to_string(format_version) +
                             " does not record evaluation intervals; re-run rcap-evaluate to get them");
  }
  throw std::runtime_error(file + ": scenario '" + provenance.scenario + "' has no parameter '" + parameter + "'");
}

OutcomeWriter::OutcomeWriter(const std::string& path, const OutcomeFileHeader& h, bool resume)
    : output_(path), total_(h.total) {
  CheckEndsAtInsertion(path, h.execution, h.ends_at_insertion);  // before any file is touched
  if (resume && output_.TmpExists()) {
    // A .tmp that HDF5 cannot open was cut off while being created or flushed (a kill at that moment):
    // it is started over, which gives the same outcomes (draws are keyed by execution index).
    try {
      file_ = std::make_unique<h5::Node>(h5::OpenFile(output_.tmp(), /*writable=*/true));
    } catch (const std::runtime_error& e) {
      damaged_ = e.what();
      output_.Discard();
    }
  }
  if (file_) {
    const OutcomeFileHeader old = ReadHeader(*file_);
    auto same = [&](bool equal, const char* what) {
      if (!equal) file_->Fail(std::string("cannot resume: '") + what + "' differs from this run's");
    };
    same(old.provenance.scenario_ini == h.provenance.scenario_ini, "scenario_ini");
    same(old.provenance.model.fingerprint == h.provenance.model.fingerprint, kModelFingerprintAttr);
    same(old.plans_hash == h.plans_hash, "plans_hash_fnv1a64");
    same(old.seed == h.seed, "seed");
    same(old.vary == h.vary, "vary");
    same(old.executions_per_plan == h.executions_per_plan, "executions_per_plan");
    same(old.conditions == h.conditions, "conditions");
    same(old.settle_time_s == h.settle_time_s, "settle_time_s");
    same(old.execution == h.execution, "execution");
    same(old.ends_at_insertion == h.ends_at_insertion, "execution_ends_at_insertion");
    same(old.total == h.total, "total");
    same(old.shard == h.shard, "shard_index");
    same(old.first_execution == h.first_execution, "first_execution");
    same(old.executions_total == (h.executions_total > 0 ? h.executions_total : h.total), "executions_total");
    completed_ = file_->IntAttr("completed");
    if (completed_ < 0 || completed_ > total_) file_->Fail("cannot resume: attribute 'completed' is out of range");
    outcomes_ = std::make_unique<h5::Node>(file_->OpenGroup("outcomes"));
    // A block that was being written when the run stopped is cut back to the last complete one; a
    // column with fewer rows than were completed is damaged and cannot be continued.
    ForEachColumn([&](const auto& c) {
      const hsize_t rows = outcomes_->Length(c.name);
      if (rows < static_cast<hsize_t>(completed_)) {
        outcomes_->Fail("cannot resume: column '" + std::string(c.name) + "' holds " + std::to_string(rows) +
                        " rows, fewer than the " + std::to_string(completed_) +
                        " completed executions (a damaged file: remove it and start over)");
      }
    });
    ForEachColumn([&](const auto& c) { outcomes_->Truncate(c.name, completed_); });
    return;
  }
  file_ = std::make_unique<h5::Node>(h5::CreateFile(output_.tmp()));
  WriteHeader(*file_, h);
  file_->SetAttr("completed", std::int64_t{0});
  outcomes_ = std::make_unique<h5::Node>(file_->CreateGroup("outcomes"));
  ForEachColumn([&](const auto& c) { outcomes_->CreateExtendable(c.name, H5Type(c.missing)); });
  outcomes_->SetAttr("failure_codes", std::string(FailureCodeList()));
}

void OutcomeWriter::Append(const std::vector<ExecutionOutcome>& block) {
  if (completed_ + static_cast<std::int64_t>(block.size()) > total_) throw std::logic_error("more outcomes than executions");
  try {
    AppendUnchecked(block);
  } catch (const std::runtime_error& e) {
    Abandon(e);
  }
}

void OutcomeWriter::Abandon(const std::runtime_error& e) {
  // A failed write (a full disk) leaves an HDF5 file whose end lies beyond its last byte: HDF5 cannot
  // open it again (measured: every such .tmp), so it cannot be resumed. Remove it rather than leave a
  // damaged file behind on a full disk.
  outcomes_.reset();
  file_.reset();
  output_.Discard();
  throw std::runtime_error(std::string(e.what()) + "; " + output_.tmp() +
                           " cannot be continued and was removed: free space and run again");
}

void OutcomeWriter::AppendUnchecked(const std::vector<ExecutionOutcome>& block) {
  ForEachColumn([&](const auto& c) {
    std::vector<decltype(c.missing)> v;
    v.reserve(block.size());
    for (const ExecutionOutcome& o : block) v.push_back(c.get(o));
    outcomes_->Append(c.name, v);
  });
  // The rows reach the disk before the count that declares them complete, so a failed write (a full
  // disk) leaves a .tmp whose 'completed' never runs ahead of its columns: --resume can continue it.
  file_->Flush();
  completed_ += static_cast<std::int64_t>(block.size());
  file_->SetAttr("completed", completed_);
  file_->Flush();
}

void OutcomeWriter::Finish() {
  if (completed_ != total_) throw std::logic_error("OutcomeWriter::Finish before every execution was written");
  outcomes_.reset();
  try {
    file_->CloseFile();
  } catch (const std::runtime_error& e) {
    Abandon(e);
  }
  file_.reset();
  output_.Commit();
}

OutcomeTable ReadOutcomeFile(const std::string& path) {
  const h5::Node f = h5::OpenFile(path);
  OutcomeTable t;
  t.header = ReadHeader(f);
  const h5::Node g = f.OpenGroup("outcomes");
  const std::size_t n = static_cast<std::size_t>(t.header.total);
  t.rows.resize(n);
  ForEachColumn([&](const auto& c) {
    if (t.header.format_version < c.since_version) {
      for (ExecutionOutcome& o : t.rows) c.set(o, c.missing);
      return;
    }
    const auto v = ReadColumn(g, c);
    if (v.size() != n) g.Fail(std::string("dataset '") + c.name + "' has the wrong length (incomplete file?)");
    for (std::size_t i = 0; i < n; ++i) c.set(t.rows[i], v[i]);
  });
  return t;
}

OutcomeFileHeader ReadOutcomeHeader(const std::string& path) { return ReadHeader(h5::OpenFile(path)); }

std::vector<std::string> OutcomeColumns() {
  std::vector<std::string> names;
  ForEachColumn([&](const auto& c) { names.push_back(c.name); });
  return names;
}

}  // namespace rcap
