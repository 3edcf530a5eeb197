#include "planner/sim/particles.h"

#include <cmath>
#include <cstring>

#include <gtest/gtest.h>

#include "planner/sim/nominal_insertion.h"
#include "tests/support/peg_fixture.h"

namespace rcap {
namespace {

class ParticlesTest : public testing::MujocoTest {
 protected:
  Scenario scenario_ = LoadScenario("peg");
  Reference insertion_ = MakeNominalInsertion(scenario_, 0.02);
};

void ExpectBitwiseEqual(const PropagationResult& a, const PropagationResult& b, const std::string& what) {
  EXPECT_TRUE(BitwiseEqual(a.end_state, b.end_state)) << what;
  EXPECT_EQ(std::memcmp(&a.peak_torque_ratio, &b.peak_torque_ratio, sizeof(double)), 0) << what;
  EXPECT_EQ(std::memcmp(&a.max_penetration_m, &b.max_penetration_m, sizeof(double)), 0) << what;
  EXPECT_EQ(std::memcmp(&a.peak_contact_force_N, &b.peak_contact_force_N, sizeof(double)), 0) << what;
  EXPECT_EQ(std::memcmp(&a.goal_distance_m, &b.goal_distance_m, sizeof(double)), 0) << what;
  EXPECT_EQ(a.instability, b.instability) << what;
  EXPECT_EQ(a.steps, b.steps) << what;
}

TEST_F(ParticlesTest, SnapshotLayoutCoversTheState) {
  const mjModel& m = scenario_.model();
  const SimState b0 = InitialState(scenario_);
  EXPECT_EQ(SimState::Size(m), static_cast<size_t>(1 + m.nq + 3 * m.nv + m.na + m.nu + 6 * m.nbody + 7 * m.nmocap));
  EXPECT_EQ(b0.mj.size(), SimState::Size(m));
  EXPECT_EQ(b0.time_s(), 0.0);
  for (int i = 0; i < kArmDof; ++i) EXPECT_EQ(b0.mj[1 + i], scenario_.config().initial_q_rad[i]);
  UniqueMjModel other = LoadMjcfFile(std::string(RCAP_TEST_DATA_DIR) + "/robots/iiwa7/iiwa7.xml");
  UniqueMjData d = MakeData(*other);
  ImpedanceState c;
  ASSERT_NE(SimState::Size(*other), b0.mj.size());  // the bare arm has another payload
  EXPECT_THROW(b0.Restore(*other, d.get(), &c), std::invalid_argument);
}

TEST_F(ParticlesTest, RestoreAndResimulateIsBitwiseIdentical) {
  // Split the insertion (with contact) in two at an arbitrary step; the continuation from the
  // snapshot equals the uninterrupted run bit for bit, also in a fresh simulator.
  ModelParams p = scenario_.NominalParams();
  p.offset_x_m = 0.0007;
  p.friction = 0.8;
  const Particle start{InitialState(scenario_), p};
  Reference first = insertion_, second = insertion_;
  const size_t split = 617;
  first.points.resize(split);
  second.points.erase(second.points.begin(), second.points.begin() + split);

  ParticleSimulator a(scenario_);
  const PropagationResult whole = a.Simulate(start, insertion_);
  ASSERT_GT(whole.peak_contact_force_N, 0.0) << "the test needs contact";
  const PropagationResult head = a.Simulate(start, first);
  ParticleSimulator fresh(scenario_);
  const PropagationResult tail = fresh.Simulate(Particle{head.end_state, p}, second);
  EXPECT_TRUE(BitwiseEqual(whole.end_state, tail.end_state));
  // Re-running the same particle on a used simulator gives the same result again.
  ExpectBitwiseEqual(whole, a.Simulate(start, insertion_), "rerun");
}

// goal.hold: a particle that reached the goal holds the setpoint of that step; the plan's later
// moves no longer take it out. Open loop, the same plan pulls the part back out.
TEST_F(ParticlesTest, AHeldParticleStaysInTheGoalWhenThePlanMovesOn) {
  ScenarioConfig c = scenario_.config();
  c.goal.hold = true;
  const Scenario held(c);
  c.goal.hold = false;  // peg.ini holds by default
  const Scenario unheld(c);
  const double dt = scenario_.config().timestep_s;
  // The insertion, then back up to the start pose: the retreat pulls an unheld peg out.
  Reference plan = insertion_;
  plan.Append(MakeSegment(insertion_.points.back().q, scenario_.config().initial_q_rad, 2.0,
                          scenario_.config().joint_limits, dt));
  const Particle start{InitialState(scenario_), scenario_.NominalParams()};
  ParticleSimulator open_loop(unheld), holding(held);
  const PropagationResult inserted = open_loop.Simulate(start, insertion_);
  ASSERT_LT(inserted.goal_distance_m, scenario_.config().goal.threshold_m) << "the insertion must insert";
  EXPECT_FALSE(inserted.end_state.controller.holding);

  const PropagationResult out = open_loop.Simulate(start, plan);
  EXPECT_GT(out.goal_distance_m, 0.01) << "open loop, the retreat lifts the peg out of the hole";
  EXPECT_FALSE(out.end_state.controller.holding);
  const PropagationResult in = holding.Simulate(start, plan);
  EXPECT_LT(in.goal_distance_m, scenario_.config().goal.threshold_m);
  EXPECT_TRUE(in.end_state.controller.holding);
  // Both reached the goal at the same step: the runs are identical until the goal is sensed.
  EXPECT_EQ(in.first_goal_time_s, out.first_goal_time_s);
  // The held setpoint is the plan's reference at that step, i.e. on the way into the hole.
  const size_t k = static_cast<size_t>(std::llround(in.first_goal_time_s / dt));
  ASSERT_LT(k, insertion_.points.size());
  EXPECT_TRUE(in.end_state.controller.hold_q_rad.isApprox(plan.points[k].q, 0.0));

  // The hold travels with the particle's state: a plan split in two segments, the second started
  // from the first's end state, ends bitwise where the whole plan does.
  Reference head = plan, tail = plan;
  const size_t split = insertion_.points.size() + 100;
  head.points.resize(split);
  tail.points.erase(tail.points.begin(), tail.points.begin() + split);
  const PropagationResult first = holding.Simulate(start, head);
  ASSERT_TRUE(first.end_state.controller.holding);
  ParticleSimulator fresh(held);
  const PropagationResult second = fresh.Simulate(Particle{first.end_state, start.params}, tail);
  EXPECT_TRUE(BitwiseEqual(second.end_state, in.end_state));
  EXPECT_TRUE(std::isnan(second.first_goal_time_s) || second.first_goal_time_s >= first.end_state.time_s());

  // BitwiseEqual sees the hold state.
  SimState changed = in.end_state;
  changed.controller.holding = false;
  EXPECT_FALSE(BitwiseEqual(changed, in.end_state));
  changed = in.end_state;
  changed.controller.hold_q_rad[3] += 1e-12;
  EXPECT_FALSE(BitwiseEqual(changed, in.end_state));
}

// goal.end_when_held (peg.ini's default): a held execution is over once it has been held for the
// settle time. Until then it is the full simulation bit for bit; afterwards no step is simulated,
// the clock still runs to the reference's end, and a later reference leaves the state as it was.
TEST_F(ParticlesTest, AGoalHeldExecutionEndsOnceHeldForTheSettleTime) {
  ScenarioConfig c = scenario_.config();
  ASSERT_TRUE(c.goal.hold && c.goal.end_when_held) << "peg.ini's default";
  const Scenario ending(c);
  c.goal.end_when_held = false;
  const Scenario to_the_end(c);
  const double dt = scenario_.config().timestep_s;
  const int settle_steps = static_cast<int>(std::llround(scenario_.config().goal.settle_time_s / dt));
  const Reference plan = WithHold(insertion_, 5.0);
  const int n = static_cast<int>(plan.points.size());
  const Particle start{InitialState(scenario_), scenario_.NominalParams()};
  ParticleSimulator a(ending), b(to_the_end);
  const PropagationResult ended = a.Simulate(start, plan);
  const PropagationResult full = b.Simulate(start, plan);
  ASSERT_TRUE(full.end_state.controller.holding) << "the insertion must insert";
  EXPECT_EQ(full.steps, n);
  EXPECT_EQ(full.ended_steps, 0);
  EXPECT_EQ(ended.first_goal_time_s, full.first_goal_time_s);
  // Sensed at step k (held from k + 1), held for at least the settle time, and ended at the first
  // step after it at which the part is in the goal.
  const int k = static_cast<int>(std::llround(full.first_goal_time_s / dt));
  EXPECT_GE(ended.steps, k + 1 + settle_steps);
  EXPECT_TRUE(ended.end_state.controller.ended);
  EXPECT_EQ(ended.end_state.controller.held_steps, ended.steps - k - 1);
  EXPECT_EQ(ended.steps + ended.ended_steps, n);
  EXPECT_GT(ended.ended_steps, static_cast<int>(4.0 / dt)) << "most of the 5 s hold is not simulated";
  EXPECT_EQ(ended.end_state.time_s(), full.end_state.time_s()) << "the clock runs to the reference's end";
  EXPECT_FALSE(full.end_state.controller.ended);
  // Up to its end, the ended execution is the full one: the same state as the full simulation
  // stopped after the same number of steps (but for the clock).
  Reference head = plan;
  head.points.resize(static_cast<std::size_t>(ended.steps));
  const PropagationResult cut = b.Simulate(start, head);
  const mjModel& m = scenario_.model();
  EXPECT_EQ(std::memcmp(cut.end_state.mj.data() + 1, ended.end_state.mj.data() + 1, sizeof(double) * (m.nq + m.nv)), 0);
  EXPECT_EQ(ended.goal_distance_m, cut.goal_distance_m);
  EXPECT_EQ(ended.peak_contact_force_N, cut.peak_contact_force_N);
  EXPECT_LT(ended.goal_distance_m, scenario_.config().goal.threshold_m);

  // A later reference (the search's next segment) does not move an ended particle.
  Reference later = MakeSegment(insertion_.points.back().q, scenario_.config().initial_q_rad, 1.0,
                                scenario_.config().joint_limits, dt);
  const PropagationResult next = a.Simulate(Particle{ended.end_state, start.params}, later);
  EXPECT_EQ(next.steps, 0);
  EXPECT_EQ(next.ended_steps, static_cast<int>(later.points.size()));
  EXPECT_EQ(std::memcmp(next.end_state.mj.data() + 1, ended.end_state.mj.data() + 1,
                        sizeof(double) * (next.end_state.mj.size() - 1)), 0);
  EXPECT_NEAR(next.end_state.time_s(), ended.end_state.time_s() + later.duration_s(), 1e-9);
  EXPECT_EQ(next.first_goal_time_s, ended.end_state.time_s()) << "in the goal since the reference's start";
  EXPECT_EQ(next.goal_distance_m, ended.goal_distance_m);
  // Without end_when_held the same retreat is simulated (the hold keeps the part in).
  const PropagationResult moved = b.Simulate(Particle{full.end_state, start.params}, later);
  EXPECT_EQ(moved.steps, static_cast<int>(later.points.size()));

  // BitwiseEqual sees the held-step count and the end.
  SimState changed = ended.end_state;
  changed.controller.held_steps -= 1;
  EXPECT_FALSE(BitwiseEqual(changed, ended.end_state));
  changed = ended.end_state;
  changed.controller.ended = false;
  EXPECT_FALSE(BitwiseEqual(changed, ended.end_state));
}

TEST_F(ParticlesTest, OneAndTwoThreadsGiveBitwiseIdenticalResults) {
  const std::vector<Particle> set =
      MakeParticles(scenario_, DrawPlanningParams(scenario_, 7, 3, Uncertainty::kOffsetAndModel));
  ParticlePropagator one(scenario_, 1), two(scenario_, 2);
  ASSERT_EQ(two.threads(), 2);
  const std::vector<PropagationResult> r1 = one.Propagate(set, insertion_);
  const std::vector<PropagationResult> r2 = two.Propagate(set, insertion_);
  const std::vector<PropagationResult> r2again = two.Propagate(set, insertion_);
  ASSERT_EQ(r1.size(), set.size());
  for (size_t i = 0; i < set.size(); ++i) {
    ExpectBitwiseEqual(r1[i], r2[i], "particle " + std::to_string(i));
    ExpectBitwiseEqual(r2[i], r2again[i], "again " + std::to_string(i));
  }
  // The particles really differ (otherwise the comparison proves little).
  EXPECT_FALSE(BitwiseEqual(r1[0].end_state, r1[1].end_state));
}

TEST_F(ParticlesTest, DrawsFollowTheMethodsUncertainty) {
  const ScenarioConfig& c = scenario_.config();
  const auto est = DrawPlanningParams(scenario_, 1, 1, Uncertainty::kNominal);
  EXPECT_EQ(est[0].offset_x_m, 0.0);
  EXPECT_EQ(est[0].friction, c.friction.nominal);
  const auto best = DrawPlanningParams(scenario_, 50, 1, Uncertainty::kGraspOffset);
  const auto mbest = DrawPlanningParams(scenario_, 50, 1, Uncertainty::kOffsetAndModel);
  const auto mbest_more = DrawPlanningParams(scenario_, 80, 1, Uncertainty::kOffsetAndModel);
  for (size_t i = 0; i < best.size(); ++i) {
    EXPECT_EQ(best[i].friction, c.friction.nominal);
    EXPECT_GE(best[i].offset_x_m, c.grasp_offset.x_min_m);
    EXPECT_LE(best[i].offset_y_m, c.grasp_offset.y_max_m);
    EXPECT_EQ(best[i].offset_x_m, mbest[i].offset_x_m);  // same offset stream for both methods
    EXPECT_GE(mbest[i].friction, c.friction.plan_min);
    EXPECT_LE(mbest[i].friction, c.friction.plan_max);
    EXPECT_EQ(mbest[i].friction, mbest_more[i].friction);  // prefix-stable in N
  }
  const std::vector<Particle> set = MakeParticles(scenario_, mbest);
  for (const Particle& p : set) EXPECT_TRUE(BitwiseEqual(p.state, set[0].state));  // shared b0
}

TEST_F(ParticlesTest, InstabilityIsAnOutcomeNotACrash) {
  // A reference that demands a huge acceleration feed-forward drives the state non-finite.
  Reference wild = MakeHold(scenario_.config().initial_q_rad, 0.05, scenario_.model().opt.timestep);
  for (ReferencePoint& p : wild.points) p.qdd.setConstant(NAN);
  testing::MujocoWarningGuard::ExpectWarning("QACC");
  ParticleSimulator sim(scenario_);
  const PropagationResult r = sim.Simulate(Particle{InitialState(scenario_), scenario_.NominalParams()}, wild);
  EXPECT_FALSE(r.stable());
  EXPECT_NE(r.instability & kNonFinite, 0u);
  EXPECT_EQ(r.steps, 1);
}

}  // namespace
}  // namespace rcap
