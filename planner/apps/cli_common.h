#pragma once
// Shared bits of rcap's command-line tools.
#include <cstdio>
#include <exception>
#include <functional>
#include <string>

#include <boost/program_options.hpp>

#include "planner/sim/mujoco_handle.h"

namespace rcap::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;  ///< bad input or a failed run
inline constexpr int kExitUsage = 2;    ///< bad command line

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
