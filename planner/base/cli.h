#pragma once
// Shared bits of rcap's command-line tools (no MuJoCo: tools that simulate call
// rcap::InstallMujocoHandlers() first).
#include <cstdio>
#include <exception>
#include <functional>
#include <iostream>
#include <string>

#include <boost/program_options.hpp>


namespace rcap::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;  ///< bad input or a failed run
inline constexpr int kExitUsage = 2;    ///< bad command line

/// Parses the command line into `vm`. Returns false after printing `desc` for --help (the caller
/// exits 0); otherwise runs po::notify, so required options are enforced. `positional` names the option
/// that takes every positional argument (e.g. "outcomes"); without it positional arguments are errors.
inline bool ParseCommandLine(int argc, char** argv, const boost::program_options::options_description& desc,
                             boost::program_options::variables_map* vm, const char* positional = nullptr) {
  namespace po = boost::program_options;
  po::positional_options_description rest;
  if (positional != nullptr) rest.add(positional, -1);
  po::store(po::command_line_parser(argc, argv).options(desc).positional(rest).run(), *vm);
  if (vm->count("help")) {
    std::cout << desc << "\n";
    return false;
  }
  po::notify(*vm);
  return true;
}

/// printf into a std::string.
template <typename... Args>
std::string Format(const char* format, Args... args) {
  const int n = std::snprintf(nullptr, 0, format, args...);
  std::string out(n > 0 ? static_cast<std::size_t>(n) : 0, '\0');
  if (n > 0) std::snprintf(out.data(), out.size() + 1, format, args...);
  return out;
}

/// Runs `body`, turning exceptions into a message on stderr and a non-zero exit code.
inline int Run(const char* tool, const std::function<int()>& body) {
  try {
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
