// Particle propagation throughput against raw MuJoCo stepping (docs/PERFORMANCE.md).
//
// Raw baseline: the same particle's trajectory replayed with plain mj_step and the torques rcap's
// controller applied, recorded beforehand. Same model, same states, same contacts: the ratio is
// rcap's whole per-step overhead (controller, damping design, bookkeeping, snapshots).
#include <omp.h>

#include <algorithm>
#include <boost/program_options.hpp>
#include <chrono>
#include <cstdio>
#include <iostream>

#include "planner/base/cli.h"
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
  return rcap::cli::Run(
      "rcap-bench-propagate", argc, argv,
      [&]() -> int {
        rcap::InstallMujocoHandlers();
        std::string scenario_name;
        int particles = 0, repeats = 0, rounds = 0;
        po::options_description desc("Usage: rcap-bench-propagate [options]\nOptions");
        desc.add_options()("help,h", "show this help")("scenario", po::value(&scenario_name)->default_value("peg"),
                                                       "scenario")(
            "particles", po::value(&particles)->default_value(16), "particles per propagation")(
            "repeats", po::value(&repeats)->default_value(10), "propagations per measurement")(
            "rounds", po::value(&rounds)->default_value(7),
            "rounds of (raw, 1 thread, 2 threads), interleaved so machine drift hits all alike; medians reported");
        po::variables_map vm;
        if (!rcap::cli::ParseCommandLine(argc, argv, desc, &vm)) return rcap::cli::kExitOk;
        if (particles < 1 || particles > 100000 || repeats < 1 || rounds < 1) {
          throw po::error("--particles, --repeats and --rounds must be >= 1");
        }

        const rcap::Scenario s = rcap::LoadScenario(scenario_name);
        const rcap::Reference ref = rcap::MakeNominalInsertion(s, 0.02);
        const std::vector<rcap::Particle> set =
            rcap::MakeParticles(s, rcap::DrawPlanningParams(s, particles, 1, rcap::Uncertainty::kOffsetAndModel));
        const double steps = static_cast<double>(ref.points.size()) * particles * repeats;

        rcap::ParticlePropagator one(s, 1), two(s, 2);
        one.Propagate(set, ref);  // warm-up
        two.Propagate(set, ref);
        auto timed = [&](rcap::ParticlePropagator& prop) {
          const auto t0 = Clock::now();
          for (int r = 0; r < repeats; ++r) prop.Propagate(set, ref);
          return steps / Seconds(t0, Clock::now());
        };
        std::vector<double> raw, r1, r2;
        for (int round = 0; round < rounds; ++round) {
          double raw_s = 0.0;  // raw stepping, one core, the same trajectories
          for (const rcap::Particle& p : set) raw_s += RawReplay(s, p, ref, repeats);
          raw.push_back(steps / raw_s);
          r1.push_back(timed(one));
          r2.push_back(timed(two));
        }
        auto median = [](std::vector<double> v) {
          std::sort(v.begin(), v.end());
          return v[v.size() / 2];
        };
        const double rate[3] = {0, median(r1), median(r2)};
        // Per-round ratios (drift cancels within a round).
        std::vector<double> ratio1, ratio2;
        for (int i = 0; i < rounds; ++i) {
          ratio1.push_back(r1[i] / raw[i]);
          ratio2.push_back(r2[i] / r1[i]);
        }
        const double raw_rate = median(raw);
        std::printf(
            "scenario %s: %d particles x %zu steps (nominal insertion, %.2f s), %d repeats x %d rounds, %d cores\n",
            s.name().c_str(), particles, ref.points.size(), ref.duration_s(), repeats, rounds, omp_get_num_procs());
        std::printf("| measurement | steps/s | per step (us) | vs raw, 1 core |\n|---|---|---|---|\n");
        std::printf("| raw mj_step replay, 1 thread | %.0f | %.2f | 100 %% |\n", raw_rate, 1e6 / raw_rate);
        std::printf("| rcap propagate, 1 thread | %.0f | %.2f | %.1f %% (median of per-round ratios) |\n", rate[1],
                    1e6 / rate[1], 100 * median(ratio1));
        std::printf("| rcap propagate, 2 threads | %.0f | %.2f | speed-up over 1 thread %.2fx (median per round) |\n",
                    rate[2], 1e6 / rate[2], median(ratio2));
        return 0;
      },
      mj_versionString());
}
