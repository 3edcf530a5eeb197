#include "planner/est/shorten.h"

#include <algorithm>
#include <memory>
#include <stdexcept>

#include "planner/sim/assess.h"
#include "planner/sim/belief.h"
#include "planner/sim/ik.h"
#include "planner/sim/parallel.h"
#include "planner/sim/particles.h"

namespace rcap {
namespace {

// Replays control sequences for a fixed set of particles, keeping each particle's state and
// validity at every control boundary of the current plan, so a candidate that changes controls
// from index `first` on is simulated from there only.
class Shortener {
 public:
  Shortener(const Scenario& s, const std::vector<ModelParams>& belief, const std::vector<ModelParams>& check_set,
            int threads, ShortenOrder order)
      : s_(s), belief_(static_cast<int>(belief.size())), reorder_(order == ShortenOrder::kByLosses) {
    params_ = belief;
    params_.insert(params_.end(), check_set.begin(), check_set.end());
    const int n = threads > 0 ? threads : omp_get_max_threads();
    for (int i = 0; i < n; ++i) workers_.push_back(std::make_unique<ParticleSimulator>(s));
    order_.resize(params_.size());
    for (std::size_t p = 0; p < order_.size(); ++p) order_[p] = static_cast<int>(p);
    lost_.assign(params_.size(), 0);
  }

  struct Run {
    // Per particle: states at boundaries first+1..L (index b - first - 1), valid through each
    // boundary, and the verdict of the executed plan.
    std::vector<std::vector<SimState>> states;
    std::vector<std::vector<char>> valid;
    std::vector<char> success;
    int belief_failures = 0, check_failures = 0;
    int executed = 0;       ///< particles simulated: the first `executed` of the order
    bool complete = false;  ///< every particle simulated (else it stopped early)
  };

  // Executes `controls` from boundary `first` for every particle (batches of one particle per thread; stops
  // once a set has more failures than allowed). Boundary 0 is b0. The particles go in the order of
  // Reorder(). The order decides only how soon a failing candidate stops, never whether it is kept
  // (that needs every particle run), so the pass keeps the same changes in any order.
  Run Execute(const std::vector<Control>& controls, int first, int allowed_belief, int allowed_check) {
    std::vector<Reference> segments;
    for (std::size_t k = first; k < controls.size(); ++k) segments.push_back(Segment(controls, static_cast<int>(k)));
    // The executed plan ends with the settle hold of the last setpoint (what the evaluator runs).
    const Reference hold =
        MakeHold(controls.back().q_target_rad, s_.config().goal.settle_time_s, s_.model().opt.timestep);
    Run run;
    const int n = static_cast<int>(params_.size());
    run.states.resize(n);
    run.valid.resize(n);
    run.success.assign(n, 0);
    const int batch = static_cast<int>(workers_.size());
    for (int begin = 0; begin < n; begin += batch) {
      const int end = std::min(n, begin + batch);
      ParallelFor(begin, end, static_cast<int>(workers_.size()), [&](std::int64_t at, int thread) {
        const int p = order_[at];
        ParticleSimulator& sim = *workers_[thread];
        Particle particle{first == 0 ? b0_ : states_[p][first - 1], params_[p]};
        bool valid = first == 0 || valid_[p][first - 1];
        for (const Reference& seg : segments) {
          if (valid) {
            const PropagationResult r = sim.Simulate(particle, seg);
            valid = CheckValidity(r, s_.config().validity) == Failure::kNone;
            particle.state = r.end_state;
          }
          run.states[p].push_back(particle.state);
          run.valid[p].push_back(valid);
        }
        if (valid) {
          const PropagationResult r = sim.Simulate(particle, hold);
          run.success[p] = Assess(r, s_.config().validity, s_.config().goal) == Failure::kNone;
        }
      });
      run.executed += end - begin;
      for (int at = begin; at < end; ++at) {
        const int p = order_[at];
        if (run.success[p]) continue;
        (p < belief_ ? run.belief_failures : run.check_failures) += 1;
      }
      if (run.belief_failures > allowed_belief || run.check_failures > allowed_check) return run;
    }
    run.complete = true;
    return run;
  }

  // After a candidate that was not kept: the particles it lost (success under the current plan,
  // failure under the candidate) move up the order.
  void Rejected(const Run& run) {
    for (int at = 0; at < run.executed; ++at) {
      const int p = order_[at];
      if (success_[p] && !run.success[p]) ++lost_[p];
    }
    Reorder();
  }

  // The order that finds a failing candidate out soonest: a candidate is turned down once a set has
  // one failure more than the current plan, so first the particles the current plan fails (they
  // mostly fail again), then those that lost the most earlier candidates, then by index.
  void Reorder() {
    if (!reorder_) return;
    std::sort(order_.begin(), order_.end(), [&](int a, int b) {
      if (success_[a] != success_[b]) return !success_[a];
      if (lost_[a] != lost_[b]) return lost_[a] > lost_[b];
      return a < b;
    });
  }

  // Keeps a run of the controls from `first` on as the current plan's boundaries.
  void Accept(const Run& run, int first) {
    const int n = static_cast<int>(params_.size());
    states_.resize(n);
    valid_.resize(n);
    for (int p = 0; p < n; ++p) {
      states_[p].resize(first);
      valid_[p].resize(first);
      states_[p].insert(states_[p].end(), run.states[p].begin(), run.states[p].end());
      valid_[p].insert(valid_[p].end(), run.valid[p].begin(), run.valid[p].end());
    }
    success_ = run.success;
    Reorder();
  }

  Reference Segment(const std::vector<Control>& controls, int k) const {
    const Vector7& from = k == 0 ? s_.config().initial_q_rad : controls[k - 1].q_target_rad;
    return MakeSegment(from, controls[k].q_target_rad, controls[k].duration_s, s_.config().joint_limits,
                       s_.model().opt.timestep);
  }

  void set_b0(SimState b0) { b0_ = std::move(b0); }
  int belief() const { return belief_; }
  int checks() const { return static_cast<int>(params_.size()) - belief_; }

 private:
  const Scenario& s_;
  int belief_;
  bool reorder_;
  std::vector<ModelParams> params_;
  std::vector<std::unique_ptr<ParticleSimulator>> workers_;
  SimState b0_;
  std::vector<std::vector<SimState>> states_;  ///< [particle][boundary - 1]
  std::vector<std::vector<char>> valid_;
  std::vector<char> success_;  ///< the current plan's verdict per particle
  std::vector<int> order_;     ///< the order in which Execute runs the particles
  std::vector<int> lost_;      ///< per particle: candidates it failed that the current plan did not
};

double Duration(const Scenario& s, const std::vector<Control>& controls) { return ControlsReference(s, controls).duration_s(); }

}  // namespace

Reference ControlsReference(const Scenario& s, const std::vector<Control>& controls) {
  Reference r;
  r.dt_s = s.model().opt.timestep;
  Vector7 from = s.config().initial_q_rad;
  for (const Control& u : controls) {
    r.Append(MakeSegment(from, u.q_target_rad, u.duration_s, s.config().joint_limits, r.dt_s));
    from = u.q_target_rad;
  }
  return r;
}

ShortenStats ShortenPlan(const Scenario& s, const std::vector<ModelParams>& belief,
                         const std::vector<ModelParams>& check_set, int max_checks, int threads,
                         std::vector<Control>* controls, const ShortenProgress& progress, ShortenOrder order) {
  if (controls->size() < 2 || !controls->back().settle) {
    throw std::invalid_argument("ShortenPlan: a solved plan ends with its settle hold");
  }
  ShortenStats stats;
  Shortener sh(s, belief, check_set, threads, order);
  sh.set_b0(InitialState(s));
  const int big = 1 << 30;
  Shortener::Run base = sh.Execute(*controls, 0, big, big);
  sh.Accept(base, 0);
  stats.particle_executions += base.executed;
  stats.duration_before_s = stats.duration_after_s = Duration(s, *controls);
  stats.belief_successes_before = sh.belief() - base.belief_failures;
  stats.check_successes_before = sh.checks() - base.check_failures;
  int belief_failures = base.belief_failures, check_failures = base.check_failures;

  IkSolver ik(s.model(), s.tip_site());
  const double vmax = s.config().sampler.max_tip_speed_m_per_s;
  auto tip_distance = [&](const Vector7& a, const Vector7& b) {
    return (ik.Forward(a).position_m - ik.Forward(b).position_m).norm();
  };
  auto from_q = [&](const std::vector<Control>& c, int k) {
    return k == 0 ? s.config().initial_q_rad : c[k - 1].q_target_rad;
  };
  // Tries a candidate that differs from the current plan from control `first` on; keeps it if it
  // fails no more particles of either set.
  auto attempt = [&](const std::vector<Control>& candidate, int first) {
    if (stats.checks >= max_checks) return false;
    ++stats.checks;
    const Shortener::Run run = sh.Execute(candidate, first, belief_failures, check_failures);
    stats.particle_executions += run.executed;
    const bool kept = run.complete && run.belief_failures <= belief_failures && run.check_failures <= check_failures;
    if (kept) {
      sh.Accept(run, first);
      *controls = candidate;
      belief_failures = run.belief_failures;
      check_failures = run.check_failures;
      ++stats.accepted;
    } else {
      sh.Rejected(run);
    }
    if (progress) progress(stats, max_checks);
    return kept;
  };

  // The fastest a segment may go: the tip-speed bound (MakeSegment keeps the joint limits).
  auto fastest = [&](const std::vector<Control>& c, int k) {
    return std::max(s.model().opt.timestep, tip_distance(from_q(c, k), c[k].q_target_rad) / vmax);
  };
  // 1. Every segment at once at the tip-speed bound (the settle hold keeps its duration).
  {
    std::vector<Control> candidate = *controls;
    bool faster = false;
    for (int k = 0; k + 1 < static_cast<int>(candidate.size()); ++k) {
      const double d = fastest(candidate, k);
      if (candidate[k].duration_s > d * 1.05) {
        candidate[k].duration_s = d;
        faster = true;
      }
    }
    if (faster) attempt(candidate, 0);
  }
  // 2. Shortcuts: control i goes straight to the target of a later control j (the settle hold stays):
  // for each i, a binary search for the longest span that holds.
  auto shortcut = [&](int i, int span) {
    const int j = i + span;
    std::vector<Control> candidate(controls->begin(), controls->begin() + i);
    Control merged = (*controls)[j];
    merged.duration_s = std::max(merged.duration_s, tip_distance(from_q(*controls, i), merged.q_target_rad) / vmax);
    candidate.push_back(merged);
    candidate.insert(candidate.end(), controls->begin() + j + 1, controls->end());
    return candidate;
  };
  for (int i = 0; stats.checks < max_checks && i + 1 < static_cast<int>(controls->size()) - 1; ++i) {
    int lo = 0, hi = static_cast<int>(controls->size()) - 2 - i;  // span lo holds (no change); hi is the most
    while (lo < hi && stats.checks < max_checks) {
      const int mid = (lo + hi + 1) / 2;
      if (attempt(shortcut(i, mid), i)) {
        // The plan changed: the span now ends at its control i; longer spans are tried on the new plan.
        hi -= mid;
        lo = 0;
      } else {
        hi = mid - 1;
      }
    }
  }
  // 3. Each segment on its own at the tip-speed bound.
  for (int k = 0; stats.checks < max_checks && k + 1 < static_cast<int>(controls->size()); ++k) {
    const double d = fastest(*controls, k);
    if (!((*controls)[k].duration_s > d * 1.05)) continue;
    std::vector<Control> candidate = *controls;
    candidate[k].duration_s = d;
    attempt(candidate, k);
  }
  stats.duration_after_s = Duration(s, *controls);
  stats.belief_successes_after = sh.belief() - belief_failures;
  stats.check_successes_after = sh.checks() - check_failures;
  return stats;
}

}  // namespace rcap
