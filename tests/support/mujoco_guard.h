#pragma once
// Fails the current test on any MuJoCo warning (after MuJoCo's test/fixture.h). Only warnings: a MuJoCo
// error ends the process (InstallMujocoHandlers in the executables, MuJoCo's default in tests), which
// fails the test as a crash. tests/support/mujoco_guard_test.cc tests the guard itself.
#include <mutex>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

namespace rcap::testing {

class MujocoWarningGuard {
 public:
  MujocoWarningGuard() {
    Messages().clear();
    previous_ = mju_user_warning;
    mju_user_warning = [](const char* msg) {
      std::lock_guard<std::mutex> lock(Mutex());
      Messages().emplace_back(msg);
    };
  }
  ~MujocoWarningGuard() {
    mju_user_warning = previous_;
    std::lock_guard<std::mutex> lock(Mutex());
    bool seen = false;
    for (const std::string& m : Messages()) {
      if (!Expected().empty() && m.find(Expected()) != std::string::npos) {
        seen = true;
      } else {
        ADD_FAILURE() << "MuJoCo warning: " << m;
      }
    }
    if (!Expected().empty() && !seen) ADD_FAILURE() << "expected a MuJoCo warning containing '" << Expected() << "'";
    Messages().clear();
    Expected().clear();
  }

  /// Declares that the running test must raise a warning containing `substring` (and no other).
  static void ExpectWarning(const std::string& substring) { Expected() = substring; }
  MujocoWarningGuard(const MujocoWarningGuard&) = delete;
  MujocoWarningGuard& operator=(const MujocoWarningGuard&) = delete;

 private:
  static std::vector<std::string>& Messages() {
    static std::vector<std::string> m;
    return m;
  }
  static std::string& Expected() {
    static std::string e;
    return e;
  }
  static std::mutex& Mutex() {
    static std::mutex m;
    return m;
  }
  void (*previous_)(const char*) = nullptr;
};

/// Base fixture: every test runs under the warning guard.
class MujocoTest : public ::testing::Test {
 private:
  MujocoWarningGuard guard_;
};

}  // namespace rcap::testing
