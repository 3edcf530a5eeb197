// The warning guard itself (tests/support/mujoco_guard.h): a MuJoCo warning raised while a guard is
// alive fails the test, an expected warning passes only when it is raised, and the guard restores
// the previous handler. The guards here are plain TESTs (no outer guard), so the failures the guards
// add are caught by EXPECT_NONFATAL_FAILURE and not by a fixture.
#include "tests/support/mujoco_guard.h"

#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include "planner/sim/mujoco_handle.h"

namespace rcap {
namespace {

using testing::MujocoWarningGuard;

// A warning as MuJoCo raises it from a simulation: mj_warning on mjData (here a bad qacc).
void RaiseDataWarning() {
  const UniqueMjModel m =
      LoadMjcfString("<mujoco><worldbody><body><freejoint/><geom size='0.1'/></body></worldbody></mujoco>");
  const UniqueMjData d = MakeData(*m);
  mj_warning(d.get(), mjWARN_BADQACC, 7);
}

TEST(MujocoGuardTest, AWarningFailsTheTest) {
  EXPECT_NONFATAL_FAILURE(
      {
        MujocoWarningGuard guard;
        mju_warning("guard test: something odd");
      },
      "MuJoCo warning: guard test: something odd");
}

TEST(MujocoGuardTest, AWarningFromASimulationFailsTheTest) {
  EXPECT_NONFATAL_FAILURE(
      {
        MujocoWarningGuard guard;
        RaiseDataWarning();
      },
      "MuJoCo warning: ");
}

TEST(MujocoGuardTest, AnExpectedWarningPassesAndAMissingOneFails) {
  {
    MujocoWarningGuard guard;
    MujocoWarningGuard::ExpectWarning("expected one");
    mju_warning("this is the expected one");
  }  // no failure: the expected warning was raised
  EXPECT_NONFATAL_FAILURE(
      {
        MujocoWarningGuard guard;
        MujocoWarningGuard::ExpectWarning("never raised");
      },
      "expected a MuJoCo warning containing 'never raised'");
  EXPECT_NONFATAL_FAILURE(
      {
        MujocoWarningGuard guard;
        MujocoWarningGuard::ExpectWarning("expected one");
        mju_warning("this is the expected one");
        mju_warning("and another");
      },
      "MuJoCo warning: and another");
}

TEST(MujocoGuardTest, NoWarningNoFailureAndTheHandlerIsRestored) {
  void (*const before)(const char*) = mju_user_warning;
  {
    MujocoWarningGuard guard;
    EXPECT_NE(mju_user_warning, before);
  }
  EXPECT_EQ(mju_user_warning, before);
}

}  // namespace
}  // namespace rcap
