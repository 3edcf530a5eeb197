#include "planner/io/plan_file.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <set>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "planner/io/h5.h"

namespace rcap {
namespace {

using Rows = std::vector<double>;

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

const char* const kRejectionColumns[] = {"", "rejected_torque", "rejected_instability", "rejected_penetration",
                                         "rejected_contact_force", "rejected_ik_failure",
                                         "rejected_left_goal"};

PlannerStatus ParseStatus(const h5::Node& g, const std::string& s) {
  if (s == "exact") return PlannerStatus::kExactSolution;
  if (s == "timeout") return PlannerStatus::kTimeout;
  if (s == "invalid_start") return PlannerStatus::kInvalidStart;
  g.Fail("unknown status '" + s + "'");
}

Rows ReadMatrix(const h5::Node& g, const std::string& name, std::size_t rows, std::size_t cols) {
  std::vector<hsize_t> dims;
  Rows v = g.ReadDoubles(name, &dims);
  if (dims.size() != 2 || dims[0] != rows || dims[1] != cols) {
    g.Fail("dataset '" + name + "' has the wrong shape (expected " + std::to_string(rows) + " x " +
           std::to_string(cols) + ")");
  }
  return v;
}

Rows ReadVector(const h5::Node& g, const std::string& name, std::size_t n) {
  std::vector<hsize_t> dims;
  Rows v = g.ReadDoubles(name, &dims);
  if (dims.size() != 1 || dims[0] != n) g.Fail("dataset '" + name + "' must have " + std::to_string(n) + " rows");
  return v;
}

// A plan's numbers are replayed as they are: a NaN or infinity in them is a damaged file, named here
// rather than replayed as thousands of "unstable" executions.
void RequireFinite(const h5::Node& g, const std::string& name, const Rows& v, std::size_t cols) {
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i])) {
      g.Fail("dataset '" + name + "' holds a non-finite value at row " + std::to_string(i / cols) +
             (cols > 1 ? ", column " + std::to_string(i % cols) : std::string()));
    }
  }
}

// Root attributes of the request and provenance; `trajectories` is written when the file is finished.
void WriteHeader(const h5::Node& f, const PlanFileHeader& h) {
  f.SetAttr("format", std::string(kPlansFormat));
  f.SetAttr("format_version", kPlansFormatVersion);
  WriteProvenance(f, h.provenance);
  f.SetAttr("method", h.method);
  f.SetAttr("particles", h.particles);
  f.SetAttr("seed", static_cast<std::int64_t>(h.seed));
  f.SetAttr("time_budget_s", h.time_budget_s);
  f.SetAttr("max_iterations", h.max_iterations);
  f.SetAttr("draw_scale", h.draw_scale);
  f.SetAttr("design", h.design);
  f.SetAttr("validation_particles", h.validation_particles);
  f.SetAttr("validation_scale", h.validation_scale);
  f.SetAttr("validation_rounds", h.validation_rounds);
  f.SetAttr("estimate_particles", h.estimate_particles);
  if (h.shorten_checks >= 0) f.SetAttr("shorten_checks", h.shorten_checks);
  f.SetAttr("config", h.config_text);
  f.SetAttr("shard_index", h.shard.index);
  f.SetAttr("shard_count", h.shard.count);
  f.SetAttr("trajectories_total", h.trajectories_total);
}

void WriteSummary(const h5::Node& f, const std::vector<StoredPlan>& plans) {
  // A flat table, one row per trajectory (pandas: pd.DataFrame({k: f["summary"][k][:] ...})).
  const h5::Node summary = f.CreateGroup("summary");
  const hsize_t n = plans.size();
  std::vector<std::int64_t> index, status, iterations, nodes, steps, controls, cells, nparticles, added, est_k, est_n,
      validations;
  std::vector<std::uint8_t> solved;
  Rows wall, frac, duration, est_rate, est_lo, est_hi, searched;
  std::vector<std::vector<std::int64_t>> rejected(static_cast<int>(Rejection::kCount));
  for (const StoredPlan& p : plans) {
    index.push_back(static_cast<std::int64_t>(p.index));
    status.push_back(static_cast<std::int64_t>(p.status));
    solved.push_back(p.solved());
    iterations.push_back(p.metrics.iterations);
    nodes.push_back(p.metrics.nodes);
    steps.push_back(p.metrics.simulated_steps);
    cells.push_back(p.metrics.grid_cells);
    controls.push_back(static_cast<std::int64_t>(p.controls.size()));
    wall.push_back(p.metrics.wall_time_s);
    frac.push_back(p.metrics.goal_fraction);
    duration.push_back(p.reference.duration_s());
    nparticles.push_back(static_cast<std::int64_t>(p.particles.size()));
    searched.push_back(p.metrics.shorten.checks > 0 ? p.metrics.shorten.duration_before_s : p.reference.duration_s());
    added.push_back(p.metrics.particles_added);
    validations.push_back(static_cast<std::int64_t>(p.metrics.validation.size()));
    est_k.push_back(p.estimate.successes);
    est_n.push_back(p.estimate.trials);
    est_rate.push_back(p.estimate.rate());
    est_lo.push_back(p.estimate.lower);
    est_hi.push_back(p.estimate.upper);
    for (int r = 1; r < static_cast<int>(Rejection::kCount); ++r) rejected[r].push_back(p.metrics.rejected[r]);
  }
  summary.Write("trajectory", index, {n});
  summary.Write("status", status, {n});
  summary.SetAttr("status_codes", std::string("0 exact, 1 timeout, 2 invalid_start"));
  summary.Write("solved", solved, {n});
  summary.Write("wall_time_s", wall, {n});
  summary.Write("iterations", iterations, {n});
  summary.Write("nodes", nodes, {n});
  summary.Write("grid_cells", cells, {n});
  summary.Write("simulated_steps", steps, {n});
  summary.Write("goal_fraction", frac, {n});
  summary.Write("controls", controls, {n});
  summary.Write("duration_s", duration, {n});
  summary.Write("searched_duration_s", searched, {n});
  summary.Write("particles", nparticles, {n});
  summary.Write("particles_added", added, {n});
  summary.Write("validations", validations, {n});
  summary.Write("estimate_successes", est_k, {n});
  summary.Write("estimate_trials", est_n, {n});
  summary.Write("estimate_rate", est_rate, {n});
  summary.Write("estimate_lower", est_lo, {n});
  summary.Write("estimate_upper", est_hi, {n});
  for (int r = 1; r < static_cast<int>(Rejection::kCount); ++r) summary.Write(kRejectionColumns[r], rejected[r], {n});

}

void WriteTrajectory(const h5::Node& all, const StoredPlan& p) {
  const h5::Node g = all.CreateGroup(TrajectoryName(p.index));
  g.SetAttr("index", static_cast<std::int64_t>(p.index));
  g.SetAttr("status", std::string(StatusName(p.status)));
  g.SetAttr("wall_time_s", p.metrics.wall_time_s);
  g.SetAttr("iterations", p.metrics.iterations);
  g.SetAttr("nodes", p.metrics.nodes);
  g.SetAttr("simulated_steps", p.metrics.simulated_steps);
  g.SetAttr("goal_fraction", p.metrics.goal_fraction);
  g.SetAttr("grid_cells", p.metrics.grid_cells);
  for (int r = 1; r < static_cast<int>(Rejection::kCount); ++r) g.SetAttr(kRejectionColumns[r], p.metrics.rejected[r]);
  g.SetAttr("duration_s", p.reference.duration_s());
  g.SetAttr("particles_added", p.metrics.particles_added);
  g.SetAttr("solution_validation", static_cast<std::int64_t>(p.metrics.solution_validation));
  g.SetAttr("nodes_pruned", p.metrics.nodes_pruned);
  g.SetAttr("estimate_successes", static_cast<std::int64_t>(p.estimate.successes));
  g.SetAttr("estimate_trials", static_cast<std::int64_t>(p.estimate.trials));
  g.SetAttr("estimate_lower", p.estimate.lower);
  g.SetAttr("estimate_upper", p.estimate.upper);
  g.SetAttr("shorten_checks", static_cast<std::int64_t>(p.metrics.shorten.checks));
  g.SetAttr("shorten_accepted", static_cast<std::int64_t>(p.metrics.shorten.accepted));
  g.SetAttr("shorten_duration_before_s", p.metrics.shorten.duration_before_s);
  g.SetAttr("shorten_check_trials", static_cast<std::int64_t>(p.metrics.shorten.check_trials));
  g.SetAttr("shorten_check_successes_before", static_cast<std::int64_t>(p.metrics.shorten.check_successes_before));
  g.SetAttr("shorten_check_successes_after", static_cast<std::int64_t>(p.metrics.shorten.check_successes_after));

  const h5::Node vg = g.CreateGroup("validation");
  {
    std::vector<std::int64_t> it, round, particles, succ, trials;
    std::vector<std::uint8_t> passed;
    for (const ValidationRecord& v : p.metrics.validation) {
      it.push_back(v.iteration);
      round.push_back(v.round);
      particles.push_back(v.particles);
      succ.push_back(v.successes);
      trials.push_back(v.trials);
      passed.push_back(v.passed);
    }
    const hsize_t nv = p.metrics.validation.size();
    vg.Write("iteration", it, {nv});
    vg.Write("round", round, {nv});
    vg.Write("particles", particles, {nv});
    vg.Write("successes", succ, {nv});
    vg.Write("trials", trials, {nv});
    vg.Write("passed", passed, {nv});
  }

  const h5::Node pg = g.CreateGroup("progress");
  std::vector<std::int64_t> it, node, entered, near;
  Rows elapsed, frac_p, dist;
  for (const ProgressRecord& r : p.metrics.progress) {
    it.push_back(r.iteration);
    elapsed.push_back(r.elapsed_s);
    node.push_back(r.node);
    entered.push_back(r.entered_count);
    near.push_back(r.near_count);
    frac_p.push_back(r.goal_fraction);
    dist.push_back(r.mean_goal_distance_m);
  }
  const hsize_t np_rec = p.metrics.progress.size();
  pg.Write("iteration", it, {np_rec});
  pg.Write("elapsed_s", elapsed, {np_rec});
  pg.Write("node", node, {np_rec});
  pg.Write("entered_count", entered, {np_rec});
  pg.Write("near_count", near, {np_rec});
  pg.Write("goal_fraction", frac_p, {np_rec});
  pg.Write("mean_goal_distance_m", dist, {np_rec});

  const h5::Node c = g.CreateGroup("controls");
  Rows pos, rot, q, dur;
  std::vector<std::uint8_t> biased, settle;
  for (const Control& u : p.controls) {
    pos.insert(pos.end(), u.target_position_m.data(), u.target_position_m.data() + 3);
    rot.insert(rot.end(), u.target_rotation_vector.data(), u.target_rotation_vector.data() + 3);
    q.insert(q.end(), u.q_target_rad.data(), u.q_target_rad.data() + kArmDof);
    dur.push_back(u.duration_s);
    biased.push_back(u.goal_biased);
    settle.push_back(u.settle);
  }
  const hsize_t nc = p.controls.size();
  c.Write("target_position_m", pos, {nc, 3});
  c.Write("target_rotation_vector_rad", rot, {nc, 3});
  c.Write("q_target_rad", q, {nc, kArmDof});
  c.Write("duration_s", dur, {nc});
  c.Write("goal_biased", biased, {nc});
  c.Write("settle", settle, {nc});

  const h5::Node ref = g.CreateGroup("reference");
  ref.SetAttr("dt_s", p.reference.dt_s);
  Rows rq, rqd, rqdd;
  for (const ReferencePoint& pt : p.reference.points) {
    rq.insert(rq.end(), pt.q.data(), pt.q.data() + kArmDof);
    rqd.insert(rqd.end(), pt.qd.data(), pt.qd.data() + kArmDof);
    rqdd.insert(rqdd.end(), pt.qdd.data(), pt.qdd.data() + kArmDof);
  }
  const hsize_t nt = p.reference.points.size();
  ref.Write("q_rad", rq, {nt, kArmDof});
  ref.Write("qd_rad_per_s", rqd, {nt, kArmDof});
  ref.Write("qdd_rad_per_s2", rqdd, {nt, kArmDof});

  const h5::Node parts = g.CreateGroup("particles");
  Rows ox, oy, mu, k, d;
  for (const ModelParams& m : p.particles) {
    ox.push_back(m.offset_x_m);
    oy.push_back(m.offset_y_m);
    mu.push_back(m.friction);
    k.push_back(m.stiffness_Nm_per_rad);
    d.push_back(m.damping_Nms_per_rad);
  }
  const hsize_t np = p.particles.size();
  parts.Write("offset_x_m", ox, {np});
  parts.Write("offset_y_m", oy, {np});
  parts.Write("friction", mu, {np});
  parts.Write("stiffness_Nm_per_rad", k, {np});
  parts.Write("damping_Nms_per_rad", d, {np});
  parts.Write("final_goal_distance_m", p.final_goal_distance_m, {p.final_goal_distance_m.size()});
  std::vector<std::int64_t> round_added;
  for (int r : p.AddedInRound()) round_added.push_back(r);
  parts.Write("added_in_round", round_added, {np});
}

// The root attributes (format, version, provenance, request, shard). `trajectories_total` is -1 in
// files without the shard attributes (ReadPlanFile makes it the file's trajectory count).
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
  h.method = f.StringAttr("method");
  h.particles = f.IntAttr("particles");
  h.seed = static_cast<std::uint64_t>(f.IntAttr("seed"));
  h.time_budget_s = f.DoubleAttr("time_budget_s");
  h.max_iterations = f.IntAttr("max_iterations");
  h.draw_scale = f.StringAttr("draw_scale");
  if (version >= 2) {
    h.design = f.StringAttr("design");
    h.validation_particles = f.IntAttr("validation_particles");
    if (f.HasAttr("validation_scale")) h.validation_scale = f.StringAttr("validation_scale");
    h.validation_rounds = f.IntAttr("validation_rounds");
    h.estimate_particles = f.IntAttr("estimate_particles");
  }
  if (f.HasAttr("shorten_checks")) h.shorten_checks = f.IntAttr("shorten_checks");
  h.config_text = f.StringAttr("config");

  h.trajectories_total = -1;
  if (f.HasAttr("shard_count")) {  // optional: files without them are whole runs
    h.shard.index = f.IntAttr("shard_index");
    h.shard.count = f.IntAttr("shard_count");
    h.trajectories_total = f.IntAttr("trajectories_total");
    if (h.shard.count < 1 || h.shard.index < 1 || h.shard.index > h.shard.count || h.trajectories_total < 0) {
      f.Fail("attributes 'shard_index' / 'shard_count' / 'trajectories_total' out of range: shard " + h.shard.Name() +
             " of " + std::to_string(h.trajectories_total));
    }
  }
  return h;
}

// One /trajectories/NNNNNN group of a file of format `version`.
StoredPlan ReadTrajectory(const h5::Node& g, std::int64_t version) {
  StoredPlan p;
  p.index = static_cast<std::uint64_t>(g.IntAttr("index"));
  p.status = ParseStatus(g, g.StringAttr("status"));
  p.metrics.wall_time_s = g.DoubleAttr("wall_time_s");
  p.metrics.iterations = g.IntAttr("iterations");
  p.metrics.nodes = g.IntAttr("nodes");
  p.metrics.simulated_steps = g.IntAttr("simulated_steps");
  p.metrics.goal_fraction = g.DoubleAttr("goal_fraction");
  p.metrics.grid_cells = g.IntAttr("grid_cells");
  for (int r = 1; r < static_cast<int>(Rejection::kCount); ++r) {
    // Files written before a reason existed have no attribute for it: none were counted.
    p.metrics.rejected[r] = g.HasAttr(kRejectionColumns[r]) ? g.IntAttr(kRejectionColumns[r]) : 0;
  }
  if (version >= 2) {
    p.metrics.particles_added = g.IntAttr("particles_added");
    p.metrics.solution_validation = g.HasAttr("solution_validation") ? static_cast<int>(g.IntAttr("solution_validation")) : -1;
    p.metrics.nodes_pruned = g.IntAttr("nodes_pruned");
    p.estimate.successes = static_cast<int>(g.IntAttr("estimate_successes"));
    p.estimate.trials = static_cast<int>(g.IntAttr("estimate_trials"));
    p.estimate.lower = g.DoubleAttr("estimate_lower");
    p.estimate.upper = g.DoubleAttr("estimate_upper");
    ShortenRecord& sr = p.metrics.shorten;
    if (g.HasAttr("shorten_checks")) {
      sr.checks = static_cast<int>(g.IntAttr("shorten_checks"));
      sr.accepted = static_cast<int>(g.IntAttr("shorten_accepted"));
      sr.duration_before_s = g.DoubleAttr("shorten_duration_before_s");
      sr.check_trials = static_cast<int>(g.IntAttr("shorten_check_trials"));
      sr.check_successes_before = static_cast<int>(g.IntAttr("shorten_check_successes_before"));
      sr.check_successes_after = static_cast<int>(g.IntAttr("shorten_check_successes_after"));
    }
    const h5::Node vg = g.OpenGroup("validation");
    const std::vector<std::int64_t> it = vg.ReadInts("iteration"), round = vg.ReadInts("round"),
                                    particles = vg.ReadInts("particles"), succ = vg.ReadInts("successes"),
                                    trials = vg.ReadInts("trials"), passed = vg.ReadInts("passed");
    const std::size_t nv = it.size();
    if (round.size() != nv || particles.size() != nv || succ.size() != nv || trials.size() != nv ||
        passed.size() != nv) {
      vg.Fail("validation datasets differ in length");
    }
    for (std::size_t i = 0; i < nv; ++i) {
      p.metrics.validation.push_back(ValidationRecord{it[i], static_cast<int>(round[i]), static_cast<int>(particles[i]),
                                                      static_cast<int>(succ[i]), static_cast<int>(trials[i]),
                                                      passed[i] != 0});
    }
  }

  if (g.Has("progress")) {  // files before the progress history lack it
    const h5::Node pg = g.OpenGroup("progress");
    const std::vector<std::int64_t> it = pg.ReadInts("iteration");
    const std::size_t nr = it.size();
    const Rows elapsed = ReadVector(pg, "elapsed_s", nr), frac = ReadVector(pg, "goal_fraction", nr);
    const Rows dist = ReadVector(pg, "mean_goal_distance_m", nr);
    const std::vector<std::int64_t> node = pg.ReadInts("node"), entered = pg.ReadInts("entered_count"),
                                    near = pg.ReadInts("near_count");
    if (node.size() != nr || entered.size() != nr || near.size() != nr) pg.Fail("progress datasets differ in length");
    for (std::size_t i = 0; i < nr; ++i) {
      p.metrics.progress.push_back(ProgressRecord{it[i], elapsed[i], node[i], static_cast<int>(entered[i]),
                                                  static_cast<int>(near[i]), frac[i], dist[i]});
    }
  }

  const h5::Node c = g.OpenGroup("controls");
  std::vector<hsize_t> dims;
  const Rows dur = c.ReadDoubles("duration_s", &dims);
  const std::size_t nc = dur.size();
  const Rows pos = ReadMatrix(c, "target_position_m", nc, 3), rot = ReadMatrix(c, "target_rotation_vector_rad", nc, 3);
  const Rows q = ReadMatrix(c, "q_target_rad", nc, kArmDof);
  const std::vector<std::int64_t> biased = c.ReadInts("goal_biased"), settle = c.ReadInts("settle");
  if (biased.size() != nc || settle.size() != nc) c.Fail("control datasets differ in length");
  for (std::size_t i = 0; i < nc; ++i) {
    Control u;
    u.target_position_m = Eigen::Map<const Eigen::Vector3d>(&pos[3 * i]);
    u.target_rotation_vector = Eigen::Map<const Eigen::Vector3d>(&rot[3 * i]);
    u.q_target_rad = Eigen::Map<const Vector7>(&q[kArmDof * i]);
    u.duration_s = dur[i];
    u.goal_biased = biased[i] != 0;
    u.settle = settle[i] != 0;
    p.controls.push_back(u);
  }

  const h5::Node ref = g.OpenGroup("reference");
  p.reference.dt_s = ref.DoubleAttr("dt_s");
  const Rows rq = ref.ReadDoubles("q_rad", &dims);
  if (dims.size() != 2 || dims[1] != static_cast<hsize_t>(kArmDof)) ref.Fail("dataset 'q_rad' must be T x 7");
  const std::size_t nt = dims[0];
  const Rows rqd = ReadMatrix(ref, "qd_rad_per_s", nt, kArmDof), rqdd = ReadMatrix(ref, "qdd_rad_per_s2", nt, kArmDof);
  if (!(p.reference.dt_s > 0 && p.reference.dt_s < 1)) ref.Fail("attribute 'dt_s' must be in (0, 1) s");
  RequireFinite(ref, "q_rad", rq, kArmDof);
  RequireFinite(ref, "qd_rad_per_s", rqd, kArmDof);
  RequireFinite(ref, "qdd_rad_per_s2", rqdd, kArmDof);
  p.reference.points.resize(nt);
  for (std::size_t t = 0; t < nt; ++t) {
    p.reference.points[t].q = Eigen::Map<const Vector7>(&rq[kArmDof * t]);
    p.reference.points[t].qd = Eigen::Map<const Vector7>(&rqd[kArmDof * t]);
    p.reference.points[t].qdd = Eigen::Map<const Vector7>(&rqdd[kArmDof * t]);
  }

  const h5::Node parts = g.OpenGroup("particles");
  const Rows ox = parts.ReadDoubles("offset_x_m");
  const std::size_t np = ox.size();
  const Rows oy = ReadVector(parts, "offset_y_m", np), mu = ReadVector(parts, "friction", np);
  const Rows k = ReadVector(parts, "stiffness_Nm_per_rad", np), d = ReadVector(parts, "damping_Nms_per_rad", np);
  for (const auto& [column, v] : {std::pair<const char*, const Rows*>{"offset_x_m", &ox}, {"offset_y_m", &oy},
                                {"friction", &mu}, {"stiffness_Nm_per_rad", &k}, {"damping_Nms_per_rad", &d}}) {
    RequireFinite(parts, column, *v, 1);
  }
  for (std::size_t i = 0; i < np; ++i) p.particles.push_back(ModelParams{ox[i], oy[i], mu[i], k[i], d[i]});
  p.final_goal_distance_m = parts.ReadDoubles("final_goal_distance_m");
  return p;
}

}  // namespace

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
  const Provenance& p = h.provenance;
  return {{"scenario", p.scenario},
          {"scenario_ini", p.scenario_ini},
          {kModelFingerprintAttr, p.model.fingerprint},
          {"rcap_version", p.rcap_version},
          {"mujoco_version", p.mujoco_version},
          {"method", h.method},
          {"particles", std::to_string(h.particles)},
          {"seed", std::to_string(h.seed)},
          {"time_budget_s", Exact(h.time_budget_s)},
          {"max_iterations", std::to_string(h.max_iterations)},
          {"draw_scale", h.draw_scale},
          {"design", h.design},
          {"validation_particles", std::to_string(h.validation_particles)},
          {"validation_scale", h.validation_scale},
          {"validation_rounds", std::to_string(h.validation_rounds)},
          {"estimate_particles", std::to_string(h.estimate_particles)},
          {"shorten_checks", std::to_string(h.shorten_checks)},
          {"config", h.config_text},
          {"trajectories_total", std::to_string(h.trajectories_total)},
          {"shard_count", std::to_string(h.shard.count)}};
}

PlanWriter::PlanWriter(const std::string& path, const PlanFileHeader& h, bool resume) : output_(path) {
  if (h.trajectories_total < 0) throw std::logic_error("PlanWriter: trajectories_total must be set");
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
