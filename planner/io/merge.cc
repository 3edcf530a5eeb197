#include "planner/io/merge.h"

#include <algorithm>
#include <cstdio>
#include <map>
#include <stdexcept>

#include "planner/base/atomic_file.h"
#include "planner/io/h5.h"
#include "planner/io/outcome_file.h"
#include "planner/io/plan_file.h"

namespace rcap {
namespace {

// A double in full precision (17 significant digits: the same text only for the same value).
std::string Exact(double v) {
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.17g", v);
  return buf;
}

std::string FormatOf(const std::string& path) {
  const h5::Node f = h5::OpenFile(path);
  if (!f.HasAttr("format")) f.Fail("not an rcap plans or outcomes file (no root attribute 'format')");
  const std::string format = f.StringAttr("format");
  if (format != kPlansFormat && format != kOutcomesFormat) {
    f.Fail("not an rcap plans or outcomes file (root attribute 'format' is '" + format + "')");
  }
  return format;
}

// The fields two shards of one run share, as (name, value) pairs: the first that differs is named.
using Fields = std::vector<std::pair<std::string, std::string>>;

void AddProvenance(const Provenance& p, Fields* f) {
  f->insert(f->end(), {{"scenario", p.scenario},
                       {"scenario_ini", p.scenario_ini},
                       {kModelFingerprintAttr, p.model.fingerprint},
                       {"rcap_version", p.rcap_version},
                       {"mujoco_version", p.mujoco_version}});
}

Fields RunFields(const PlanFileHeader& h) { return PlanRunFields(h); }

Fields RunFields(const OutcomeFileHeader& h) {
  Fields f;
  AddProvenance(h.provenance, &f);
  std::string intervals;
  for (const EvalInterval& i : h.intervals) {
    intervals += i.parameter + " " + Exact(i.nominal) + " " + Exact(i.min) + " " + Exact(i.max) + ";";
  }
  f.insert(f.end(), {{"plans_hash_fnv1a64", h.plans_hash},
                     {"plans_model_fingerprint_fnv1a64", h.plans_model_fingerprint},
                     {"method", h.method},
                     {"particles", std::to_string(h.particles)},
                     {"seed", std::to_string(h.seed)},
                     {"vary", h.vary},
                     {"executions_per_plan", std::to_string(h.executions_per_plan)},
                     {"conditions", h.conditions},
                     {"executions_per_condition", std::to_string(h.executions_per_condition)},
                     {"settle_time_s", Exact(h.settle_time_s)},
                     {"execution", h.execution},
                     {"execution_ends_at_insertion", std::to_string(h.ends_at_insertion)},
                     {"parameters", intervals},
                     {"executions_total", std::to_string(h.executions_total)},
                     {"shard_count", std::to_string(h.shard.count)}});
  return f;
}

// Checks that the shards form one run, each shard exactly once; returns them in shard order.
template <typename Header>
std::vector<std::size_t> CheckShards(const std::vector<std::string>& inputs, const std::vector<Header>& headers) {
  const Fields first = RunFields(headers[0]);
  for (std::size_t i = 1; i < inputs.size(); ++i) {
    const Fields other = RunFields(headers[i]);
    for (std::size_t k = 0; k < first.size(); ++k) {
      if (other[k].second != first[k].second) {
        const std::string what = first[k].first == "shard_count"
                                     ? "it is shard " + headers[i].shard.Name() + ", " + inputs[0] + " is shard " +
                                           headers[0].shard.Name()
                                     : "its '" + first[k].first + "' differs from that of " + inputs[0];
        throw std::runtime_error(inputs[i] + ": not a shard of the same run: " + what);
      }
    }
  }
  const std::int64_t n = headers[0].shard.count;
  std::map<std::int64_t, std::size_t> by_index;
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    const auto [it, fresh] = by_index.emplace(headers[i].shard.index, i);
    if (!fresh) {
      throw std::runtime_error(inputs[i] + ": shard " + headers[i].shard.Name() + " is given twice (also " +
                               inputs[it->second] + ")");
    }
  }
  for (std::int64_t s = 1; s <= n; ++s) {
    if (!by_index.count(s)) {
      throw std::runtime_error("shard " + std::to_string(s) + "/" + std::to_string(n) + " of the run of " + inputs[0] +
                               " is missing (" + std::to_string(inputs.size()) + " of " + std::to_string(n) +
                               " shards given)");
    }
  }
  std::vector<std::size_t> order;
  for (const auto& [index, i] : by_index) order.push_back(i);
  return order;
}

}  // namespace

MergeSummary MergeShardFiles(const std::vector<std::string>& inputs, const std::string& out,
                             const std::string& command_line) {
  if (inputs.empty()) throw std::runtime_error("no shard files to merge");
  std::vector<std::string> formats;
  for (const std::string& in : inputs) formats.push_back(FormatOf(in));
  for (std::size_t i = 1; i < inputs.size(); ++i) {
    if (formats[i] != formats[0]) {
      throw std::runtime_error(inputs[i] + ": a " + formats[i] + " file, but " + inputs[0] + " is a " + formats[0] +
                               " file: merge plans and outcomes separately");
    }
  }
  MergeSummary summary;
  if (formats[0] == kPlansFormat) {
    std::vector<PlanFile> files;
    std::vector<PlanFileHeader> headers;
    for (const std::string& in : inputs) {
      files.push_back(ReadPlanFile(in));
      headers.push_back(files.back().header);
    }
    const std::vector<std::size_t> order = CheckShards(inputs, headers);
    PlanFileHeader h = headers[order[0]];
    std::vector<StoredPlan> plans;
    for (std::size_t i : order) {
      for (StoredPlan& p : files[i].plans) plans.push_back(std::move(p));
    }
    h.shard = Shard{};
    h.provenance.command_line += "; merged by: " + command_line;
    WritePlanFile(out, h, plans);
    summary.kind = "plans";
    summary.items = static_cast<std::int64_t>(plans.size());
    summary.shards = headers[0].shard.count;
    return summary;
  }
  // Headers first; then one shard at a time, so memory holds the largest shard, not the run.
  std::vector<OutcomeFileHeader> headers;
  for (const std::string& in : inputs) headers.push_back(ReadOutcomeHeader(in));
  const std::vector<std::size_t> order = CheckShards(inputs, headers);
  OutcomeFileHeader h = headers[order[0]];
  h.shard = Shard{};
  h.first_execution = 0;
  h.total = h.executions_total;
  h.provenance.command_line += "; merged by: " + command_line;
  try {
    OutcomeWriter writer(out, h, /*resume=*/false);
    for (std::size_t i : order) writer.Append(ReadOutcomeFile(inputs[i]).rows);
    writer.Finish();
  } catch (...) {  // a shard that cannot be read after all: leave nothing behind
    AtomicOutput(out).Discard();
    throw;
  }
  summary.kind = "outcomes";
  summary.items = h.total;
  summary.shards = headers[0].shard.count;
  return summary;
}

}  // namespace rcap
