#pragma once
// Shared bits of rcap's command-line tools (no MuJoCo: tools that simulate call
// rcap::InstallMujocoHandlers() first).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <functional>
#include <iostream>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include <unistd.h>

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

/// The version text every executable prints for --version (the same as its files' provenance).
inline std::string VersionText(const char* tool, const std::string& mujoco_version) {
#if defined(RCAP_VERSION) && defined(RCAP_GIT_DESCRIBE)
  std::string text = std::string(tool) + " (rcap " + RCAP_VERSION + ", commit " + RCAP_GIT_DESCRIBE + ")\n";
#else
  std::string text = std::string(tool) + " (rcap, version unknown)\n";
#endif
  text += mujoco_version.empty() ? std::string("MuJoCo: not used by this tool\n") : "MuJoCo " + mujoco_version + "\n";
  return text;
}

/// Runs `body`, turning exceptions into a message on stderr and a non-zero exit code. `--version`
/// anywhere on the command line prints VersionText and exits 0 before anything else runs. A failed run
/// ends with _Exit after flushing stdout and stderr: library clean-up at exit (HDF5's, after a write
/// failed on a full disk) must not turn a clear error into a crash. Outputs are written to NAME.tmp and
/// renamed only when complete, so nothing is lost by skipping it.
inline int Run(const char* tool, int argc, char** argv, const std::function<int()>& body,
               const std::string& mujoco_version = "") {
  int code = kExitOk;
  try {
    for (int i = 1; i < argc; ++i) {
      if (std::string(argv[i]) == "--version") {
        std::fputs(VersionText(tool, mujoco_version).c_str(), stdout);
        return kExitOk;
      }
    }
    return body();
  } catch (const boost::program_options::error& e) {
    std::fprintf(stderr, "%s: %s (see --help)\n", tool, e.what());
    code = kExitUsage;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: error: %s\n", tool, e.what());
    code = kExitFailure;
  }
  std::fflush(stdout);
  std::fflush(stderr);
  std::_Exit(code);
}

/// A usage error unless `value` is finite and within [lo, hi]; `what` names the option or field.
inline void RequireInRange(const std::string& what, double value, double lo, double hi) {
  if (!std::isfinite(value) || value < lo || value > hi) {
    throw boost::program_options::error(what + " must be a finite number in [" + Format("%g", lo) + ", " +
                                        Format("%g", hi) + "], got " + Format("%g", value));
  }
}

/// OpenMP thread counts a user may ask for (0: OpenMP's default). Results never depend on it; more
/// threads than this only exhaust memory (every thread holds its own mjData).
inline constexpr int kMaxThreads = 256;
inline void RequireThreads(int threads) {
  if (threads < 0 || threads > kMaxThreads) {
    throw boost::program_options::error("--threads must be in [0, " + std::to_string(kMaxThreads) + "], got " +
                                        std::to_string(threads));
  }
}

/// Checks an output path before any work starts: not empty, not a directory, its directory (or the
/// nearest existing ancestor, created later) a writable directory, and none of the inputs (same path or
/// same file through links). `inputs` pairs an option name with its path.
inline void CheckOutputPath(const std::string& option, const std::string& out,
                            const std::vector<std::pair<std::string, std::string>>& inputs = {}) {
  namespace fs = std::filesystem;
  namespace po = boost::program_options;
  if (out.empty()) throw po::error(option + ": the output path is empty");
  std::error_code ec;
  const fs::path path(out);
  if (fs::is_directory(path, ec)) throw po::error(option + " " + out + ": is a directory, not a file");
  if (path.filename().empty()) throw po::error(option + " " + out + ": names a directory, not a file");
  fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
  while (!fs::exists(dir, ec)) {  // the nearest existing ancestor: missing directories are created later
    dir = dir.has_parent_path() && dir != dir.parent_path() ? dir.parent_path() : fs::path(".");
    if (dir == ".") break;
  }
  if (!fs::is_directory(dir, ec)) throw po::error(option + " " + out + ": " + dir.string() + " is not a directory");
  if (::access(dir.c_str(), W_OK) != 0) throw po::error(option + " " + out + ": directory " + dir.string() + " is not writable");
  for (const auto& [name, in] : inputs) {
    if (in.empty()) continue;
    const bool same = fs::absolute(path, ec).lexically_normal() == fs::absolute(in, ec).lexically_normal() ||
                      (fs::exists(path, ec) && fs::exists(in, ec) && fs::equivalent(path, in, ec));
    if (same) throw po::error(option + " " + out + " is the same file as " + name + " " + in + ": refusing to overwrite an input");
  }
}

}  // namespace rcap::cli
