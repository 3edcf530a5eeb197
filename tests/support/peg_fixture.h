#pragma once
// Helpers shared by the PEG physics tests.
#include <gtest/gtest.h>

#include "planner/sim/belief.h"
#include "planner/sim/ik.h"
#include "planner/sim/particles.h"
#include "planner/sim/scenario.h"
#include "tests/support/mujoco_guard.h"

namespace rcap::testing {

/// World position of a site at the start pose (fixture sites are static).
inline Eigen::Vector3d SitePosition(const Scenario& s, const char* site) {
  return SitePoseAt(s.model(), RequireId(s.model(), mjOBJ_SITE, site, "site"), s.config().initial_q_rad).position_m;
}

/// Joint configuration that puts the nominal tip at `tip` with the start pose's orientation.
inline Vector7 TipAt(const Scenario& s, const Eigen::Vector3d& tip) {
  IkSolver ik(s.model(), s.tip_site());
  Pose pose = ik.Forward(s.config().initial_q_rad);
  pose.position_m = tip;
  const IkResult r = ik.Solve(pose, s.config().initial_q_rad);
  EXPECT_TRUE(r.converged) << "IK error " << r.position_error_m;
  return r.q;
}

/// A particle at rest at configuration q (other fields as b0).
inline Particle ParticleAt(const Scenario& s, const Vector7& q, const ModelParams& p) {
  const mjModel& m = s.model();
  UniqueMjData d = MakeData(m);
  ImpedanceState c;
  InitialState(s).Restore(m, d.get(), &c);
  std::copy(q.data(), q.data() + kArmDof, d->qpos);
  Particle particle{SimState{}, p};
  particle.state.Capture(m, *d, c);
  return particle;
}

/// Simulates one particle with parameters `p` from b0 through `ref` and returns its final goal
/// distance, failing the test if the run is unstable or a contact force reaches the validity limit.
inline double ValidGoalDistance(const Scenario& s, const Reference& ref, const ModelParams& p) {
  ParticleSimulator sim(s);
  const PropagationResult r = sim.Simulate(Particle{InitialState(s), p}, ref);
  EXPECT_TRUE(r.stable());
  EXPECT_LT(r.peak_contact_force_N, s.config().validity.contact_force_max_N);
  return r.goal_distance_m;
}

/// Tip position of a particle's end state (with that particle's grasp offset).
inline Eigen::Vector3d EndTip(const Scenario& s, const PropagationResult& r, const ModelParams& p) {
  UniqueMjModel m = CopyModel(s.model());
  s.ApplyParams(p, m.get());
  UniqueMjData d = MakeData(*m);
  ImpedanceState c;
  r.end_state.Restore(*m, d.get(), &c);
  mj_kinematics(m.get(), d.get());
  const int id = s.tip_site();
  return Eigen::Vector3d(d->site_xpos[3 * id], d->site_xpos[3 * id + 1], d->site_xpos[3 * id + 2]);
}

/// Sum of the normal forces of every active contact in `d`.
inline double TotalNormalForce(const mjModel& m, const mjData& d) {
  double normal = 0.0;
  for (int i = 0; i < d.ncon; ++i) {
    mjtNum f[6];
    mj_contactForce(&m, &d, i, f);
    normal += f[0];
  }
  return normal;
}

/// Sets the external force (world frame, N) on `body` in a particle's snapshot: xfrc_applied lives
/// after time, qpos, three nv blocks, act and ctrl.
inline void SetExternalForce(const mjModel& m, int body, const Eigen::Vector3d& force_N, Particle* p) {
  const size_t xfrc = 1 + m.nq + 3 * m.nv + m.na + m.nu;
  for (int i = 0; i < 3; ++i) p->state.mj[xfrc + 6 * body + i] = force_N[i];
}

}  // namespace rcap::testing
