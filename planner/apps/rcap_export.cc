// rcap-export: one plan's joint reference as CSV at the control rate, for a real robot.
#include <iostream>

#include "planner/base/cli.h"
#include "planner/io/plan_file.h"
#include "planner/base/atomic_file.h"

namespace po = boost::program_options;

int main(int argc, char** argv) {
  return rcap::cli::Run("rcap-export", argc, argv, [&] {
    std::string plans, out;
    // Signed, so that a negative index is refused rather than wrapped to 2^64 - 1 by the parser.
    std::int64_t trajectory = 0;
    bool allow_unsolved = false;
    po::options_description desc("Usage: rcap-export --plans PLANS.h5 [--trajectory K] --out REF.csv\nOptions");
    desc.add_options()("help,h", "show this help")("plans", po::value(&plans)->required(), "plans file from rcap-plan")(
        "trajectory", po::value(&trajectory)->default_value(0), "trajectory index")(
        "out", po::value(&out)->required(), "CSV file to write")(
        "allow-unsolved", po::bool_switch(&allow_unsolved), "export a trajectory that did not reach the goal");
    po::variables_map vm;
    if (!rcap::cli::ParseCommandLine(argc, argv, desc, &vm)) return rcap::cli::kExitOk;
    if (trajectory < 0) throw po::error("--trajectory must be >= 0, got " + std::to_string(trajectory));
    rcap::cli::CheckOutputPath("--out", out, {{"--plans", plans}});
    const rcap::PlanFile file = rcap::ReadPlanFile(plans);
    for (const rcap::StoredPlan& p : file.plans) {
      if (p.index != static_cast<std::uint64_t>(trajectory)) continue;
      if (!p.solved() && !allow_unsolved) {
        throw std::runtime_error(plans + ": trajectory " + std::to_string(trajectory) + " is unsolved (" +
                                 rcap::StatusName(p.status) + "); pass --allow-unsolved to export it anyway");
      }
      rcap::WriteFileAtomically(out, rcap::ReferenceCsv(p));
      const rcap::Provenance& made = file.header.provenance;
      std::cout << "wrote " << out << " (" << p.reference.points.size() << " points at " << p.reference.dt_s
                << " s; planned for scenario " << made.scenario << ", model fingerprint "
                << (made.model.recorded() ? made.model.fingerprint : "not recorded") << ")\n";
      return rcap::cli::kExitOk;
    }
    throw std::runtime_error(plans + ": no trajectory " + std::to_string(trajectory));
  });
}
