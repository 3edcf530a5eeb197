// The OMPL adapter (ompl_bridge/est_bridge.h): OMPL's propagator is rcap's, bit for bit; a path OMPL's
// EST solves, replayed through rcap's propagator, reaches rcap's goal; the tree counts add up; the
// solve is deterministic; rcap-ompl-est's benchmark log loads as OMPL's own.
#include <filesystem>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <ompl/control/StatePropagator.h>
#include <ompl/util/Console.h>

#include "ompl_bridge/est_bridge.h"
#include "tests/support/shell.h"

namespace rcap::ompl_bridge {
namespace {

using rcap::testing::Shell;
using rcap::testing::ShellResult;

const Scenario& Peg() {
  static const Scenario s = [] {
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    return LoadScenario("peg");
  }();
  return s;
}

TEST(OmplBridgeTest, PropagatorIsRcapsBitForBit) {
  const Scenario& s = Peg();
  Problem pr = MakeProblem(s, 3, 0, 1);
  const ompl::base::State* start = pr.pdef->getStartState(0);
  // The start state decodes to rcap's root.
  const BeliefNode node = pr.codec->Node(start);
  ASSERT_TRUE(BitwiseEqual(node.particles[0].state, pr.root.particles[0].state));
  EXPECT_EQ(node.q_reference_rad, pr.root.q_reference_rad);
  EXPECT_EQ(node.tips_m[0], pr.root.tips_m[0]);

  CartesianControlSampler sampler(s);
  RandomStream rng(3, 1);
  ParticleStatePropagator rcap_propagator(s, 1);
  ompl::control::Control* control = pr.si->allocControl();
  ompl::base::State* end = pr.si->allocState();
  int compared = 0;
  SimState previous;
  for (int i = 0; i < 6; ++i) {
    Control u;
    if (!sampler.Sample(pr.root, rng, &u)) continue;
    const Propagation expected = rcap_propagator.Propagate(pr.root, u);
    pr.codec->EncodeControl(u, false, control);
    pr.si->getStatePropagator()->propagate(start, control, 1.0, end);
    const PropagationResult got = pr.codec->Result(end);
    EXPECT_TRUE(BitwiseEqual(got.end_state, expected.results[0].end_state)) << "control " << i;
    EXPECT_EQ(got.goal_distance_m, expected.results[0].goal_distance_m);
    EXPECT_EQ(got.tip_position_m, expected.results[0].tip_position_m);
    EXPECT_EQ(got.peak_torque_ratio, expected.results[0].peak_torque_ratio);
    EXPECT_EQ(pr.codec->Node(end).q_reference_rad, u.q_target_rad);
    EXPECT_EQ(pr.si->isValid(end), AssemblyValidityChecker(s.config().validity).Check(expected.results) == Rejection::kNone);
    // Different controls end in different states (the comparison can fail).
    if (compared > 0) {
      EXPECT_FALSE(BitwiseEqual(got.end_state, previous));
    }
    previous = got.end_state;
    ++compared;
  }
  EXPECT_GE(compared, 3);
  // States whose propagation broke one of rcap's validity bounds are invalid, each for rcap's reason.
  {
    PropagationResult bad = pr.codec->Result(start);
    bad.max_penetration_m = 10 * s.config().validity.penetration_max_m + 1.0;
    pr.codec->Encode(bad.end_state, pr.root.q_reference_rad, &bad, false, 1, 0.0, end);
    EXPECT_FALSE(pr.si->isValid(end));
    bad = pr.codec->Result(start);
    bad.instability = kNonFinite;
    pr.codec->Encode(bad.end_state, pr.root.q_reference_rad, &bad, false, 1, 0.0, end);
    EXPECT_FALSE(pr.si->isValid(end));
    bad = pr.codec->Result(start);
    pr.codec->Encode(bad.end_state, pr.root.q_reference_rad, &bad, false, 1, 0.0, end);
    EXPECT_TRUE(pr.si->isValid(end));
  }
  // A control without an IK solution is invalid without simulating.
  pr.codec->EncodeControl(Control{}, true, control);
  pr.si->getStatePropagator()->propagate(start, control, 1.0, end);
  EXPECT_FALSE(pr.si->isValid(end));
  pr.si->freeState(end);
  pr.si->freeControl(control);
}

// An OMPL state carries the whole particle snapshot, the goal hold included (peg.ini holds): a held
// controller decodes held, at its hold position, as a node and as a propagation result.
TEST(OmplBridgeTest, StatesCarryTheGoalHold) {
  const Scenario& s = Peg();
  ASSERT_TRUE(s.config().goal.hold);
  Problem pr = MakeProblem(s, 3, 0, 1);
  SimState held = pr.root.particles[0].state;
  held.controller.holding = true;
  for (int i = 0; i < kArmDof; ++i) held.controller.hold_q_rad[i] = 0.1 * (i + 1);
  held.controller.held_steps = 37;  // and the end of a goal-held execution (goal.end_when_held)
  held.controller.ended = true;
  ompl::base::State* x = pr.si->allocState();
  pr.codec->Encode(held, pr.root.q_reference_rad, nullptr, false, 2, 1.5, x);
  EXPECT_TRUE(BitwiseEqual(pr.codec->Result(x).end_state, held));
  EXPECT_TRUE(BitwiseEqual(pr.codec->Node(x).particles[0].state, held));
  pr.codec->Encode(pr.root.particles[0].state, pr.root.q_reference_rad, nullptr, false, 2, 1.5, x);
  EXPECT_FALSE(pr.codec->Result(x).end_state.controller.holding);
  EXPECT_FALSE(BitwiseEqual(pr.codec->Result(x).end_state, held));
  pr.si->freeState(x);
}

TEST(OmplBridgeTest, SolvedPathReplayedThroughRcapReachesRcapsGoal) {
  const Scenario& s = Peg();
  const Result r = SolveWithOmplEst(s, Config{3, 0, 0.0, 200, 1});
  ASSERT_TRUE(r.solved) << r.counters.iterations << " iterations";
  EXPECT_LE(r.counters.iterations, 200);
  ASSERT_FALSE(r.controls.empty());
  // The tree: the root, and one state per iteration not rejected; a tree has one motion fewer.
  std::int64_t rejected = 0;
  for (std::int64_t n : r.counters.rejected) rejected += n;
  EXPECT_EQ(r.tree_states, 1 + r.counters.iterations - rejected);
  EXPECT_EQ(r.tree_motions, r.tree_states - 1);

  Problem pr = MakeProblem(s, 3, 0, 1);
  BeliefNode node = pr.root;
  ParticleStatePropagator propagator(s, 1);
  const AssemblyValidityChecker validity(s.config().validity);
  PropagationResult last;
  for (const Control& u : r.controls) {
    Propagation p = propagator.Propagate(node, u);
    ASSERT_EQ(validity.Check(p.results), Rejection::kNone);
    last = p.results[0];
    node.particles[0].state = p.results[0].end_state;
    node.q_reference_rad = u.q_target_rad;
  }
  EXPECT_TRUE(InGoal(last, s.config().goal)) << "dist(q) " << last.goal_distance_m;
  EXPECT_TRUE(BitwiseEqual(last.end_state, r.final_state));
  EXPECT_EQ(last.goal_distance_m, r.goal_distance_m);
}

TEST(OmplBridgeTest, SolveIsDeterministicPerSeed) {
  const Scenario& s = Peg();
  const Result a = SolveWithOmplEst(s, Config{5, 1, 0.0, 60, 1});
  const Result b = SolveWithOmplEst(s, Config{5, 1, 0.0, 60, 2});
  EXPECT_EQ(a.counters.iterations, b.counters.iterations);
  EXPECT_EQ(a.tree_states, b.tree_states);
  EXPECT_EQ(a.solved, b.solved);
  EXPECT_TRUE(BitwiseEqual(a.final_state, b.final_state));
  const Result c = SolveWithOmplEst(s, Config{6, 1, 0.0, 60, 1});
  EXPECT_FALSE(BitwiseEqual(a.final_state, c.final_state)) << "another seed, another tree";
}

TEST(OmplBridgeTest, CommandWritesALogOmplsReaderLoads) {
  const std::string log = rcap::testing::TempPath("ompl_bridge_test", "ompl.log");
  ShellResult r = Shell(std::string(RCAP_OMPL_EST_EXE) + " --seed 3 --trajectories 2 --max-iterations 40 --time-budget 0 "
                        "--threads 1 --benchmark-log " + log);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("solved by OMPL's EST"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(log + ".tmp"));
  r = Shell(std::string("/usr/bin/python3 ") + RCAP_SOURCE_DIR + "/tests/planner/apps/ompl_read_benchmark_log.py " + log);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("experiment peg_ompl_est 2 OMPL 1.5.2 3 "), std::string::npos) << r.output;
  int rows = 0;
  std::istringstream lines(r.output);
  for (std::string l; std::getline(lines, l);) rows += l.rfind("run control_EST ", 0) == 0;
  EXPECT_EQ(rows, 2) << r.output;
  // Bad input: the log path is a directory.
  r = Shell(std::string(RCAP_OMPL_EST_EXE) + " --max-iterations 5 --benchmark-log " +
            std::filesystem::path(log).parent_path().string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("--benchmark-log"), std::string::npos) << r.output;
  // No budget: both 0 is a usage error naming both options and the scenario's keys.
  r = Shell(std::string(RCAP_OMPL_EST_EXE) + " --max-iterations 0 --time-budget 0");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("no search budget"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("budget.max_iterations"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace rcap::ompl_bridge
