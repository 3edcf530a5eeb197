#include "ompl_bridge/est_bridge.h"

#include <chrono>
#include <cstring>
#include <stdexcept>

#include <ompl/base/Goal.h>
#include <ompl/base/ProjectionEvaluator.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/ValidStateSampler.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/control/ControlSampler.h>
#include <ompl/control/DirectedControlSampler.h>
#include <ompl/control/PathControl.h>
#include <ompl/control/PlannerData.h>
#include <ompl/control/StatePropagator.h>
#include <ompl/control/planners/est/EST.h>
#include <ompl/control/spaces/RealVectorControlSpace.h>

#include "planner/base/benchmark_log.h"
#include "planner/sim/assess.h"

namespace rcap::ompl_bridge {

namespace ob = ompl::base;
namespace oc = ompl::control;

namespace {

constexpr std::size_t kDamping = 49;
// Offsets after the MuJoCo fields.
enum Slot : std::size_t {
  kDampingAt = 0,
  kRedesign = kDamping,
  kReference,                // 7
  kTip = kReference + 7,     // 3
  kGoalDistance = kTip + 3,
  kTorque,
  kPenetration,
  kContactForce,
  kInstability,
  kIkFailure,
  kDepth,
  kTime,
  kHolding,  // goal-held execution: the controller's hold flag and position (ImpedanceState)
  kHoldQ,    // 7
  kHeldSteps = kHoldQ + 7,
  kEnded,
  kSlots
};

double* Values(ob::State* s) { return s->as<ob::RealVectorStateSpace::StateType>()->values; }
const double* Values(const ob::State* s) { return s->as<ob::RealVectorStateSpace::StateType>()->values; }
double* Values(oc::Control* c) { return c->as<oc::RealVectorControlSpace::ControlType>()->values; }
const double* Values(const oc::Control* c) { return c->as<oc::RealVectorControlSpace::ControlType>()->values; }

// sampleControl: rcap's move primitives from the state's node, with rcap's random stream.
class RcapControlSampler final : public oc::ControlSampler {
 public:
  RcapControlSampler(const oc::ControlSpace* space, std::shared_ptr<const Codec> codec,
                     std::shared_ptr<CartesianControlSampler> sampler, std::shared_ptr<RandomStream> rng)
      : oc::ControlSampler(space), codec_(std::move(codec)), sampler_(std::move(sampler)), rng_(std::move(rng)) {}
  // Without a state there is no node to move from: a control without a solution.
  void sample(oc::Control* control) override { codec_->EncodeControl(Control{}, true, control); }
  void sample(oc::Control* control, const ob::State* state) override {
    Control u;
    const bool ok = sampler_->Sample(codec_->Node(state), *rng_, &u);
    codec_->EncodeControl(ok ? u : Control{}, !ok, control);
  }

 private:
  std::shared_ptr<const Codec> codec_;
  std::shared_ptr<CartesianControlSampler> sampler_;
  std::shared_ptr<RandomStream> rng_;
};

// integrate: rcap's propagator, the control's own segment (OMPL's duration is one step, ignored).
class RcapStatePropagator final : public oc::StatePropagator {
 public:
  RcapStatePropagator(oc::SpaceInformation* si, std::shared_ptr<const Codec> codec,
                      std::shared_ptr<ParticleStatePropagator> propagator, std::shared_ptr<Counters> counters)
      : oc::StatePropagator(si), codec_(std::move(codec)), propagator_(std::move(propagator)), counters_(std::move(counters)) {}
  void propagate(const ob::State* state, const oc::Control* control, double /*duration*/, ob::State* result) const override {
    bool no_solution = false;
    const Control u = codec_->DecodeControl(control, &no_solution);
    const BeliefNode from = codec_->Node(state);  // a copy: state and result may alias
    if (no_solution) {
      codec_->Encode(from.particles[0].state, from.q_reference_rad, nullptr, true, from.depth, from.time_s, result);
      return;
    }
    Propagation p = propagator_->Propagate(from, u);
    counters_->particle_steps += p.results[0].steps;
    codec_->Encode(p.results[0].end_state, u.q_target_rad, &p.results[0], false, from.depth + 1,
                   from.time_s + p.reference.duration_s(), result);
  }

 private:
  std::shared_ptr<const Codec> codec_;
  std::shared_ptr<ParticleStatePropagator> propagator_;
  std::shared_ptr<Counters> counters_;
};

// isValid: rcap's validity checker on the propagation the state records.
class RcapValidityChecker final : public ob::StateValidityChecker {
 public:
  RcapValidityChecker(ob::SpaceInformation* si, std::shared_ptr<const Codec> codec, std::shared_ptr<const ValidityChecker> validity)
      : ob::StateValidityChecker(si), codec_(std::move(codec)), validity_(std::move(validity)) {}
  bool isValid(const ob::State* state) const override { return Reason(state) == Rejection::kNone; }
  Rejection Reason(const ob::State* state) const {
    if (codec_->IkFailure(state)) return Rejection::kIkFailure;
    return validity_->Check({codec_->Result(state)});
  }

 private:
  std::shared_ptr<const Codec> codec_;
  std::shared_ptr<const ValidityChecker> validity_;
};

// The goal: rcap's (more than gamma of the one particle, i.e. the particle, has dist(q) < d*).
class RcapGoal final : public ob::Goal {
 public:
  RcapGoal(const ob::SpaceInformationPtr& si, std::shared_ptr<const Codec> codec, std::shared_ptr<const rcap::Goal> goal)
      : ob::Goal(si), codec_(std::move(codec)), goal_(std::move(goal)) {}
  bool isSatisfied(const ob::State* state) const override { return isSatisfied(state, nullptr); }
  bool isSatisfied(const ob::State* state, double* distance) const override {
    const PropagationResult r = codec_->Result(state);
    if (distance) *distance = r.goal_distance_m;
    return goal_->Satisfied(goal_->Fraction({r}));
  }

 private:
  std::shared_ptr<const Codec> codec_;
  std::shared_ptr<const rcap::Goal> goal_;
};

// EST samples a target state near the selected one; rcap's controls steer to no target, so the
// target is the selected state itself (no draws, no wasted validity checks).
class SelectedStateSampler final : public ob::ValidStateSampler {
 public:
  explicit SelectedStateSampler(const ob::SpaceInformation* si) : ob::ValidStateSampler(si) { name_ = "selected"; }
  bool sample(ob::State*) override { return false; }
  bool sampleNear(ob::State* state, const ob::State* near, double) override {
    si_->copyState(state, near);
    return true;
  }
};

// sampleTo: one rcap control from the source, propagated for its segment, checked; counts the
// iteration and the rejection's reason.
class RcapDirectedControlSampler final : public oc::DirectedControlSampler {
 public:
  RcapDirectedControlSampler(const oc::SpaceInformation* si, std::shared_ptr<const RcapValidityChecker> validity,
                             std::shared_ptr<Counters> counters)
      : oc::DirectedControlSampler(si), sampler_(si->allocControlSampler()), validity_(std::move(validity)),
        counters_(std::move(counters)) {}
  unsigned int sampleTo(oc::Control* control, const ob::State* source, ob::State* dest) override {
    ++counters_->iterations;
    sampler_->sample(control, source);
    si_->propagate(source, control, 1, dest);
    if (si_->isValid(dest)) return 1;
    ++counters_->rejected[static_cast<int>(validity_->Reason(dest))];
    return 0;
  }
  unsigned int sampleTo(oc::Control* control, const oc::Control*, const ob::State* source, ob::State* dest) override {
    return sampleTo(control, source, dest);
  }

 private:
  oc::ControlSamplerPtr sampler_;
  std::shared_ptr<const RcapValidityChecker> validity_;
  std::shared_ptr<Counters> counters_;
};

// rcap's grid: the part tip's position, cells of selection.grid_cell_m (OMPL's grid floors
// projection / cell size per axis, as GridNodeSelector does).
class TipGridProjection final : public ob::ProjectionEvaluator {
 public:
  TipGridProjection(const ob::StateSpacePtr& space, std::shared_ptr<const Codec> codec, double cell_m)
      : ob::ProjectionEvaluator(space), codec_(std::move(codec)) {
    setCellSizes(std::vector<double>(3, cell_m));
  }
  unsigned int getDimension() const override { return 3; }
  void project(const ob::State* state, Eigen::Ref<Eigen::VectorXd> projection) const override {
    projection = codec_->Tip(state);
  }

 private:
  std::shared_ptr<const Codec> codec_;
};

// ompl::control::EST with its own random generator seeded (OMPL's global seed is per process).
class SeededEst final : public oc::EST {
 public:
  SeededEst(const oc::SpaceInformationPtr& si, std::uint32_t seed) : oc::EST(si) { rng_.setLocalSeed(seed); }
};

}  // namespace

Codec::Codec(const Scenario& s) : scenario_(s), nominal_(s.NominalParams()), mj_size_(SimState::Size(s.model())) {
  state_dim_ = mj_size_ + kSlots;
}

BeliefNode Codec::Node(const ob::State* state) const {
  const double* v = Values(state);
  const double* x = v + mj_size_;
  BeliefNode node;
  Particle p;
  p.state.mj.assign(v, v + mj_size_);
  std::memcpy(p.state.controller.damping_Nms_per_rad.data(), x + kDampingAt, sizeof(double) * kDamping);
  p.state.controller.steps_until_design = static_cast<int>(x[kRedesign]);
  p.state.controller.holding = x[kHolding] != 0.0;
  for (int i = 0; i < 7; ++i) p.state.controller.hold_q_rad[i] = x[kHoldQ + i];
  p.state.controller.held_steps = static_cast<int>(x[kHeldSteps]);
  p.state.controller.ended = x[kEnded] != 0.0;
  p.params = nominal_;
  node.particles.push_back(std::move(p));
  for (int i = 0; i < 7; ++i) node.q_reference_rad[i] = x[kReference + i];
  node.depth = static_cast<int>(x[kDepth]);
  node.time_s = x[kTime];
  const PropagationResult r = Result(state);
  SummarizeParticles({r.tip_position_m}, {r.goal_distance_m}, &node);
  node.in_goal = {static_cast<std::uint8_t>(InGoal(r, scenario_.config().goal))};
  node.goal_fraction = node.in_goal[0];
  return node;
}

void Codec::Encode(const SimState& end, const Vector7& q_reference_rad, const PropagationResult* r, bool ik_failure,
                   int depth, double time_s, ob::State* state) const {
  if (end.mj.size() != mj_size_) throw std::invalid_argument("ompl_bridge::Codec: snapshot does not match the model");
  double* v = Values(state);
  std::memcpy(v, end.mj.data(), sizeof(double) * mj_size_);
  double* x = v + mj_size_;
  std::memcpy(x + kDampingAt, end.controller.damping_Nms_per_rad.data(), sizeof(double) * kDamping);
  x[kRedesign] = end.controller.steps_until_design;
  x[kHolding] = end.controller.holding ? 1.0 : 0.0;
  for (int i = 0; i < 7; ++i) x[kHoldQ + i] = end.controller.hold_q_rad[i];
  x[kHeldSteps] = end.controller.held_steps;
  x[kEnded] = end.controller.ended ? 1.0 : 0.0;
  for (int i = 0; i < 7; ++i) x[kReference + i] = q_reference_rad[i];
  const PropagationResult none;
  const PropagationResult& p = r ? *r : none;
  for (int i = 0; i < 3; ++i) x[kTip + i] = p.tip_position_m[i];
  x[kGoalDistance] = p.goal_distance_m;
  x[kTorque] = p.peak_torque_ratio;
  x[kPenetration] = p.max_penetration_m;
  x[kContactForce] = p.peak_contact_force_N;
  x[kInstability] = static_cast<double>(p.instability);
  x[kIkFailure] = ik_failure ? 1.0 : 0.0;
  x[kDepth] = depth;
  x[kTime] = time_s;
}

PropagationResult Codec::Result(const ob::State* state) const {
  const double* v = Values(state);
  const double* x = v + mj_size_;
  PropagationResult r;
  r.end_state.mj.assign(v, v + mj_size_);
  std::memcpy(r.end_state.controller.damping_Nms_per_rad.data(), x + kDampingAt, sizeof(double) * kDamping);
  r.end_state.controller.steps_until_design = static_cast<int>(x[kRedesign]);
  r.end_state.controller.holding = x[kHolding] != 0.0;
  for (int i = 0; i < 7; ++i) r.end_state.controller.hold_q_rad[i] = x[kHoldQ + i];
  r.end_state.controller.held_steps = static_cast<int>(x[kHeldSteps]);
  r.end_state.controller.ended = x[kEnded] != 0.0;
  for (int i = 0; i < 3; ++i) r.tip_position_m[i] = x[kTip + i];
  r.goal_distance_m = x[kGoalDistance];
  r.peak_torque_ratio = x[kTorque];
  r.max_penetration_m = x[kPenetration];
  r.peak_contact_force_N = x[kContactForce];
  r.instability = static_cast<std::uint32_t>(x[kInstability]);
  return r;
}

bool Codec::IkFailure(const ob::State* state) const { return Values(state)[mj_size_ + kIkFailure] != 0.0; }

Eigen::Vector3d Codec::Tip(const ob::State* state) const {
  const double* x = Values(state) + mj_size_;
  return Eigen::Vector3d(x[kTip], x[kTip + 1], x[kTip + 2]);
}

Control Codec::DecodeControl(const oc::Control* c, bool* no_solution) const {
  const double* v = Values(c);
  Control u;
  for (int i = 0; i < 3; ++i) u.target_position_m[i] = v[i];
  for (int i = 0; i < 3; ++i) u.target_rotation_vector[i] = v[3 + i];
  for (int i = 0; i < 7; ++i) u.q_target_rad[i] = v[6 + i];
  u.duration_s = v[13];
  u.goal_biased = v[14] != 0.0;
  if (no_solution) *no_solution = v[15] != 0.0;
  return u;
}

void Codec::EncodeControl(const Control& u, bool no_solution, oc::Control* c) const {
  double* v = Values(c);
  for (int i = 0; i < 3; ++i) v[i] = u.target_position_m[i];
  for (int i = 0; i < 3; ++i) v[3 + i] = u.target_rotation_vector[i];
  for (int i = 0; i < 7; ++i) v[6 + i] = u.q_target_rad[i];
  v[13] = u.duration_s;
  v[14] = u.goal_biased ? 1.0 : 0.0;
  v[15] = no_solution ? 1.0 : 0.0;
}

Problem MakeProblem(const Scenario& s, std::uint64_t seed, std::uint64_t k, int threads) {
  Problem pr;
  auto codec = std::make_shared<Codec>(s);
  pr.codec = codec;
  pr.counters = std::make_shared<Counters>();
  const unsigned dim = codec->state_dimension();
  auto space = std::make_shared<ob::RealVectorStateSpace>(dim);
  ob::RealVectorBounds bounds(dim);  // wide: states are rcap's, never sampled from the bounds
  bounds.setLow(-1e9);
  bounds.setHigh(1e9);
  space->setBounds(bounds);
  auto cspace = std::make_shared<oc::RealVectorControlSpace>(space, Codec::kControlDimension);
  ob::RealVectorBounds cbounds(Codec::kControlDimension);
  cbounds.setLow(-1e9);
  cbounds.setHigh(1e9);
  cspace->setBounds(cbounds);
  auto sampler = std::make_shared<CartesianControlSampler>(s);
  auto rng = std::make_shared<RandomStream>(seed, 2 * k + 1);  // rcap-plan's search stream of trajectory k
  cspace->setControlSamplerAllocator([codec, sampler, rng](const oc::ControlSpace* cs) -> oc::ControlSamplerPtr {
    return std::make_shared<RcapControlSampler>(cs, codec, sampler, rng);
  });
  pr.si = std::make_shared<oc::SpaceInformation>(space, cspace);
  pr.si->setStatePropagator(std::make_shared<RcapStatePropagator>(
      pr.si.get(), codec, std::make_shared<ParticleStatePropagator>(s, threads), pr.counters));
  auto validity = std::make_shared<RcapValidityChecker>(pr.si.get(), codec,
                                                        std::make_shared<AssemblyValidityChecker>(s.config().validity));
  pr.si->setStateValidityChecker(validity);
  pr.si->setPropagationStepSize(1.0);  // one OMPL step = one rcap control segment (its own duration)
  pr.si->setMinMaxControlDuration(1, 1);
  pr.si->setValidStateSamplerAllocator(
      [](const ob::SpaceInformation* si) -> ob::ValidStateSamplerPtr { return std::make_shared<SelectedStateSampler>(si); });
  auto counters = pr.counters;
  pr.si->setDirectedControlSamplerAllocator(
      [validity, counters](const oc::SpaceInformation* si) -> oc::DirectedControlSamplerPtr {
        return std::make_shared<RcapDirectedControlSampler>(si, validity, counters);
      });
  pr.si->setup();

  PlanRequest req;
  req.method = Method::kEst;
  req.particles = 1;
  req.seed = seed;
  req = ResolveRequest(s, req);
  pr.root = MakeRootNode(s, MethodParticles(s, req, k));
  PropagationResult at_root;
  at_root.tip_position_m = pr.root.tips_m[0];
  at_root.goal_distance_m = pr.root.goal_distances_m[0];
  ob::ScopedState<> start(space);
  codec->Encode(pr.root.particles[0].state, pr.root.q_reference_rad, &at_root, false, 0, 0.0, start.get());
  pr.pdef = std::make_shared<ob::ProblemDefinition>(pr.si);
  pr.pdef->addStartState(start);
  pr.pdef->setGoal(std::make_shared<RcapGoal>(pr.si, codec, std::make_shared<AssemblyGoal>(s.config().goal)));
  pr.projection = std::make_shared<TipGridProjection>(space, codec, AssemblyPlannerConfig(s).grid_cell_m);
  return pr;
}

Result SolveWithOmplEst(const Scenario& s, const Config& config) {
  Problem pr = MakeProblem(s, config.seed, config.trajectory, config.threads);
  // OMPL's generator from (seed, trajectory), on a stream of its own ("ompl").
  const auto seed32 = static_cast<std::uint32_t>(RandomStream(config.seed, 0x6f6d706cULL << 32 | config.trajectory).Bits());
  auto planner = std::make_shared<SeededEst>(pr.si, seed32 == 0 ? 1 : seed32);
  planner->setProjectionEvaluator(pr.projection);
  planner->setProblemDefinition(pr.pdef);
  planner->setup();
  Result result;
  const Budget budget(config.time_budget_s, config.max_iterations);
  const Counters& counters = *pr.counters;
  const ob::PlannerTerminationCondition ptc([&] { return budget.Exhausted(counters.iterations); });
  const auto t0 = std::chrono::steady_clock::now();
  const ob::PlannerStatus status = planner->solve(ptc);
  result.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  result.solved = status == ob::PlannerStatus::EXACT_SOLUTION;
  result.approximate = status == ob::PlannerStatus::APPROXIMATE_SOLUTION;
  result.counters = counters;
  oc::PlannerData data(pr.si);
  planner->getPlannerData(data);
  result.tree_states = data.numVertices();
  result.tree_motions = data.numEdges();
  if (result.solved || result.approximate) {
    const auto path = pr.pdef->getSolutionPath()->as<oc::PathControl>();
    for (const oc::Control* c : path->getControls()) result.controls.push_back(pr.codec->DecodeControl(c));
    const ob::State* last = path->getStates().back();
    result.final_state = pr.codec->Result(last).end_state;
    result.goal_distance_m = pr.codec->Result(last).goal_distance_m;
    if (result.solved && s.config().goal.settle_time_s > 0 && !result.controls.empty()) {
      // rcap's confirmation: hold the last target for the settle time, valid and in the goal.
      const BeliefNode end = pr.codec->Node(last);
      Control hold = result.controls.back();
      hold.duration_s = s.config().goal.settle_time_s;
      hold.settle = true;
      ParticleStatePropagator propagator(s, config.threads);
      const Propagation p = propagator.Propagate(end, hold);
      result.confirmed = AssemblyValidityChecker(s.config().validity).Check(p.results) == Rejection::kNone &&
                         InGoal(p.results[0], s.config().goal);
    } else {
      result.confirmed = result.solved;
    }
  }
  return result;
}

std::map<std::string, std::string> BenchmarkRun(const Result& r, std::uint64_t trajectory, double memory_mb) {
  auto integer = [](long long v) { return std::to_string(v); };
  std::map<std::string, std::string> run;
  run["time REAL"] = BenchmarkReal(r.time_s);
  run["memory REAL"] = BenchmarkReal(memory_mb);
  const OmplStatus status = r.solved ? OmplStatus::kExactSolution
                                     : (r.approximate ? OmplStatus::kApproximateSolution : OmplStatus::kTimeout);
  run["status ENUM"] = integer(static_cast<int>(status));
  run["solved BOOLEAN"] = r.solved ? "1" : "0";
  run["approximate solution BOOLEAN"] = r.approximate ? "1" : "0";
  run["confirmed BOOLEAN"] = r.confirmed ? "1" : "0";
  run["graph states INTEGER"] = integer(r.tree_states);
  run["graph motions INTEGER"] = integer(r.tree_motions);
  run["iterations INTEGER"] = integer(r.counters.iterations);
  run["trajectory INTEGER"] = integer(static_cast<long long>(trajectory));
  run["particles INTEGER"] = "1";
  run["particle steps INTEGER"] = integer(r.counters.particle_steps);
  for (int k = 1; k < static_cast<int>(Rejection::kCount); ++k) {
    std::string name = RejectionName(static_cast<Rejection>(k));
    for (char& c : name) {
      if (c == '_') c = ' ';
    }
    run["rejected " + name + " INTEGER"] = integer(r.counters.rejected[k]);
  }
  run["solution segments INTEGER"] = r.solved ? integer(static_cast<long long>(r.controls.size())) : "";
  return run;
}

}  // namespace rcap::ompl_bridge
