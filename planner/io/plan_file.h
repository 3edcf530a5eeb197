#pragma once
// rcap's plans file (HDF5): what rcap-plan writes and the evaluator reads. Layout in docs/FORMATS.md.

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "planner/base/atomic_file.h"

#include "planner/base/model_params.h"
#include "planner/base/reference.h"
#include "planner/base/shard.h"
#include "planner/io/plan.h"
#include "planner/io/provenance.h"

namespace rcap {
namespace h5 {
class Node;
}

inline constexpr const char* kPlansFormat = "rcap-plans";
/// Version 2 added the particle design and validation settings, each trajectory's validation
/// records and robustness estimate, and the summary columns for them; version 3 the scenario's model
/// (fingerprint and MJCF texts, Provenance::model); version 4 the progress keys as a matrix with
/// their names (the group `progress`'s dataset `keys`, attributes `key_names`, `key_senses`) instead
/// of four columns. Version 1 to 3 files are read (without what they lack; version 3's four progress
/// columns as keys of their names).
inline constexpr std::int64_t kPlansFormatVersion = 4;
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
  /// Shortening candidates tried on each solved plan, as resolved (-1: not recorded, files written
  /// before the attribute existed).
  std::int64_t shorten_checks = -1;
  /// The shortening guard's set size, as resolved (-1: not recorded, files written before it).
  std::int64_t shorten_guard = -1;
  std::string config_text;  ///< rcap-plan's config file text, if any
  /// How the plans were made to be executed (ExecutionName: "open-loop" or "goal-held"; the particles
  /// were simulated so). Files without the attribute: "open-loop".
  std::string execution = "open-loop";
  /// 1: the goal-held executions ended at the confirmed insertion (goal.end_when_held); 0: open loop,
  /// or goal-held executions held to the plan's end; -1: not recorded (a goal-held file written
  /// before 2026-12-22; ReadEndsAtInsertion), and then not written either.
  std::int64_t ends_at_insertion = 0;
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

/// The settings that identify a run, as (root attribute, value) pairs: provenance (scenario, its INI,
/// the model fingerprint, versions), the request (method, particles, seed, budgets, design, scales,
/// validation, estimate, shortening, the config text) and the run's size and split (K, shard count).
/// Two files with the same fields hold trajectories of one run (rcap-merge); a resumed run must also
/// have the same shard_index (PlanWriter). The command line is not among them.
std::vector<std::pair<std::string, std::string>> PlanRunFields(const PlanFileHeader& h);

/// Writes a plans file one trajectory at a time to PATH.tmp, so that a killed run keeps the trajectories
/// it finished, and renames it to PATH when every trajectory of the file's shard is in it. In PATH.tmp,
/// the root attribute `completed` counts the trajectories written (flushed before it is raised); Finish
/// writes /summary and `trajectories`, removes `completed` and renames: a finished file is the same as
/// one written at once.
class PlanWriter {
 public:
  /// Creates PATH.tmp with the header. With `resume`, reopens an existing PATH.tmp instead after
  /// checking that it belongs to the same run (every PlanRunFields entry and shard_index; else throws
  /// "PATH.tmp: cannot resume: 'FIELD' differs ..."), reads the trajectories it completed and removes
  /// one that was being written when the run stopped. A PATH.tmp that HDF5 cannot open (a kill while it
  /// was created or flushed) is removed and started over (damaged_tmp() says why); without `resume`
  /// an existing PATH.tmp is replaced (replaced_tmp()).
  PlanWriter(const std::string& path, const PlanFileHeader& header, bool resume);
  ~PlanWriter();
  PlanWriter(const PlanWriter&) = delete;
  PlanWriter& operator=(const PlanWriter&) = delete;

  /// The trajectories in the file so far (those resumed first), in index order.
  const std::vector<StoredPlan>& plans() const { return plans_; }
  /// How many trajectories came from a resumed PATH.tmp.
  std::int64_t resumed() const { return resumed_; }
  /// The trajectory index to plan next (end() when every one is written).
  std::int64_t next() const { return begin_ + static_cast<std::int64_t>(plans_.size()); }
  std::int64_t begin() const { return begin_; }
  std::int64_t end() const { return end_; }
  const std::string& damaged_tmp() const { return damaged_; }
  bool replaced_tmp() const { return replaced_; }

  /// Writes trajectory next() and flushes it to disk. A failed write (a full disk) removes PATH.tmp,
  /// which HDF5 could not reopen, and throws saying so.
  void Append(const StoredPlan& plan);
  /// Writes the summary, closes and renames PATH.tmp to PATH; requires every trajectory.
  void Finish();

 private:
  [[noreturn]] void Abandon(const std::runtime_error& e);
  void OpenForResume(const PlanFileHeader& h);

  AtomicOutput output_;
  std::int64_t begin_ = 0;
  std::int64_t end_ = 0;
  std::int64_t resumed_ = 0;
  std::string damaged_;
  bool replaced_ = false;
  std::vector<StoredPlan> plans_;
  std::unique_ptr<h5::Node> file_;
};

/// Writes a whole file atomically (a PlanWriter: PATH.tmp, then rename).
void WritePlanFile(const std::string& path, const PlanFileHeader& header, const std::vector<StoredPlan>& plans);

struct PlanFile {
  PlanFileHeader header;
  std::vector<StoredPlan> plans;
};

/// Reads a plans file; throws std::runtime_error naming the file and what is wrong.
PlanFile ReadPlanFile(const std::string& path);

/// The plans file's schema, from the tables that write and read it (docs/FORMATS.md lists them; a test
/// checks it): the datasets of /summary, the attributes of each /trajectories/NNNNNN group, and the
/// datasets of that group's subgroups as "group/name" (controls, reference, particles, validation,
/// progress).
std::vector<std::string> PlanSummaryColumns();
std::vector<std::string> PlanTrajectoryAttributes();
std::vector<std::string> PlanTrajectoryDatasets();
/// The attributes of a trajectory's `progress` group (the key matrix's names and senses), and the
/// columns that held the progress keys before version 4.
std::vector<std::string> PlanProgressAttributes();
std::vector<std::string> PlanLegacyProgressColumns();

/// One plan's reference as CSV at the control rate, units in the header.
std::string ReferenceCsv(const StoredPlan& plan);

}  // namespace rcap
