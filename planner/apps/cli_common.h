#pragma once
// Shared bits of rcap's command-line tools.
#include <cstdio>
#include <exception>
#include <functional>
#include <iostream>
#include <string>

#include <boost/program_options.hpp>

#include "planner/sim/mujoco_handle.h"

namespace rcap::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;  ///< bad input or a failed run
inline constexpr int kExitUsage = 2;    ///< bad command line

/// Parses the command line into `vm`. Returns false after printing `desc` for --help (the caller
/// exits 0); otherwise runs po::notify, so required options are enforced.
inline bool ParseCommandLine(int argc, char** argv, const boost::program_options::options_description& desc,
                             boost::program_options::variables_map* vm) {
  namespace po = boost::program_options;
  po::store(po::parse_command_line(argc, argv, desc), *vm);
  if (vm->count("help")) {
    std::cout << desc << "\n";
    return false;
  }
  po::notify(*vm);
  return true;
}

/// Runs `body`, turning exceptions into a message on stderr and a non-zero exit code.
inline int Run(const char* tool, const std::function<int()>& body) {
  try {
    InstallMujocoHandlers();
    return body();
  } catch (const boost::program_options::error& e) {
    std::fprintf(stderr, "%s: %s (see --help)\n", tool, e.what());
    return kExitUsage;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: error: %s\n", tool, e.what());
    return kExitFailure;
  }
}

}  // namespace rcap::cli
