// rcap-probe (dev tool): runs a scripted sequence of Cartesian tip targets on a fixed grid of 144
// particles (grasp offsets -2..2 mm in x and y times friction 0.0625, 0.5, 1.5, 4) and prints, per
// waypoint, how many are in the goal and below the entry surface (BELOW=mm above the goal site,
// default 19.8: PEG's rim), then the particles not in the goal.
//   usage: rcap-probe [SCENARIO] [-v] < script     (TRACE="i j ..." prints those particles per waypoint;
//   PARTICLES="ox oy mu, ..." (mm, mm, friction) replaces the grid)
// Script lines: x y z (mm, goal-site frame) rx ry rz (rad, rotation vector applied to the start
// orientation) duration (s) [press force (N): the target is a contact pose pressed with a pure force,
// rcap::PressTarget]; each is one rest-to-rest segment from the previous target.
#include <Eigen/Geometry>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "planner/base/cli.h"
#include "planner/base/reference.h"
#include "planner/sim/belief.h"
#include "planner/sim/ik.h"
#include "planner/sim/particles.h"
#include "planner/sim/scenario.h"
using namespace rcap;
int main(int argc, char** argv) {
  return rcap::cli::Run(
      "rcap-probe", argc, argv,
      [&]() -> int {
        rcap::InstallMujocoHandlers();
        const std::string scen = argc > 1 ? argv[1] : "peg";
        const bool verbose = argc > 2 && std::string(argv[2]) == "-v";
        Scenario s = LoadScenario(scen);
        std::vector<double> offs = {-2, -1.2, -0.15, 0.15, 1.2, 2};
        std::vector<double> fric = {0.0625, 0.5, 1.5, 4};
        std::vector<ModelParams> params;
        auto add = [&](double ox_mm, double oy_mm, double mu) {
          ModelParams p;
          p.offset_x_m = ox_mm * 1e-3;
          p.offset_y_m = oy_mm * 1e-3;
          p.friction = mu;
          params.push_back(p);
        };
        if (const char* list = std::getenv("PARTICLES")) {  // "ox oy mu, ox oy mu, ..." (mm, mm, -)
          std::string spec(list);
          for (char& ch : spec)
            if (ch == ',') ch = ' ';
          std::istringstream ps(spec);
          double ox, oy, f;
          while (ps >> ox >> oy >> f) add(ox, oy, f);
        } else {
          for (double ox : offs)
            for (double oy : offs)
              for (double f : fric) add(ox, oy, f);
        }
        std::vector<Particle> parts = MakeParticles(s, params);
        IkSolver ik(s.model(), s.tip_site());
        const Pose goal = SitePoseAt(s.model(), s.goal_site(), s.config().initial_q_rad);
        const Eigen::Matrix3d R0 = ik.Forward(s.config().initial_q_rad).rotation;
        Vector7 q = s.config().initial_q_rad;
        ParticlePropagator prop(s, 0);
        std::string line;
        int wp = 0;
        std::vector<int> trace;
        if (const char* t = std::getenv("TRACE")) {
          std::istringstream ts(t);
          int i;
          while (ts >> i) trace.push_back(i);
        }
        std::vector<PropagationResult> res;
        const double below_mm = std::getenv("BELOW") ? std::atof(std::getenv("BELOW")) : 19.8;
        while (std::getline(std::cin, line)) {
          if (line.empty() || line[0] == '#') continue;
          std::istringstream in(line);
          double x, y, z, rx, ry, rz, dur;
          if (!(in >> x >> y >> z >> rx >> ry >> rz >> dur)) continue;
          double press_N = 0;  // optional 8th field: press with this force (N) along -z at the target
          in >> press_N;
          Eigen::Vector3d rv(rx, ry, rz);
          Pose t;
          t.position_m = goal.position_m + goal.rotation * Eigen::Vector3d(x, y, z) * 1e-3;
          const double a = rv.norm();
          t.rotation = (a > 0 ? Eigen::AngleAxisd(a, rv / a).toRotationMatrix() : Eigen::Matrix3d::Identity()) * R0;
          IkResult r = ik.Solve(t, q);
          if (!r.converged) {
            std::printf("IK failed at waypoint %d\n", wp);
            return 1;
          }
          Vector7 qd = r.q;
          if (press_N > 0)
            qd = PressTarget(ik, r.q, -press_N * goal.rotation.col(2), s.config().controller.stiffness_Nm_per_rad);
          Reference ref = MakeSegment(q, qd, dur, s.config().joint_limits, s.model().opt.timestep);
          q = qd;
          res = prop.Propagate(parts, ref);
          int in_goal = 0, invalid = 0, below = 0;
          for (size_t i = 0; i < parts.size(); ++i) {
            parts[i].state = res[i].end_state;
            // "below": the tip lower than BELOW mm above the goal site (default: 0.2 mm under PEG's rim).
            below += (goal.rotation.transpose() * (res[i].tip_position_m - goal.position_m)).z() < below_mm * 1e-3;
            in_goal += res[i].stable() && s.config().goal.threshold_m > res[i].goal_distance_m;
            invalid += !res[i].stable() || res[i].peak_contact_force_N > s.config().validity.contact_force_max_N ||
                       res[i].max_penetration_m > s.config().validity.penetration_max_m || res[i].peak_torque_ratio > 1;
          }
          std::printf("wp %d (%.1f %.1f %.1f | %.2f %.2f %.2f | %.1fs): in goal %d/%zu, below rim %d, invalid %d\n", wp,
                      x, y, z, rx, ry, rz, dur, in_goal, parts.size(), below, invalid);
          for (int ti : trace) {
            const Eigen::Vector3d rel = goal.rotation.transpose() * (res[ti].tip_position_m - goal.position_m) * 1e3;
            std::printf("   p%d (%.1f,%.1f,mu %.2f): tip %.2f %.2f %.2f F %.0f\n", ti, params[ti].offset_x_m * 1e3,
                        params[ti].offset_y_m * 1e3, params[ti].friction, rel.x(), rel.y(), rel.z(),
                        res[ti].peak_contact_force_N);
          }
          ++wp;
        }
        // Per-particle table.
        std::printf("final: offx offy  mu : dist_mm  depth_mm(tip z - goal)  lat  force\n");
        for (size_t i = 0; i < parts.size(); ++i) {
          const Eigen::Vector3d rel = goal.rotation.transpose() * (res[i].tip_position_m - goal.position_m) * 1e3;
          const bool ok = res[i].goal_distance_m < s.config().goal.threshold_m;
          if (verbose || !ok)
            std::printf("%5.1f %5.1f %6.4f : %s %6.2f  z %6.2f  xy %5.2f %5.2f  F %.0f pen %.2f\n",
                        params[i].offset_x_m * 1e3, params[i].offset_y_m * 1e3, params[i].friction, ok ? "IN " : "out",
                        res[i].goal_distance_m * 1e3, rel.z(), rel.x(), rel.y(), res[i].peak_contact_force_N,
                        res[i].max_penetration_m * 1e3);
        }
        return 0;
      },
      mj_versionString());
}
