// rcap-stats: statistics for comparing planners (Fisher's exact test, binomial intervals).
#include <cstdio>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "planner/apps/cli_common.h"
#include "stats/fisher.h"
#include "stats/report.h"

namespace {

constexpr const char* kUsage =
    "Usage:\n"
    "  rcap-stats fisher A B     Fisher's exact test of A against B, e.g. rcap-stats fisher 23/30 29/30\n"
    "                            (A and B are SUCCESSES/TRIALS; 'less' = A worse, 'greater' = A better)\n"
    "  rcap-stats interval K/N   Wilson and Clopper-Pearson 95% intervals of a success rate\n"
    "  rcap-stats --help         this help\n";

int Usage(const std::string& problem) {
  std::fprintf(stderr, "rcap-stats: %s\n%s", problem.c_str(), kUsage);
  return rcap::cli::kExitUsage;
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
