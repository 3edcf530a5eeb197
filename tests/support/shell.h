#pragma once
// Running the project's executables from tests, and per-suite temporary paths.
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <string>

namespace rcap::testing {

struct ShellResult {
  int code = -1;       ///< exit status, -1 if the command did not exit normally
  std::string output;  ///< stdout and stderr together
};

/// Runs `command` with /bin/sh, capturing stdout and stderr.
inline ShellResult Shell(const std::string& command) {
  ShellResult r;
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (!pipe) return r;
  char buf[512];
  while (fgets(buf, sizeof(buf), pipe)) r.output += buf;
  const int status = pclose(pipe);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

/// A path in a temporary directory of the suite's own (created on demand).
inline std::string TempPath(const std::string& suite, const std::string& name) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("rcap_" + suite);
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

}  // namespace rcap::testing
