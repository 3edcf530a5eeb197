#include "planner/io/outcome_file.h"

#include <cstdio>
#include <filesystem>
#include <sstream>
#include <stdexcept>

namespace rcap {
namespace {

const char* const kDoubles[] = {"offset_x_m", "offset_y_m", "friction", "stiffness_Nm_per_rad", "damping_Nms_per_rad",
                                "goal_distance_m", "peak_torque_ratio", "max_penetration_m", "first_goal_time_s"};
const char* const kInts[] = {"plan", "draw", "failure", "condition"};

double Field(const ExecutionOutcome& o, int i) {
  switch (i) {
    case 0: return o.params.offset_x_m;
    case 1: return o.params.offset_y_m;
    case 2: return o.params.friction;
    case 3: return o.params.stiffness_Nm_per_rad;
    case 4: return o.params.damping_Nms_per_rad;
    case 5: return o.goal_distance_m;
    case 6: return o.peak_torque_ratio;
    case 7: return o.max_penetration_m;
    default: return o.first_goal_time_s;
  }
}

void WriteHeader(const h5::Node& f, const OutcomeFileHeader& h) {
  f.SetAttr("format", std::string(kOutcomesFormat));
  f.SetAttr("format_version", kOutcomesFormatVersion);
  f.SetAttr("scenario", h.scenario);
  f.SetAttr("scenario_ini", h.scenario_ini);
  f.SetAttr("plans_file", h.plans_file);
  f.SetAttr("plans_hash_fnv1a64", h.plans_hash);
  f.SetAttr("method", h.method);
  f.SetAttr("particles", h.particles);
  f.SetAttr("seed", static_cast<std::int64_t>(h.seed));
  f.SetAttr("vary", h.vary);
  f.SetAttr("executions_per_plan", h.executions_per_plan);
  f.SetAttr("conditions", h.conditions);
  f.SetAttr("executions_per_condition", h.executions_per_condition);
  f.SetAttr("settle_time_s", h.settle_time_s);
  f.SetAttr("total", h.total);
  f.SetAttr("command_line", h.command_line);
  f.SetAttr("rcap_version", h.rcap_version);
  f.SetAttr("mujoco_version", h.mujoco_version);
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
  h.scenario = f.StringAttr("scenario");
  h.scenario_ini = f.StringAttr("scenario_ini");
  h.plans_file = f.StringAttr("plans_file");
  h.plans_hash = f.StringAttr("plans_hash_fnv1a64");
  h.method = f.StringAttr("method");
  h.particles = f.IntAttr("particles");
  h.seed = static_cast<std::uint64_t>(f.IntAttr("seed"));
  h.vary = f.StringAttr("vary");
  h.executions_per_plan = f.IntAttr("executions_per_plan");
  h.conditions = f.StringAttr("conditions");
  h.executions_per_condition = f.IntAttr("executions_per_condition");
  h.settle_time_s = f.DoubleAttr("settle_time_s");
  h.total = f.IntAttr("total");
  h.command_line = f.StringAttr("command_line");
  h.rcap_version = f.StringAttr("rcap_version");
  h.mujoco_version = f.StringAttr("mujoco_version");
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
  throw std::runtime_error(file + ": scenario '" + scenario + "' has no parameter '" + parameter + "'");
}

OutcomeWriter::OutcomeWriter(const std::string& path, const OutcomeFileHeader& h, bool resume)
    : path_(path), tmp_(path + ".tmp"), total_(h.total) {
  if (resume && std::filesystem::exists(tmp_)) {
    file_ = std::make_unique<h5::Node>(h5::OpenFile(tmp_, /*writable=*/true));
    const OutcomeFileHeader old = ReadHeader(*file_);
    auto same = [&](bool equal, const char* what) {
      if (!equal) file_->Fail(std::string("cannot resume: '") + what + "' differs from this run's");
    };
    same(old.scenario_ini == h.scenario_ini, "scenario_ini");
    same(old.plans_hash == h.plans_hash, "plans_hash_fnv1a64");
    same(old.seed == h.seed, "seed");
    same(old.vary == h.vary, "vary");
    same(old.executions_per_plan == h.executions_per_plan, "executions_per_plan");
    same(old.conditions == h.conditions, "conditions");
    same(old.settle_time_s == h.settle_time_s, "settle_time_s");
    same(old.total == h.total, "total");
    completed_ = file_->IntAttr("completed");
    outcomes_ = std::make_unique<h5::Node>(file_->OpenGroup("outcomes"));
    // A block that was being written when the run stopped is cut back to the last complete one.
    for (const char* n : kDoubles) outcomes_->Truncate(n, completed_);
    for (const char* n : kInts) outcomes_->Truncate(n, completed_);
    outcomes_->Truncate("success", completed_);
    return;
  }
  if (std::filesystem::path(path).has_parent_path()) std::filesystem::create_directories(std::filesystem::path(path).parent_path());
  file_ = std::make_unique<h5::Node>(h5::CreateFile(tmp_));
  WriteHeader(*file_, h);
  file_->SetAttr("completed", std::int64_t{0});
  outcomes_ = std::make_unique<h5::Node>(file_->CreateGroup("outcomes"));
  for (const char* n : kDoubles) outcomes_->CreateExtendable(n, H5T_NATIVE_DOUBLE);
  for (const char* n : kInts) outcomes_->CreateExtendable(n, H5T_NATIVE_INT64);
  outcomes_->CreateExtendable("success", H5T_NATIVE_UINT8);
  outcomes_->SetAttr("failure_codes", std::string("0 none, 1 not_inserted, 2 torque_limit, 3 instability, 4 penetration"));
}

void OutcomeWriter::Append(const std::vector<ExecutionOutcome>& block) {
  if (completed_ + static_cast<std::int64_t>(block.size()) > total_) throw std::logic_error("more outcomes than executions");
  for (int i = 0; i < 9; ++i) {
    std::vector<double> v;
    v.reserve(block.size());
    for (const ExecutionOutcome& o : block) v.push_back(Field(o, i));
    outcomes_->Append(kDoubles[i], v);
  }
  std::vector<std::int64_t> plan, draw, failure, condition;
  std::vector<std::uint8_t> success;
  for (const ExecutionOutcome& o : block) {
    plan.push_back(o.plan);
    draw.push_back(o.draw);
    failure.push_back(static_cast<std::int64_t>(o.failure));
    condition.push_back(o.condition);
    success.push_back(o.success);
  }
  outcomes_->Append("plan", plan);
  outcomes_->Append("draw", draw);
  outcomes_->Append("failure", failure);
  outcomes_->Append("condition", condition);
  outcomes_->Append("success", success);
  completed_ += static_cast<std::int64_t>(block.size());
  file_->SetAttr("completed", completed_);
  H5Fflush(file_->id(), H5F_SCOPE_GLOBAL);
}

void OutcomeWriter::Finish() {
  if (completed_ != total_) throw std::logic_error("OutcomeWriter::Finish before every execution was written");
  outcomes_.reset();
  file_.reset();
  if (std::rename(tmp_.c_str(), path_.c_str()) != 0) throw std::runtime_error(path_ + ": cannot rename " + tmp_);
}

OutcomeTable ReadOutcomeFile(const std::string& path) {
  const h5::Node f = h5::OpenFile(path);
  OutcomeTable t;
  t.header = ReadHeader(f);
  const h5::Node g = f.OpenGroup("outcomes");
  const std::size_t n = static_cast<std::size_t>(t.header.total);
  std::vector<std::vector<double>> d;
  for (const char* name : kDoubles) {
    d.push_back(g.ReadDoubles(name));
    if (d.back().size() != n) g.Fail(std::string("dataset '") + name + "' has the wrong length (incomplete file?)");
  }
  const std::vector<std::int64_t> plan = g.ReadInts("plan"), draw = g.ReadInts("draw"), failure = g.ReadInts("failure");
  const std::vector<std::int64_t> success = g.ReadInts("success");
  const std::vector<std::int64_t> condition = g.ReadInts("condition");
  if (plan.size() != n || draw.size() != n || failure.size() != n || success.size() != n || condition.size() != n) {
    g.Fail("datasets have the wrong length (incomplete file?)");
  }
  t.rows.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    ExecutionOutcome& o = t.rows[i];
    o.plan = plan[i];
    o.draw = draw[i];
    o.params = ModelParams{d[0][i], d[1][i], d[2][i], d[3][i], d[4][i]};
    o.goal_distance_m = d[5][i];
    o.peak_torque_ratio = d[6][i];
    o.max_penetration_m = d[7][i];
    o.first_goal_time_s = d[8][i];
    o.failure = static_cast<Failure>(failure[i]);
    o.success = success[i] != 0;
    o.condition = condition[i];
  }
  return t;
}

}  // namespace rcap
