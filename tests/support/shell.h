#pragma once
// Running the project's executables from tests, and per-process temporary paths.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <set>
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

/// A directory of this test process's own under the system temp directory: rcap_test_<pid>/, made
/// on first use and removed when the process ends. CTest runs each test as its own process, so no
/// two tests (nor two build trees) share a path.
inline const std::filesystem::path& ProcessTempDir() {
  struct Dir {
    std::filesystem::path path;
    Dir() : path(std::filesystem::temp_directory_path() / ("rcap_test_" + std::to_string(getpid()))) {
      std::filesystem::create_directories(path);
    }
    ~Dir() {
      std::error_code ignored;
      std::filesystem::remove_all(path, ignored);
    }
  };
  static const Dir dir;
  return dir.path;
}

/// A path in a subdirectory `suite` of ProcessTempDir() (created on demand).
inline std::string TempPath(const std::string& suite, const std::string& name) {
  const std::filesystem::path dir = ProcessTempDir() / suite;
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

/// An empty directory `name` under TempPath(suite, ...): removed first if an earlier run left it.
inline std::string FreshTempDir(const std::string& suite, const std::string& name) {
  const std::string dir = TempPath(suite, name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

/// The names of the entries of `dir` (tests that assert nothing but the expected files is left).
inline std::set<std::string> DirEntries(const std::string& dir) {
  std::set<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(dir)) names.insert(e.path().filename().string());
  return names;
}

}  // namespace rcap::testing
