// rcap-stats: statistics for comparing planners (Fisher's exact test, binomial intervals).
#include <cstdio>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "evaluator/outcome_file.h"
#include "planner/apps/cli_common.h"
#include "planner/sim/atomic_file.h"
#include "stats/fisher.h"
#include "stats/gate.h"
#include "stats/report.h"

namespace {

constexpr const char* kUsage =
    "Usage:\n"
    "  rcap-stats fisher A B     Fisher's exact test of A against B, e.g. rcap-stats fisher 23/30 29/30\n"
    "                            (A and B are SUCCESSES/TRIALS; 'less' = A worse, 'greater' = A better)\n"
    "  rcap-stats interval K/N   Wilson and Clopper-Pearson 95% intervals of a success rate\n"
    "  rcap-stats curve --param P [--bins 200] [--bootstrap 1000] [--seed 1] --out CURVE.csv OUTCOMES.h5...\n"
    "                            binned success curves over P (friction, stiffness, damping) on the\n"
    "                            scenario's evaluation interval, one labelled curve per outcomes file\n"
    "  rcap-stats gate --baseline B.h5... --current C.h5... [--alpha 0.05]\n"
    "                            regression gate: exit 4 if any (scenario, method) success rate dropped\n"
    "                            significantly (one-sided Fisher) or is missing from the current run\n"
    "  rcap-stats --help         this help\n";

int Usage(const std::string& problem) {
  std::fprintf(stderr, "rcap-stats: %s\n%s", problem.c_str(), kUsage);
  return rcap::cli::kExitUsage;
}

// rcap-stats curve: one success curve per outcomes file, on the scenario's evaluation interval.
int Curve(int argc, char** argv) {
  namespace po = boost::program_options;
  std::string param, out;
  int bins = 0, bootstrap = 0;
  std::uint64_t seed = 0;
  std::vector<std::string> inputs;
  po::options_description desc("Usage: rcap-stats curve [options] OUTCOMES.h5...\nOptions");
  desc.add_options()("help,h", "show this help")("param", po::value(&param)->required(),
                                                "friction | stiffness | damping")(
      "bins", po::value(&bins)->default_value(200), "bins on the log2 axis")(
      "bootstrap", po::value(&bootstrap)->default_value(1000), "bootstrap resamples of whole plans (0: none)")(
      "seed", po::value(&seed)->default_value(1), "seed of the bootstrap stream")(
      "out", po::value(&out)->required(), "CSV file to write")("outcomes", po::value(&inputs)->required(), "");
  po::positional_options_description positional;
  positional.add("outcomes", -1);
  po::variables_map vm;
  po::store(po::command_line_parser(argc, argv).options(desc).positional(positional).run(), vm);
  if (vm.count("help")) {
    std::cout << desc << "\n";
    return rcap::cli::kExitOk;
  }
  po::notify(vm);
  if (param != "friction" && param != "stiffness" && param != "damping") {
    throw po::error("--param must be friction, stiffness or damping, not '" + param + "'");
  }
  std::string csv = rcap::SuccessCurveCsvHeader(param);
  for (const std::string& path : inputs) {
    const rcap::OutcomeTable t = rcap::ReadOutcomeFile(path);
    const rcap::Scenario s = rcap::LoadScenario(t.header.scenario);
    const rcap::ScenarioConfig& c = s.config();
    const rcap::ParameterRange* range = param == "friction"    ? &c.friction
                                        : param == "stiffness" ? (c.stiffness_Nm_per_rad ? &*c.stiffness_Nm_per_rad : nullptr)
                                                               : (c.damping_Nms_per_rad ? &*c.damping_Nms_per_rad : nullptr);
    if (!range) throw std::runtime_error(path + ": scenario '" + s.name() + "' has no parameter '" + param + "'");
    std::vector<double> x;
    std::vector<bool> success;
    std::vector<std::int64_t> cluster;
    for (const rcap::ExecutionOutcome& o : t.rows) {
      x.push_back(param == "friction" ? o.params.friction
                  : param == "stiffness" ? o.params.stiffness_Nm_per_rad
                                         : o.params.damping_Nms_per_rad);
      success.push_back(o.success);
      cluster.push_back(o.plan);
    }
    rcap::SuccessCurveConfig config;
    config.lo = range->eval_min;
    config.hi = range->eval_max;
    config.num_bins = bins;
    config.bootstrap_resamples = bootstrap;
    const rcap::SuccessCurve curve = rcap::ComputeSuccessCurve(x, success, cluster, config, rcap::CounterRng(seed, 0));
    csv += rcap::SuccessCurveCsvRows(t.header.method + "_N" + std::to_string(t.header.particles), curve);
  }
  rcap::WriteFileAtomically(out, csv);
  std::cout << "wrote " << out << " (" << inputs.size() << " curves x " << bins << " bins)\n";
  return rcap::cli::kExitOk;
}

// Pooled success counts per "scenario/method_NX" of outcomes files.
std::vector<rcap::GateCount> GateCounts(const std::vector<std::string>& paths) {
  std::vector<rcap::GateCount> counts;
  for (const std::string& path : paths) {
    const rcap::OutcomeTable t = rcap::ReadOutcomeFile(path);
    rcap::GateCount c;
    c.key = t.header.scenario + "/" + t.header.method + "_N" + std::to_string(t.header.particles);
    for (const rcap::ExecutionOutcome& o : t.rows) c.count.successes += o.success;
    c.count.trials = static_cast<std::int64_t>(t.rows.size());
    counts.push_back(c);
  }
  return counts;
}

constexpr int kExitRegression = 4;

int Gate(int argc, char** argv) {
  namespace po = boost::program_options;
  std::vector<std::string> baseline, current;
  double alpha = 0;
  po::options_description desc("Usage: rcap-stats gate --baseline B.h5... --current C.h5... [--alpha A]\nOptions");
  desc.add_options()("help,h", "show this help")(
      "baseline", po::value(&baseline)->multitoken()->required(), "outcomes files of the accepted run")(
      "current", po::value(&current)->multitoken()->required(), "outcomes files of the run under test")(
      "alpha", po::value(&alpha)->default_value(0.05), "significance level of the one-sided Fisher test");
  po::variables_map vm;
  if (!rcap::cli::ParseCommandLine(argc, argv, desc, &vm)) return rcap::cli::kExitOk;
  const rcap::GateResult result = rcap::RegressionGate(GateCounts(baseline), GateCounts(current), alpha);
  std::cout << rcap::FormatGate(result, alpha);
  return result.regressed() ? kExitRegression : rcap::cli::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  return rcap::cli::Run("rcap-stats", [&] {
    const std::vector<std::string> args(argv + 1, argv + argc);
    if (args.empty()) return Usage("missing subcommand");
    if (args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
      std::cout << kUsage;
      return rcap::cli::kExitOk;
    }
    const std::string& command = args[0];
    if (command == "curve") return Curve(argc - 1, argv + 1);
    if (command == "gate") return Gate(argc - 1, argv + 1);
    const std::size_t want = command == "fisher" ? 3 : command == "interval" ? 2 : 0;
    if (want == 0) return Usage("unknown subcommand '" + command + "'");
    if (args.size() != want) {
      return Usage(command + " takes " + std::to_string(want - 1) + " argument(s), got " +
                   std::to_string(args.size() - 1));
    }
    std::vector<rcap::SuccessCount> counts;
    try {
      for (std::size_t i = 1; i < args.size(); ++i) counts.push_back(rcap::ParseSuccessCount(args[i]));
    } catch (const std::invalid_argument& e) {
      return Usage(e.what());
    }
    std::cout << (command == "fisher" ? rcap::FormatFisherReport(counts[0], counts[1])
                                      : rcap::FormatRateReport(counts[0]));
    return rcap::cli::kExitOk;
  });
}
