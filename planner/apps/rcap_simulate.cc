// rcap-simulate: simulate a particle set through a scenario's hand-written nominal insertion and
// write per-particle outcomes. The demo's simulation stage.
#include <cstdio>
#include <iostream>
#include <sstream>

#include "planner/base/cli.h"
#include "planner/base/atomic_file.h"
#include "planner/sim/assess.h"
#include "planner/sim/belief.h"
#include "planner/sim/nominal_insertion.h"

namespace po = boost::program_options;

int main(int argc, char** argv) {
  return rcap::cli::Run("rcap-simulate", argc, argv, [&] {
    rcap::InstallMujocoHandlers();
    std::string scenario_name, uncertainty, out;
    int particles = 0, threads = 0;
    std::uint64_t seed = 0;
    double entry_height_m = 0.0;
    po::options_description desc("Usage: rcap-simulate [options]\nOptions");
    desc.add_options()("help,h", "show this help")(
        "scenario", po::value(&scenario_name)->default_value("peg"), "scenario name, directory or INI")(
        "particles", po::value(&particles)->default_value(8), "number of particles N")(
        "uncertainty", po::value(&uncertainty)->default_value("all"),
        "which parameters vary: nominal | offset | all (offset + friction/stiffness/damping)")(
        "seed", po::value(&seed)->default_value(1), "seed of the parameter draws")(
        "entry-height", po::value(&entry_height_m)->default_value(0.02),
        "height of the entry surface above the goal site, m")(
        "threads", po::value(&threads)->default_value(0), "OpenMP threads (0: default)")(
        "out", po::value(&out)->default_value("out/simulate"), "output directory");
    po::variables_map vm;
    if (!rcap::cli::ParseCommandLine(argc, argv, desc, &vm)) return rcap::cli::kExitOk;
    if (particles < 1 || particles > 100000) throw po::error("--particles must be in [1, 100000]");
    rcap::cli::RequireThreads(threads);
    rcap::cli::RequireInRange("--entry-height", entry_height_m, 0, 1);
    if (out.empty()) throw po::error("--out: the output directory is empty");
    rcap::cli::CheckOutputPath("--out", out + "/outcomes.csv");
    rcap::Uncertainty u;
    if (uncertainty == "nominal") u = rcap::Uncertainty::kNominal;
    else if (uncertainty == "offset") u = rcap::Uncertainty::kGraspOffset;
    else if (uncertainty == "all") u = rcap::Uncertainty::kOffsetAndModel;
    else throw po::error("--uncertainty must be nominal, offset or all, not '" + uncertainty + "'");

    const rcap::Scenario scenario = rcap::LoadScenario(scenario_name);
    const rcap::Reference ref = rcap::MakeNominalInsertion(scenario, entry_height_m);
    const std::vector<rcap::Particle> set =
        rcap::MakeParticles(scenario, rcap::DrawPlanningParams(scenario, particles, seed, u));
    rcap::ParticlePropagator propagator(scenario, threads);
    const std::vector<rcap::PropagationResult> results = propagator.Propagate(set, ref);

    int in_goal = 0, unstable = 0;
    double peak_ratio = 0, max_pen = 0;
    for (const rcap::PropagationResult& r : results) {
      in_goal += rcap::InGoal(r, scenario.config().goal);
      unstable += !r.stable();
      peak_ratio = std::max(peak_ratio, r.peak_torque_ratio);
      max_pen = std::max(max_pen, r.max_penetration_m);
    }
    std::ostringstream summary;
    summary << "scenario " << scenario.name() << ", nominal insertion (" << ref.duration_s() << " s, "
            << ref.points.size() << " steps), " << particles << " particles, uncertainty " << uncertainty
            << ", seed " << seed << "\n"
            << "in goal: " << in_goal << "/" << particles << ", unstable: " << unstable
            << ", peak torque ratio: " << peak_ratio << ", max penetration: " << 1e3 * max_pen << " mm\n";
    rcap::WriteFileAtomically(out + "/outcomes.csv", rcap::FormatOutcomesCsv(scenario, set, results));
    rcap::WriteFileAtomically(out + "/summary.txt", summary.str());
    std::cout << summary.str() << "wrote " << out << "/outcomes.csv and " << out << "/summary.txt\n";
    return rcap::cli::kExitOk;
  }, mj_versionString());
}
