// Particle propagation throughput against raw MuJoCo stepping (docs/PERFORMANCE.md).
//
// Raw baseline: the same particle's trajectory replayed with plain mj_step and the torques rcap's
// controller applied, recorded beforehand. Same model, same states, same contacts: the ratio is
// rcap's whole per-step overhead (controller, damping design, bookkeeping, snapshots).
#include <chrono>
#include <cstdio>
#include <iostream>

#include <boost/program_options.hpp>
#include <omp.h>

#include "planner/sim/belief.h"
#include "planner/sim/nominal_insertion.h"

namespace po = boost::program_options;
using Clock = std::chrono::steady_clock;

namespace {

double Seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

// Raw mj_step replay of one particle; returns seconds for `repeats` replays.
double RawReplay(const rcap::Scenario& s, const rcap::Particle& p, const rcap::Reference& ref, int repeats) {
  rcap::UniqueMjModel m = rcap::CopyModel(s.model());
  s.ApplyParams(p.params, m.get());
  rcap::UniqueMjData d = rcap::MakeData(*m);
  // Record the controller's torques along the trajectory.
  rcap::ImpedanceState c;
  p.state.Restore(*m, d.get(), &c);
  std::vector<double> tau(ref.points.size() * rcap::kArmDof);
  for (size_t k = 0; k < ref.points.size(); ++k) {
    mj_step1(m.get(), d.get());
    s.controller().Apply(*m, d.get(), ref.points[k], &c);
    std::copy(d->qfrc_applied, d->qfrc_applied + rcap::kArmDof, tau.begin() + k * rcap::kArmDof);
    mj_step2(m.get(), d.get());
  }
  const auto t0 = Clock::now();
  for (int r = 0; r < repeats; ++r) {
    p.state.Restore(*m, d.get(), &c);
    for (size_t k = 0; k < ref.points.size(); ++k) {
      std::copy(tau.begin() + k * rcap::kArmDof, tau.begin() + (k + 1) * rcap::kArmDof, d->qfrc_applied);
      mj_step(m.get(), d.get());
    }
  }
  return Seconds(t0, Clock::now());
}

}  // namespace

int main(int argc, char** argv) {
  rcap::InstallMujocoHandlers();
  std::string scenario_name;
  int particles = 0, repeats = 0;
  po::options_description desc("Usage: rcap-bench-propagate [options]\nOptions");
  desc.add_options()("help,h", "show this help")("scenario", po::value(&scenario_name)->default_value("peg"),
                                                "scenario")(
      "particles", po::value(&particles)->default_value(16), "particles per propagation")(
      "repeats", po::value(&repeats)->default_value(20), "propagations per measurement");
  po::variables_map vm;
  po::store(po::parse_command_line(argc, argv, desc), vm);
  po::notify(vm);
  if (vm.count("help")) {
    std::cout << desc << "\n";
    return 0;
  }

  const rcap::Scenario s = rcap::LoadScenario(scenario_name);
  const rcap::Reference ref = rcap::MakeNominalInsertion(s, 0.02);
  const std::vector<rcap::Particle> set =
      rcap::MakeParticles(s, rcap::DrawPlanningParams(s, particles, 1, rcap::Uncertainty::kOffsetAndModel));
  const double steps = static_cast<double>(ref.points.size()) * particles * repeats;

  // Raw stepping, one core, the same trajectories.
  double raw_s = 0.0;
  for (const rcap::Particle& p : set) raw_s += RawReplay(s, p, ref, repeats);

  double rate[3] = {0, 0, 0};
  for (int threads : {1, 2}) {
    rcap::ParticlePropagator prop(s, threads);
    prop.Propagate(set, ref);  // warm-up
    const auto t0 = Clock::now();
    for (int r = 0; r < repeats; ++r) prop.Propagate(set, ref);
    rate[threads] = steps / Seconds(t0, Clock::now());
  }
  const double raw_rate = steps / raw_s;
  std::printf("scenario %s: %d particles x %zu steps (nominal insertion, %.2f s), %d repeats, %d cores\n",
              s.name().c_str(), particles, ref.points.size(), ref.duration_s(), repeats, omp_get_num_procs());
  std::printf("| measurement | steps/s | per step (us) | vs raw, 1 core |\n|---|---|---|---|\n");
  std::printf("| raw mj_step replay, 1 thread | %.0f | %.2f | 100 %% |\n", raw_rate, 1e6 / raw_rate);
  std::printf("| rcap propagate, 1 thread | %.0f | %.2f | %.1f %% |\n", rate[1], 1e6 / rate[1], 100 * rate[1] / raw_rate);
  std::printf("| rcap propagate, 2 threads | %.0f | %.2f | %.1f %% (speed-up %.2fx) |\n", rate[2], 1e6 / rate[2],
              100 * rate[2] / raw_rate, rate[2] / rate[1]);
  return 0;
}
