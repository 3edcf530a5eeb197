#include "planner/sim/particles.h"

#include "planner/sim/parallel.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include <omp.h>

namespace rcap {
namespace {

// The fields of a snapshot, in order, with their sizes.
template <typename F>
void ForEachField(const mjModel& m, F&& f) {
  f(1, [](mjData* d) { return &d->time; });
  f(m.nq, [](mjData* d) { return d->qpos; });
  f(m.nv, [](mjData* d) { return d->qvel; });
  f(m.na, [](mjData* d) { return d->act; });
  f(m.nv, [](mjData* d) { return d->qacc_warmstart; });
  f(m.nu, [](mjData* d) { return d->ctrl; });
  f(m.nv, [](mjData* d) { return d->qfrc_applied; });
  f(6 * m.nbody, [](mjData* d) { return d->xfrc_applied; });
  f(3 * m.nmocap, [](mjData* d) { return d->mocap_pos; });
  f(4 * m.nmocap, [](mjData* d) { return d->mocap_quat; });
}

std::uint32_t CheckWarnings(const mjData& d) {
  std::uint32_t flags = kStable;
  if (d.warning[mjWARN_BADQPOS].number || d.warning[mjWARN_BADQVEL].number) flags |= kNonFinite;
  if (d.warning[mjWARN_BADQACC].number) flags |= kBadAcceleration;
  if (d.warning[mjWARN_CONTACTFULL].number) flags |= kContactFull;
  if (d.warning[mjWARN_CNSTRFULL].number) flags |= kConstraintFull;
  return flags;
}

}  // namespace

std::size_t SimState::Size(const mjModel& m) {
  std::size_t n = 0;
  ForEachField(m, [&](int size, auto) { n += size; });
  return n;
}

void SimState::Capture(const mjModel& m, const mjData& d, const ImpedanceState& c) {
  mj.resize(Size(m));
  double* out = mj.data();
  mjData* md = const_cast<mjData*>(&d);  // read only
  ForEachField(m, [&](int size, auto field) {
    std::memcpy(out, field(md), sizeof(double) * size);
    out += size;
  });
  controller = c;
}

void SimState::Restore(const mjModel& m, mjData* d, ImpedanceState* c) const {
  if (mj.size() != Size(m)) throw std::invalid_argument("SimState::Restore: snapshot does not match the model");
  const double* in = mj.data();
  ForEachField(m, [&](int size, auto field) {
    std::memcpy(field(d), in, sizeof(double) * size);
    in += size;
  });
  *c = controller;
}

bool BitwiseEqual(const SimState& a, const SimState& b) {
  return a.mj.size() == b.mj.size() &&
         std::memcmp(a.mj.data(), b.mj.data(), sizeof(double) * a.mj.size()) == 0 &&
         std::memcmp(a.controller.damping_Nms_per_rad.data(), b.controller.damping_Nms_per_rad.data(),
                     sizeof(double) * kArmDof * kArmDof) == 0 &&
         a.controller.steps_until_design == b.controller.steps_until_design &&
         a.controller.holding == b.controller.holding && a.controller.held_steps == b.controller.held_steps &&
         a.controller.ended == b.controller.ended &&
         std::memcmp(a.controller.hold_q_rad.data(), b.controller.hold_q_rad.data(), sizeof(double) * kArmDof) == 0;
}

SimState InitialState(const Scenario& scenario) {
  const mjModel& m = scenario.model();
  UniqueMjData d = MakeData(m);
  mj_resetData(&m, d.get());
  const Vector7& q0 = scenario.config().initial_q_rad;
  std::copy(q0.data(), q0.data() + kArmDof, d->qpos);
  SimState s;
  s.Capture(m, *d, ImpedanceState{});
  return s;
}

ParticleSimulator::ParticleSimulator(const Scenario& scenario)
    : scenario_(scenario), model_(CopyModel(scenario.model())), data_(MakeData(*model_)) {}

PropagationResult ParticleSimulator::Simulate(const Particle& particle, const Reference& ref) {
  return Simulate(particle, ref, StepObserver());
}

PropagationResult ParticleSimulator::Simulate(const Particle& particle, const Reference& ref,
                                              const StepObserver& observer) {
  const mjModel& m = *model_;
  mjData* d = data_.get();
  if (std::abs(ref.dt_s - m.opt.timestep) > 1e-12) {
    throw std::invalid_argument("reference dt differs from the model timestep");
  }
  scenario_.ApplyParams(particle.params, model_.get());
  ImpedanceState ctrl;
  particle.state.Restore(m, d, &ctrl);
  std::memset(d->warning, 0, sizeof(d->warning));

  const ImpedanceController& controller = scenario_.controller();
  const double threshold = scenario_.config().goal.threshold_m;
  const bool hold = scenario_.config().goal.hold;
  ReferencePoint held;  // the setpoint of a holding particle: hold_q_rad at rest
  held.q = ctrl.hold_q_rad;
  // Held this many steps and in the goal, a particle's execution ends (goal.end_when_held).
  const GoalConfig& goal = scenario_.config().goal;
  const int end_steps =
      EndsAtInsertion(goal) ? std::max(1, static_cast<int>(std::ceil(goal.settle_time_s / m.opt.timestep - 1e-9))) : 0;
  PropagationResult r;
  const int total = static_cast<int>(ref.points.size());
  const double start_s = d->time;
  // The execution is over (goal.end_when_held): the remaining steps only advance the clock.
  auto end_execution = [&] {
    for (int k = r.steps; k < total; ++k) d->time += m.opt.timestep;
    r.ended_steps = total - r.steps;
  };
  const bool ended_before = end_steps > 0 && ctrl.ended;
  if (ended_before) end_execution();
  for (const ReferencePoint& point : ref.points) {
    if (ended_before) break;
    const double t = d->time;
    const bool was_holding = ctrl.holding;
    mj_step1(&m, d);
    const double ratio = controller.Apply(m, d, ctrl.holding ? held : point, &ctrl);
    if (!(ratio <= r.peak_torque_ratio)) r.peak_torque_ratio = std::isnan(ratio) ? INFINITY : ratio;
    mj_step2(&m, d);
    ++r.steps;
    if (observer) observer(m, *d, r.steps);

    // Contacts and kinematics below belong to the state at the start of this step.
    for (int i = 0; i < d->ncon; ++i) {
      const mjContact& c = d->contact[i];
      if (c.efc_address < 0) continue;
      r.max_penetration_m = std::max(r.max_penetration_m, -c.dist);
      mjtNum f[6];
      mj_contactForce(&m, d, i, f);
      r.peak_contact_force_N = std::max(r.peak_contact_force_N, f[0]);
    }
    if (std::isnan(r.first_goal_time_s) || (hold && !ctrl.holding)) {
      if (scenario_.GoalDistance(*d) < threshold) {
        if (std::isnan(r.first_goal_time_s)) r.first_goal_time_s = t;
        if (hold && !ctrl.holding) {  // the goal was sensed at the start of this step: hold from the next
          ctrl.holding = true;
          ctrl.hold_q_rad = point.q;
          held.q = point.q;
        }
      }
    }
    r.instability = CheckWarnings(*d);
    if (!std::isfinite(r.peak_torque_ratio)) r.instability |= kNonFinite;
    if (r.instability != kStable) break;
    // Ended: held for the settle time and in the goal (a part still settling back into it is held on),
    // judged on the state after this step, the one the verdict sees (the next step recomputes it).
    if (was_holding && end_steps > 0 && ++ctrl.held_steps >= end_steps) {
      mj_kinematics(&m, d);
      if (scenario_.GoalDistance(*d) < threshold) {
        ctrl.ended = true;
        end_execution();
        break;
      }
    }
  }
  if (r.instability == kStable) {
    mj_kinematics(&m, d);
    r.goal_distance_m = scenario_.GoalDistance(*d);
    r.tip_position_m = Eigen::Map<const Eigen::Vector3d>(d->site_xpos + 3 * scenario_.tip_site());
    if (std::isnan(r.first_goal_time_s) && r.goal_distance_m < threshold) {
      r.first_goal_time_s = ended_before ? start_s : d->time;
    }
  }
  r.end_state.Capture(m, *d, ctrl);
  return r;
}

ParticlePropagator::ParticlePropagator(const Scenario& scenario, int threads) {
  const int n = threads > 0 ? threads : omp_get_max_threads();
  for (int i = 0; i < n; ++i) workers_.push_back(std::make_unique<ParticleSimulator>(scenario));
}

std::vector<PropagationResult> ParticlePropagator::Propagate(const std::vector<Particle>& particles,
                                                             const Reference& ref) {
  std::vector<PropagationResult> results(particles.size());
  const int n = static_cast<int>(particles.size());
  ParallelFor(0, n, std::min(threads(), std::max(1, n)), [&](std::int64_t i, int thread) {
    results[i] = workers_[thread]->Simulate(particles[i], ref);
  });
  return results;
}

}  // namespace rcap
