#include "planner/est/assembly.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/Geometry>

#include "planner/base/hash.h"
#include "planner/base/intervals.h"

namespace rcap {

const char* MethodName(Method m) {
  switch (m) {
    case Method::kEst: return "est";
    case Method::kBest: return "best";
    case Method::kMbest: return "mbest";
  }
  return "?";
}

Method ParseMethod(const std::string& s) {
  if (s == "est") return Method::kEst;
  if (s == "best" || s == "b-est") return Method::kBest;
  if (s == "mbest" || s == "mb-est") return Method::kMbest;
  throw std::invalid_argument("unknown method '" + s + "' (est, best or mbest)");
}

Uncertainty MethodUncertainty(Method m) {
  switch (m) {
    case Method::kEst: return Uncertainty::kNominal;
    case Method::kBest: return Uncertainty::kGraspOffset;
    case Method::kMbest: return Uncertainty::kOffsetAndModel;
  }
  throw std::logic_error("bad method");
}

PlanRequest ResolveRequest(const Scenario& s, PlanRequest req) {
  const ScenarioConfig& c = s.config();
  if (req.method == Method::kEst) req.particles = 1;
  if (!req.particles) req.particles = c.belief.particles;
  if (*req.particles < 1) throw std::invalid_argument("particles must be >= 1");
  if (!req.scale) req.scale = c.belief.scale;
  if (!req.design) req.design = c.belief.design;
  if (!req.validation_scale) req.validation_scale = c.validation.scale.value_or(*req.scale);
  // EST's belief is the one nominal particle: nothing to validate against or add.
  if (req.method == Method::kEst) req.validation_particles = 0;
  if (!req.validation_particles) req.validation_particles = c.validation.particles;
  if (!req.validation_rounds) req.validation_rounds = c.validation.rounds;
  if (*req.validation_particles == 0) req.validation_rounds = 0;
  if (!req.estimate_particles) req.estimate_particles = c.validation.estimate_particles;
  if (!req.shorten_checks) req.shorten_checks = c.shorten.checks;
  if (!req.shorten_guard) req.shorten_guard = c.shorten.guard;
  if (*req.validation_particles < 0 || *req.validation_rounds < 0 || *req.estimate_particles < 0 ||
      *req.shorten_checks < 0 || *req.shorten_guard < 0) {
    throw std::invalid_argument("validation and estimate sizes must be >= 0");
  }
  if (*req.validation_rounds > 255) throw std::invalid_argument("at most 255 validation rounds");
  const SearchBudget budget = ResolveBudget(c.budget, req.time_budget_s, req.max_iterations);
  req.time_budget_s = budget.time_s;
  req.max_iterations = budget.max_iterations;
  return req;
}

SearchBudget ResolveBudget(const BudgetConfig& scenario_budget, std::optional<double> time_s,
                           std::optional<std::int64_t> max_iterations) {
  SearchBudget b;
  b.time_s = time_s.value_or(scenario_budget.time_s);
  b.max_iterations = max_iterations.value_or(scenario_budget.max_iterations);
  if (!(b.time_s >= 0) || b.max_iterations < 0) throw std::invalid_argument("budgets must be >= 0");
  if (b.time_s == 0 && b.max_iterations == 0) {
    throw std::invalid_argument(
        "no search budget: the time budget and the iteration budget are both 0 (--time-budget and "
        "--max-iterations; unset, the scenario's budget.time_s and budget.max_iterations)");
  }
  return b;
}

std::vector<ModelParams> MethodParticles(const Scenario& s, const PlanRequest& req, std::uint64_t k) {
  if (req.method == Method::kEst) return DrawPlanningParams(s, 1, req.seed, Uncertainty::kNominal);
  return DesignPlanningParams(s, req.particles.value_or(s.config().belief.particles), req.seed, MethodUncertainty(req.method),
                              req.scale.value_or(DrawScale::kUniform), 2 * k, req.design.value_or(Design::kRandom));
}

std::uint64_t ValidationStream(std::uint64_t k, int round) {
  return 0x76616c0000000000ULL | (k << 8) | static_cast<std::uint64_t>(round & 0xff);  // "val"
}

std::uint64_t EstimateStream(std::uint64_t k) { return 0x6573740000000000ULL | k; }  // "est"
std::uint64_t ShortenStream(std::uint64_t k) { return 0x7368720000000000ULL | k; }   // "shr"
std::uint64_t GuardStream(std::uint64_t k) { return 0x6772640000000000ULL | k; }     // "grd"

PlanReplayer::PlanReplayer(const Scenario& s, int threads) : scenario_(s), propagator_(s, threads) {}

std::vector<Failure> PlanReplayer::Replay(const Reference& plan, const std::vector<ModelParams>& params,
                                          std::vector<double>* goal_distances_m) {
  const Reference executed = WithHold(plan, scenario_.config().goal.settle_time_s);
  const std::vector<PropagationResult> results = propagator_.Propagate(MakeParticles(scenario_, params), executed);
  std::vector<Failure> out;
  if (goal_distances_m) goal_distances_m->clear();
  for (const PropagationResult& r : results) {
    steps_ += r.steps;
    out.push_back(Assess(r, scenario_.config().validity, scenario_.config().goal));
    if (goal_distances_m) goal_distances_m->push_back(r.goal_distance_m);
  }
  return out;
}

HeldOutValidator::HeldOutValidator(const Scenario& s, const PlanRequest& resolved, std::uint64_t k, int threads)
    : scenario_(s),
      request_(resolved),
      k_(k),
      size_(resolved.validation_particles.value_or(0)),
      replayer_(s, threads) {
  if (size_ < 1) throw std::invalid_argument("a validator needs at least one validation particle");
}

std::vector<ModelParams> HeldOutDraws(const Scenario& s, const PlanRequest& resolved, std::uint64_t stream, int n) {
  const CounterRng rng(resolved.seed, stream);
  const Uncertainty uncertainty = MethodUncertainty(resolved.method);
  const DrawScale scale = resolved.validation_scale.value_or(resolved.scale.value_or(DrawScale::kUniform));
  std::vector<ModelParams> out;
  for (int i = 0; i < n; ++i) out.push_back(PlanningParams(s, uncertainty, scale, rng, i));
  return out;
}

std::vector<ModelParams> HeldOutValidator::Set(int round) const {
  return HeldOutDraws(scenario_, request_, ValidationStream(k_, round), size_);
}

PlanValidator::Result HeldOutValidator::Validate(const Reference& plan, int round, const std::vector<ModelParams>& belief) {
  const std::vector<ModelParams> set = Set(round);
  std::vector<double> distance;
  const std::vector<Failure> verdicts = replayer_.Replay(plan, set, &distance);
  Result r;
  r.trials = size_;
  std::vector<std::size_t> failed;
  for (std::size_t i = 0; i < set.size(); ++i) {
    if (verdicts[i] == Failure::kNone) {
      ++r.successes;
    } else {
      failed.push_back(i);
    }
  }
  // Nearest first: not inserted, by final distance; then validity failures.
  auto rank = [&](std::size_t i) {
    return verdicts[i] == Failure::kNotInserted ? distance[i] : std::numeric_limits<double>::infinity();
  };
  std::stable_sort(failed.begin(), failed.end(), [&](std::size_t a, std::size_t b) { return rank(a) < rank(b); });
  for (std::size_t i : failed) r.counterexamples.push_back(set[i]);
  const CounterexamplePick pick = scenario_.config().validation.pick;
  if (pick != CounterexamplePick::kNearest) {
    const std::vector<ModelParams> nearest = std::move(r.counterexamples);
    const Uncertainty uncertainty = MethodUncertainty(request_.method);
    r.counterexamples.clear();
    for (int i : pick == CounterexamplePick::kNovel ? FarthestFirst(scenario_, uncertainty, belief, nearest)
                                                    : NearestAndNovelAlternating(scenario_, uncertainty, belief, nearest)) {
      r.counterexamples.push_back(nearest[static_cast<std::size_t>(i)]);
    }
  }
  return r;
}

ShortenGuard GuardShortening(const Scenario& s, const std::vector<Control>& searched_controls, const Reference& searched,
                             std::vector<Control>* controls, Reference* reference, const std::vector<ModelParams>& set,
                             int threads, ShortenRecord* record) {
  ShortenGuard g;
  g.trials = static_cast<int>(set.size());
  if (set.empty()) return g;
  PlanReplayer replayer(s, threads);
  for (Failure f : replayer.Replay(searched, set)) g.searched_successes += f == Failure::kNone;
  for (Failure f : replayer.Replay(*reference, set)) g.shortened_successes += f == Failure::kNone;
  if (g.shortened_successes < g.searched_successes) {
    g.reverted = true;
    *controls = searched_controls;
    *reference = searched;
    record->check_successes_after = record->check_successes_before;
  }
  record->guard = g;
  return g;
}

std::vector<ModelParams> GuardSet(const Scenario& s, const PlanRequest& resolved, std::uint64_t k, int n) {
  if (resolved.method == Method::kEst) return {};
  return HeldOutDraws(s, resolved, GuardStream(k), n);
}

RobustnessEstimate EstimateRobustness(const Scenario& s, const Reference& plan, int n, std::uint64_t seed,
                                      std::uint64_t k, int threads) {
  RobustnessEstimate e;
  if (n <= 0) return e;
  const CounterRng rng(seed, EstimateStream(k));
  const VarySpec all = VaryAll(s);
  std::vector<ModelParams> params;
  for (int i = 0; i < n; ++i) params.push_back(EvaluationParams(s, all, rng, i));
  PlanReplayer replayer(s, threads);
  for (Failure f : replayer.Replay(plan, params)) e.successes += f == Failure::kNone;
  e.trials = n;
  const RateInterval w = WilsonInterval(e.successes, e.trials);
  e.lower = w.lower;
  e.upper = w.upper;
  return e;
}

namespace {

// The stream of a call's move pick, apart from every move's (whose ids are name hashes | 1 << 63).
constexpr std::uint64_t kPickStream = 0x7069636b;  // "pick"

// Draw slots of a move, in order: each call to Next() takes the next slot of its own stream.
class MoveDraws {
 public:
  MoveDraws(std::uint64_t key, std::uint64_t stream) : rng_(key, stream) {}
  double Uniform(double lo, double hi) { return rng_.Uniform(0, slot_++, lo, hi); }
  double Uniform01() { return rng_.Uniform01(0, slot_++); }
  std::size_t Index(std::size_t n) {
    return std::min(n - 1, static_cast<std::size_t>(Uniform01() * static_cast<double>(n)));
  }

 private:
  CounterRng rng_;
  std::uint64_t slot_ = 0;
};

}  // namespace

CartesianControlSampler::CartesianControlSampler(const Scenario& s)
    : scenario_(s), ik_(s.model(), s.tip_site()) {
  const Pose goal = SitePoseAt(s.model(), s.goal_site(), s.config().initial_q_rad);
  goal_position_m_ = goal.position_m;
  goal_rotation_ = goal.rotation;
  start_rotation_ = ik_.Forward(s.config().initial_q_rad).rotation;
  const std::vector<MoveConfig>& moves = s.config().sampler.moves;
  if (moves.empty()) throw std::invalid_argument("a control sampler needs at least one move");
  double total = 0.0;
  for (const MoveConfig& m : moves) total += m.weight;
  double sum = 0.0;
  for (const MoveConfig& m : moves) {
    sum += m.weight;
    cumulative_.push_back(sum / total);
    streams_.push_back(Fnv1a64(m.name.data(), m.name.size()) | (1ULL << 63));
  }
}

std::size_t CartesianControlSampler::Pick(std::uint64_t key) const {
  const double u = CounterRng(key, kPickStream).Uniform01(0, 0);
  for (std::size_t i = 0; i < cumulative_.size(); ++i) {
    if (u < cumulative_[i]) return i;
  }
  return cumulative_.size() - 1;
}

MoveProposal CartesianControlSampler::Propose(const BeliefNode& from, std::size_t move, std::uint64_t key) {
  const SamplerConfig& c = scenario_.config().sampler;
  const MoveConfig& m = c.moves.at(move);
  MoveDraws d(key, streams_[move]);
  MoveProposal p;
  const double dmin = std::isnan(m.duration_min_s) ? c.duration_min_s : m.duration_min_s;
  const double dmax = std::isnan(m.duration_max_s) ? c.duration_max_s : m.duration_max_s;
  p.duration_s = d.Uniform(dmin, std::max(dmin, dmax));
  const Eigen::Vector3d here = goal_rotation_.transpose() * (ik_.Forward(from.q_reference_rad).position_m - goal_position_m_);
  auto tilted = [&](double tilt) {  // about the goal frame's x and y axes, as a world rotation vector
    Eigen::Vector3d t = Eigen::Vector3d::Zero();
    for (int i = 0; i < 2; ++i) t[i] = d.Uniform(-tilt, tilt);
    return Eigen::Vector3d(goal_rotation_ * t);
  };
  auto searched = [&](const std::vector<GoalFrameBox>& boxes, double height) {
    Eigen::Vector3d local;
    if (boxes.empty()) {
      for (int i = 0; i < 2; ++i) local[i] = d.Uniform(c.task_box_min_m[i], c.task_box_max_m[i]);
      local[2] = height;
    } else {
      const GoalFrameBox& box = boxes[d.Index(boxes.size())];
      for (int i = 0; i < 3; ++i) local[i] = d.Uniform(box.min_m[i], box.max_m[i]);
    }
    return local;
  };
  switch (m.type) {
    case MoveConfig::Type::kUniform:
      for (int i = 0; i < 3; ++i) p.local_m[i] = d.Uniform(c.task_box_min_m[i], c.task_box_max_m[i]);
      for (int i = 0; i < 3; ++i) p.rotation_vector[i] = d.Uniform(-c.orientation_tolerance_rad, c.orientation_tolerance_rad);
      break;
    case MoveConfig::Type::kPlunge:
      p.local_m = Eigen::Vector3d(0, 0, -m.depth_m);
      p.goal_biased = true;
      break;
    case MoveConfig::Type::kDescend:  // straight down where the reference's tip is, upright
      p.local_m = Eigen::Vector3d(here.x(), here.y(), -m.depth_m);
      p.goal_biased = true;
      break;
    case MoveConfig::Type::kLocal: {
      Eigen::Vector3d step, turn;
      for (int i = 0; i < 3; ++i) step[i] = d.Uniform(-m.step_m[i], m.step_m[i]);
      for (int i = 0; i < 3; ++i) turn[i] = d.Uniform(-m.rotation_rad, m.rotation_rad);
      p.local_m = (here + step).cwiseMax(c.task_box_min_m).cwiseMin(c.task_box_max_m);
      p.rotation_vector = (from.control.target_rotation_vector + turn)
                              .cwiseMax(Eigen::Vector3d::Constant(-c.orientation_tolerance_rad))
                              .cwiseMin(Eigen::Vector3d::Constant(c.orientation_tolerance_rad));
      break;
    }
    case MoveConfig::Type::kSearch:
      p.local_m = searched(m.boxes_m, m.height_m);
      p.rotation_vector = tilted(m.tilt_rad);
      break;
    case MoveConfig::Type::kAlign: {
      // An ordinary search move at the aim height unless the node is an endgame node.
      const Eigen::Vector3d fallback = searched({}, m.height_m);
      const double pick = d.Uniform01();
      Eigen::Vector2d jitter;
      for (int i = 0; i < 2; ++i) jitter[i] = d.Uniform(-m.jitter_m, m.jitter_m);
      p.rotation_vector = tilted(m.tilt_rad);
      if (!AlignedTarget(m, from, here, pick, jitter, &p.local_m)) p.local_m = fallback;
      break;
    }
  }
  // Last, so that the other draws of a move keep their slots whether it presses or not.
  if (m.press_force_max_N > 0.0) p.press_force_N = d.Uniform(m.press_force_min_N, m.press_force_max_N);
  return p;
}

bool CartesianControlSampler::Solve(const BeliefNode& from, const MoveProposal& p, Control* u) {
  const SamplerConfig& c = scenario_.config().sampler;
  u->goal_biased = p.goal_biased;
  u->settle = false;
  u->target_position_m = goal_position_m_ + goal_rotation_ * p.local_m;
  u->target_rotation_vector = p.rotation_vector;
  Pose target;
  target.position_m = u->target_position_m;
  const double angle = p.rotation_vector.norm();
  target.rotation =
      (angle > 0 ? Eigen::AngleAxisd(angle, p.rotation_vector / angle).toRotationMatrix() : Eigen::Matrix3d::Identity()) *
      start_rotation_;
  const IkResult ik = ik_.Solve(target, from.q_reference_rad);
  if (!ik.converged) return false;
  u->q_target_rad = ik.q;
  if (p.press_force_N > 0.0) {
    u->q_target_rad = PressTarget(ik_, ik.q, -p.press_force_N * goal_rotation_.col(2),
                                  scenario_.config().controller.stiffness_Nm_per_rad);
  }
  const double distance = (ik_.Forward(from.q_reference_rad).position_m - target.position_m).norm();
  u->duration_s = std::max(p.duration_s, distance / c.max_tip_speed_m_per_s);
  return true;
}

bool CartesianControlSampler::Sample(const BeliefNode& from, RandomStream& rng, Control* u) {
  const std::uint64_t key = rng.Bits();
  return Solve(from, Propose(from, Pick(key), key), u);
}

int GoalSlack(const Goal& goal, int particles) {
  for (int in = 0; in <= particles; ++in) {
    if (goal.Satisfied(static_cast<double>(in) / static_cast<double>(particles))) return particles - in;
  }
  return 0;
}

bool CartesianControlSampler::AlignedTarget(const MoveConfig& m, const BeliefNode& from, const Eigen::Vector3d& here,
                                            double pick, const Eigen::Vector2d& jitter_m, Eigen::Vector3d* local) const {
  const SamplerConfig& c = scenario_.config().sampler;
  const double threshold = scenario_.config().goal.threshold_m;
  std::vector<int> out;  // the particles not in the goal
  for (std::size_t i = 0; i < from.goal_distances_m.size(); ++i) {
    if (!(from.goal_distances_m[i] < threshold)) out.push_back(static_cast<int>(i));
  }
  // A goal node may leave `slack` particles out (the goal's own test, AssemblyGoal::Satisfied): the
  // move aims where the node is at most max_outside particles short of the goal, whatever N.
  const int slack = GoalSlack(AssemblyGoal(scenario_.config().goal), static_cast<int>(from.goal_distances_m.size()));
  if (out.empty() || static_cast<int>(out.size()) > m.max_outside + slack ||
      from.tips_m.size() != from.goal_distances_m.size()) {
    return false;
  }
  const int k = out[std::min(out.size() - 1, static_cast<std::size_t>(pick * static_cast<double>(out.size())))];
  const Eigen::Vector3d tip = goal_rotation_.transpose() * (from.tips_m[k] - goal_position_m_);
  for (int i = 0; i < 2; ++i) {
    (*local)[i] = std::clamp(here[i] - tip[i] + jitter_m[i], c.task_box_min_m[i], c.task_box_max_m[i]);
  }
  (*local)[2] = m.height_m;
  return true;
}

ParticleStatePropagator::ParticleStatePropagator(const Scenario& s, int threads)
    : propagator_(s, threads), limits_(s.config().joint_limits), dt_s_(s.model().opt.timestep) {}

Reference ParticleStatePropagator::MakeReference(const BeliefNode& from, const Control& u) const {
  return MakeSegment(from.q_reference_rad, u.q_target_rad, u.duration_s, limits_, dt_s_);
}

Propagation ParticleStatePropagator::Propagate(const BeliefNode& from, const Control& u) {
  Propagation p;
  p.reference = MakeReference(from, u);
  p.results = propagator_.Propagate(from.particles, p.reference);
  return p;
}

std::vector<PropagationResult> ParticleStatePropagator::Simulate(const std::vector<Particle>& particles,
                                                                const Reference& reference) {
  return propagator_.Propagate(particles, reference);
}

Rejection AssemblyValidityChecker::Check(const std::vector<PropagationResult>& results) const {
  switch (CheckValidity(results, config_)) {
    case Failure::kInstability: return Rejection::kInstability;
    case Failure::kTorqueLimit: return Rejection::kTorque;
    case Failure::kPenetration: return Rejection::kPenetration;
    case Failure::kContactForce: return Rejection::kContactForce;
    default: return Rejection::kNone;
  }
}

PlannerConfig AssemblyPlannerConfig(const Scenario& s) {
  const SelectionConfig& sm = s.config().selection;
  PlannerConfig config;
  config.grid_cell_m = sm.grid_cell_m;
  config.settle_time_s = s.config().goal.settle_time_s;
  config.progress_bias = sm.progress_bias;
  config.progress_pool = sm.progress_pool;
  config.keep_goal = s.config().validity.keep_goal;
  config.validation_bar = s.config().validation.bar;
  config.validation_add = s.config().validation.add;
  config.validation_rounds = s.config().validation.rounds;
  config.restart_after = s.config().validation.restart_after;
  config.max_plan_duration_s = s.config().validity.max_plan_duration_s;
  return config;
}

AssemblyProgressConfig MakeAssemblyProgressConfig(const Scenario& s) {
  const SelectionConfig& sm = s.config().selection;
  AssemblyProgressConfig config;
  config.near_distance_m = sm.progress_distance_m;
  if (!std::isnan(sm.progress_entry_height_m)) {  // the goal frame's xy plane at the entry height
    const Pose goal = SitePoseAt(s.model(), s.goal_site(), s.config().initial_q_rad);
    config.entry = true;
    config.entry_normal = goal.rotation.col(2);
    config.entry_point_m = goal.position_m + sm.progress_entry_height_m * goal.rotation.col(2);
  }
  return config;
}

std::unique_ptr<ExpansiveTreePlanner> MakeAssemblyPlanner(const Scenario& s, int threads,
                                                          std::unique_ptr<PlanValidator> validator,
                                                          int validation_rounds) {
  PlannerConfig config = AssemblyPlannerConfig(s);
  config.validation_rounds = validation_rounds;
  return std::make_unique<ExpansiveTreePlanner>(
      std::make_unique<CartesianControlSampler>(s), std::make_unique<ParticleStatePropagator>(s, threads),
      std::make_unique<AssemblyValidityChecker>(s.config().validity), std::make_unique<AssemblyGoal>(s.config().goal),
      std::make_unique<AssemblyProgressEvaluator>(MakeAssemblyProgressConfig(s)), config, std::move(validator));
}

namespace {

// Calls f(d) with each particle's state and parameters loaded and mj_forward run.
template <typename F>
void ForEachParticleForward(const Scenario& s, const std::vector<Particle>& particles, F&& f) {
  UniqueMjModel m = CopyModel(s.model());
  UniqueMjData d = MakeData(*m);
  for (const Particle& p : particles) {
    s.ApplyParams(p.params, m.get());
    ImpedanceState c;
    p.state.Restore(*m, d.get(), &c);
    mj_forward(m.get(), d.get());
    f(*d);
  }
}

}  // namespace

BeliefNode MakeRootNode(const Scenario& s, const std::vector<ModelParams>& params) {
  BeliefNode root;
  root.particles = MakeParticles(s, params);
  root.q_reference_rad = s.config().initial_q_rad;
  std::vector<Eigen::Vector3d> tips;
  std::vector<double> distances;
  ForEachParticleForward(s, root.particles, [&](const mjData& d) {
    tips.emplace_back(Eigen::Map<const Eigen::Vector3d>(d.site_xpos + 3 * s.tip_site()));
    distances.push_back(s.GoalDistance(d));
  });
  SummarizeParticles(tips, distances, &root);
  std::vector<std::uint8_t> in_goal;
  for (double d : distances) in_goal.push_back(d < s.config().goal.threshold_m);
  SetGoalMembership(std::move(in_goal), &root);
  return root;
}

bool StartIsValid(const Scenario& s, const BeliefNode& root) {
  bool valid = true;
  ForEachParticleForward(s, root.particles, [&](const mjData& d) {
    for (int i = 0; i < d.ncon; ++i) valid = valid && -d.contact[i].dist <= s.config().validity.penetration_max_m;
  });
  return valid;
}

PlannedTrajectory PlanTrajectory(const Scenario& s, const PlanRequest& request, std::uint64_t k,
                                 const ProgressCallback& progress) {
  const PlanRequest req = ResolveRequest(s, request);
  PlannedTrajectory t;
  t.index = k;
  t.particles = MethodParticles(s, req, k);
  const BeliefNode root = MakeRootNode(s, t.particles);
  if (!StartIsValid(s, root)) {
    t.result.status = PlannerStatus::kInvalidStart;
    return t;
  }
  const Budget budget(*req.time_budget_s, *req.max_iterations);
  std::unique_ptr<PlanValidator> validator;
  if (*req.validation_particles > 0) validator = std::make_unique<HeldOutValidator>(s, req, k, req.threads);
  auto planner = MakeAssemblyPlanner(s, req.threads, std::move(validator), *req.validation_rounds);
  t.result = planner->Solve(root, RandomStream(req.seed, 2 * k + 1),
                            [&](std::int64_t iterations) { return budget.Exhausted(iterations); }, progress);
  t.particles.clear();
  const std::vector<Particle>& belief = planner->tree().front().particles;
  const std::size_t planned = t.result.plan_particles > 0 ? static_cast<std::size_t>(t.result.plan_particles) : belief.size();
  for (std::size_t i = 0; i < std::min(planned, belief.size()); ++i) t.particles.push_back(belief[i].params);
  if (t.result.status == PlannerStatus::kExactSolution && *req.shorten_checks > 0) {
    const std::vector<ModelParams> check_set = req.method == Method::kEst
                                                   ? std::vector<ModelParams>{}
                                                   : HeldOutDraws(s, req, ShortenStream(k), s.config().shorten.particles);
    const auto shorten_t0 = std::chrono::steady_clock::now();
    SearchProgress sp;
    sp.iterations = t.result.metrics.iterations;
    sp.nodes = t.result.metrics.nodes;
    sp.particles = static_cast<int>(t.particles.size());
    sp.lead_goal_fraction = t.result.metrics.goal_fraction;
    ShortenProgress report;
    if (progress) {
      report = [&](const ShortenStats& so_far, int max_checks) {
        sp.shorten_checks = so_far.checks;
        sp.shorten_max_checks = max_checks;
        sp.shorten_accepted = so_far.accepted;
        sp.shorten_elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - shorten_t0).count();
        sp.elapsed_s = t.result.metrics.wall_time_s + sp.shorten_elapsed_s;
        progress(sp);
      };
    }
    const std::vector<Control> searched_controls = t.result.controls;
    const Reference searched_reference = t.result.reference;
    const ShortenStats st =
        ShortenPlan(s, t.particles, check_set, *req.shorten_checks, req.threads, &t.result.controls, report);
    ShortenRecord& rec = t.result.metrics.shorten;
    rec.checks = st.checks;
    rec.accepted = st.accepted;
    rec.duration_before_s = st.duration_before_s;
    rec.check_trials = static_cast<int>(check_set.size());
    rec.check_successes_before = st.check_successes_before;
    rec.check_successes_after = st.check_successes_after;
    t.result.reference = ControlsReference(s, t.result.controls);
    // The guard: a shortened plan that does worse than the searched one on fresh draws is undone.
    const std::vector<ModelParams> guard_set = st.accepted > 0 ? GuardSet(s, req, k, *req.shorten_guard)
                                                               : std::vector<ModelParams>{};
    if (!guard_set.empty()) {
      if (progress) {
        sp.shorten_checks = st.checks;
        sp.guard_trials = static_cast<int>(guard_set.size());
        progress(sp);
      }
      GuardShortening(s, searched_controls, searched_reference, &t.result.controls, &t.result.reference, guard_set,
                      req.threads, &rec);
    }
    // The belief at the plan's end (the plan's record of each particle).
    ParticlePropagator propagator(s, req.threads);
    t.result.final_results = propagator.Propagate(MakeParticles(s, t.particles), t.result.reference);
  }
  if (t.result.status == PlannerStatus::kExactSolution && *req.estimate_particles > 0) {
    t.estimate = EstimateRobustness(s, t.result.reference, *req.estimate_particles, req.seed, k, req.threads);
  }
  return t;
}

StoredPlan ToStoredPlan(const PlannedTrajectory& t) {
  StoredPlan p;
  p.index = t.index;
  p.status = t.result.status;
  p.metrics = t.result.metrics;
  p.controls = t.result.controls;
  p.reference = t.result.reference;
  p.particles = t.particles;
  for (const PropagationResult& r : t.result.final_results) p.final_goal_distance_m.push_back(r.goal_distance_m);
  p.estimate = t.estimate;
  return p;
}

}  // namespace rcap
