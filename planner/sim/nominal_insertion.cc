#include "planner/sim/nominal_insertion.h"

#include <stdexcept>

namespace rcap {

Reference MakeNominalInsertion(const Scenario& scenario, double entry_height_m,
                               const NominalInsertionConfig& config) {
  const mjModel& m = scenario.model();
  IkSolver ik(m, scenario.tip_site());
  const Vector7 q0 = scenario.config().initial_q_rad;
  const Pose start = ik.Forward(q0);

  const Pose goal_pose = SitePoseAt(m, scenario.goal_site(), q0);  // a static fixture site
  const Eigen::Vector3d goal = goal_pose.position_m;
  const Eigen::Vector3d axis = goal_pose.rotation.col(2);

  const double dt = m.opt.timestep;
  const JointMotionLimits& limits = scenario.config().joint_limits;
  Reference ref;
  ref.dt_s = dt;
  Vector7 q = q0;
  Eigen::Vector3d tip = start.position_m;
  auto move_to = [&](const Eigen::Vector3d& target, double speed) {
    Pose pose = start;
    pose.position_m = target;
    const IkResult r = ik.Solve(pose, q);
    if (!r.converged) throw std::runtime_error("nominal insertion: IK did not converge");
    ref.Append(MakeSegment(q, r.q, (target - tip).norm() / speed, limits, dt));
    q = r.q;
    tip = target;
  };
  move_to(goal + axis * (entry_height_m + config.approach_height_m), config.approach_speed_m_per_s);
  move_to(goal - axis * config.press_depth_m, config.insertion_speed_m_per_s);
  ref.Append(MakeHold(q, config.hold_s, dt));
  return ref;
}

}  // namespace rcap
