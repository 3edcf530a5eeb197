// rcap-scenario: list the scenarios (the paper's Fig. 5), validate one scenario file, or dump its
// every field (defaults included) as an INI file that reads back to the same scenario.
#include <cstdio>
#include <iostream>
#include <memory>
#include <vector>

#include "planner/base/cli.h"
#include "planner/sim/model_source.h"
#include "planner/sim/scenario.h"
#include "planner/sim/scenario_report.h"

namespace po = boost::program_options;

int main(int argc, char** argv) {
  return rcap::cli::Run("rcap-scenario", argc, argv, [&] {
    rcap::InstallMujocoHandlers();
    po::options_description desc(
        "Usage: rcap-scenario --list | --check SCENARIO | --dump SCENARIO\n"
        "SCENARIO is a name under data/scenarios/ (e.g. peg), a directory or an INI file.\nOptions");
    desc.add_options()("help,h", "show this help")("list", "table of every scenario: dimensions and parameters")(
        "check", po::value<std::string>()->value_name("SCENARIO"), "validate a scenario and describe it")(
        "dump", po::value<std::string>()->value_name("SCENARIO"),
        "validate a scenario and print every field, defaults included, as an INI file (the MJCF path absolute)");
    po::variables_map vm;
    po::store(po::parse_command_line(argc, argv, desc), vm);
    po::notify(vm);
    if (vm.count("help") || (!vm.count("list") && !vm.count("check") && !vm.count("dump"))) {
      std::cout << desc << "\n";
      return vm.count("help") ? rcap::cli::kExitOk : rcap::cli::kExitUsage;
    }
    if (vm.count("dump")) {
      const rcap::Scenario s = rcap::LoadScenario(vm["dump"].as<std::string>());
      std::cout << rcap::ScenarioConfigIni(s.config());
      return rcap::cli::kExitOk;
    }
    if (vm.count("check")) {
      const rcap::Scenario s = rcap::LoadScenario(vm["check"].as<std::string>());
      std::cout << rcap::DescribeScenario(s);
      // The fingerprint rcap-plan records and rcap-evaluate checks (docs/FORMATS.md).
      const rcap::ModelSource model = rcap::ScenarioModelSource(s);
      std::cout << "  fingerprint " << model.fingerprint << " (model, FNV-1a 64 of the compiled MJCF: "
                << model.files.front().path;
      for (std::size_t i = 1; i < model.files.size(); ++i) std::cout << ", " << model.files[i].path;
      std::cout << ")\n";
      return rcap::cli::kExitOk;
    }
    std::vector<std::unique_ptr<rcap::Scenario>> loaded;
    std::vector<const rcap::Scenario*> view;
    for (const std::string& name : rcap::ListScenarioNames()) {
      loaded.push_back(std::make_unique<rcap::Scenario>(rcap::LoadScenario(name)));
      view.push_back(loaded.back().get());
    }
    if (view.empty()) throw std::runtime_error("no scenarios under " + rcap::DataDir() + "/scenarios");
    std::cout << rcap::FormatScenarioTable(view);
    return rcap::cli::kExitOk;
  }, mj_versionString());
}
