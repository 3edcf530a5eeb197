#pragma once
// rcap's plans file (HDF5): what rcap-plan writes and the evaluator reads. Layout in docs/FORMATS.md.

#include <cstdint>
#include <string>
#include <vector>

#include "planner/base/model_params.h"
#include "planner/base/reference.h"
#include "planner/base/shard.h"
#include "planner/io/plan.h"
#include "planner/io/provenance.h"

namespace rcap {

inline constexpr const char* kPlansFormat = "rcap-plans";
/// Version 2 added the particle design and validation settings, each trajectory's validation
/// records and robustness estimate, and the summary columns for them; version 3 the scenario's model
/// (fingerprint and MJCF texts, Provenance::model). Version 1 and 2 files are read (without those).
inline constexpr std::int64_t kPlansFormatVersion = 3;
inline constexpr std::int64_t kPlansOldestReadableVersion = 1;

/// Provenance and request, stored as root attributes (and the provenance's /mjcf group).
struct PlanFileHeader {
  Provenance provenance;  ///< the scenario, its INI and model, the command line and versions
  std::string method;
  std::int64_t particles = 0;
  std::uint64_t seed = 0;
  double time_budget_s = 0;
  std::int64_t max_iterations = 0;
  std::string draw_scale;
  std::string design;                    ///< particle design ("random", "lhs"; "" before version 2)
  std::int64_t validation_particles = 0;
  std::string validation_scale;          ///< "" before version 2
  std::int64_t validation_rounds = 0;
  std::int64_t estimate_particles = 0;
  std::string config_text;  ///< rcap-plan's config file text, if any
  /// Which share of the run this file holds (docs/SCALE.md): shard I/N plans the trajectories
  /// ShardRange(trajectories_total, shard); 1/1 for an unsharded (or merged) file. Files without
  /// these attributes are whole runs.
  Shard shard;
  std::int64_t trajectories_total = 0;  ///< K of the whole run (0: the file's trajectory count)
  std::int64_t format_version = kPlansFormatVersion;  ///< of the file read
};

/// One stored trajectory.
struct StoredPlan {
  std::uint64_t index = 0;
  PlannerStatus status = PlannerStatus::kTimeout;
  PlannerMetrics metrics;
  std::vector<Control> controls;
  Reference reference;
  /// The final belief: the design's particles, then those added by augmentation.
  std::vector<ModelParams> particles;
  std::vector<double> final_goal_distance_m;  ///< per particle, at the plan's end (planner's view)
  RobustnessEstimate estimate;               ///< trials 0: none
  /// The round in which each particle joined the belief (-1: the design), derived from the
  /// validation records.
  std::vector<int> AddedInRound() const;
  bool solved() const { return status == PlannerStatus::kExactSolution; }
};

/// Writes the file atomically (PATH.tmp, then rename).
void WritePlanFile(const std::string& path, const PlanFileHeader& header, const std::vector<StoredPlan>& plans);

struct PlanFile {
  PlanFileHeader header;
  std::vector<StoredPlan> plans;
};

/// Reads a plans file; throws std::runtime_error naming the file and what is wrong.
PlanFile ReadPlanFile(const std::string& path);

/// One plan's reference as CSV at the control rate, units in the header.
std::string ReferenceCsv(const StoredPlan& plan);

}  // namespace rcap
