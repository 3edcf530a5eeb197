#include "planner/sim/scenario_report.h"

#include <cmath>

#include <cstdio>
#include <sstream>

namespace rcap {
namespace {

std::string Fmt(const char* format, double a, double b, double c, double d, double e) {
  char buf[160];
  std::snprintf(buf, sizeof(buf), format, a, b, c, d, e);
  return buf;
}

std::string Range(const char* name, const char* unit, const ParameterRange& r) {
  return std::string(name) + " " +
         Fmt("%g [plan %g..%g, eval %g..%g]", r.nominal, r.plan_min, r.plan_max, r.eval_min, r.eval_max) + unit;
}

std::string Offset(const GraspOffsetBounds& g) {
  char buf[96];
  std::snprintf(buf, sizeof(buf), "offset x %+.1f..%+.1f mm, y %+.1f..%+.1f mm", 1e3 * g.x_min_m, 1e3 * g.x_max_m,
                1e3 * g.y_min_m, 1e3 * g.y_max_m);
  return buf;
}

}  // namespace

std::string FormatScenarioTable(const std::vector<const Scenario*>& scenarios) {
  std::ostringstream out;
  char line[256];
  std::snprintf(line, sizeof(line), "%-10s %9s %10s %10s %9s  %s\n", "scenario", "robot DoF", "object DoF",
                "actuation", "state dim", "parameters: nominal [planning, evaluation]");
  out << line;
  for (const Scenario* s : scenarios) {
    const ScenarioConfig& c = s->config();
    std::snprintf(line, sizeof(line), "%-10s %9d %10d %10d %9d  ", c.name.c_str(), s->robot_dof(), s->object_dof(),
                  s->actuation_dim(), s->state_dim());
    out << line << Offset(c.grasp_offset) << "\n";
    const std::string indent(54, ' ');
    out << indent << Range("friction", "", c.friction) << "\n";
    if (c.stiffness_Nm_per_rad) out << indent << Range("stiffness", " Nm/rad", *c.stiffness_Nm_per_rad) << "\n";
    if (c.damping_Nms_per_rad) out << indent << Range("damping", " Nms/rad", *c.damping_Nms_per_rad) << "\n";
  }
  return out.str();
}

std::string DescribeScenario(const Scenario& s) {
  const ScenarioConfig& c = s.config();
  const mjModel& m = s.model();
  std::ostringstream out;
  out << c.ini_path << ": OK\n"
      << "  name        " << c.name << " - " << c.description << "\n"
      << "  model       " << c.mjcf_path << " (nq " << m.nq << ", nv " << m.nv << ", ngeom " << m.ngeom
      << ", dt " << m.opt.timestep << " s)\n"
      << "  dimensions  robot " << s.robot_dof() << ", object " << s.object_dof() << ", actuation "
      << s.actuation_dim() << ", state " << s.state_dim() << "\n"
      << "  part        " << c.part_body << " (" << s.part_geoms().size() << " geoms, " << s.part_joints().size()
      << " joints), tip site " << c.tip_site << "\n"
      << "  goal        site " << c.goal.site << ", d* " << c.goal.threshold_m << " m, gamma " << c.goal.gamma
      << ", settle " << c.goal.settle_time_s << " s\n"
      << "  validity    torque ratio <= " << c.validity.torque_ratio_max << ", penetration <= "
      << c.validity.penetration_max_m << " m, contact force <= " << c.validity.contact_force_max_N << " N\n"
      << "  " << Offset(c.grasp_offset) << "\n"
      << "  " << Range("friction", "", c.friction) << "\n";
  if (c.stiffness_Nm_per_rad) out << "  " << Range("stiffness", " Nm/rad", *c.stiffness_Nm_per_rad) << "\n";
  if (c.damping_Nms_per_rad) out << "  " << Range("damping", " Nms/rad", *c.damping_Nms_per_rad) << "\n";
  double total = 0.0;
  for (const MoveConfig& mv : c.sampler.moves) total += mv.weight;
  out << "  moves      ";
  for (const MoveConfig& mv : c.sampler.moves) {
    out << " " << mv.name << " (" << MoveTypeName(mv.type) << ") " << std::round(1000.0 * mv.weight / total) / 10.0 << " %";
    if (&mv != &c.sampler.moves.back()) out << ",";
  }
  out << "\n  belief      " << c.belief.particles << " particles, design " << DesignName(c.belief.design) << ", scale " << DrawScaleName(c.belief.scale) << "\n";
  const ValidationConfig& v = c.validation;
  if (v.particles > 0) {
    out << "  validation  " << v.particles << " particles (" << DrawScaleName(v.scale.value_or(c.belief.scale))
        << "), bar " << v.bar << ", " << v.rounds << " rounds adding " << v.add << "\n";
  } else {
    out << "  validation  off\n";
  }
  out << "  estimate    " << (v.estimate_particles > 0 ? std::to_string(v.estimate_particles) + " held-out executions" : "off")
      << "\n  shorten     "
      << (c.shorten.checks > 0 ? std::to_string(c.shorten.checks) + " checks, " + std::to_string(c.shorten.particles) +
                                     " check particles"
                               : "off")
      << "\n  budget      ";
  if (c.budget.max_iterations > 0) out << c.budget.max_iterations << " iterations";
  if (c.budget.max_iterations > 0 && c.budget.time_s > 0) out << ", ";
  if (c.budget.time_s > 0) out << c.budget.time_s << " s";
  out << " per trajectory\n";
  return out.str();
}

}  // namespace rcap
