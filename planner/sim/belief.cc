#include "planner/sim/belief.h"

#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "planner/base/random.h"
#include "planner/sim/assess.h"

namespace rcap {
namespace {

double Draw(const CounterRng& rng, std::uint64_t i, std::uint64_t slot, double lo, double hi, DrawScale scale) {
  return scale == DrawScale::kLogUniform ? rng.LogUniform(i, slot, lo, hi) : rng.Uniform(i, slot, lo, hi);
}

}  // namespace

std::vector<ModelParams> DrawPlanningParams(const Scenario& scenario, int n, std::uint64_t seed,
                                            Uncertainty uncertainty, DrawScale scale, std::uint64_t stream) {
  if (n < 1) throw std::invalid_argument("particle count must be >= 1");
  const ScenarioConfig& c = scenario.config();
  const CounterRng rng(seed, stream);
  std::vector<ModelParams> out(n, scenario.NominalParams());
  if (uncertainty == Uncertainty::kNominal) return out;
  for (int i = 0; i < n; ++i) {
    ModelParams& p = out[i];
    // Slots are fixed per parameter so adding a parameter never shifts another's draws.
    p.offset_x_m = rng.Uniform(i, 0, c.grasp_offset.x_min_m, c.grasp_offset.x_max_m);
    p.offset_y_m = rng.Uniform(i, 1, c.grasp_offset.y_min_m, c.grasp_offset.y_max_m);
    if (uncertainty != Uncertainty::kOffsetAndModel) continue;
    p.friction = Draw(rng, i, 2, c.friction.plan_min, c.friction.plan_max, scale);
    if (c.stiffness_Nm_per_rad) {
      p.stiffness_Nm_per_rad = Draw(rng, i, 3, c.stiffness_Nm_per_rad->plan_min, c.stiffness_Nm_per_rad->plan_max, scale);
      p.damping_Nms_per_rad = Draw(rng, i, 4, c.damping_Nms_per_rad->plan_min, c.damping_Nms_per_rad->plan_max, scale);
    }
  }
  return out;
}

std::vector<Particle> MakeParticles(const Scenario& scenario, const std::vector<ModelParams>& params) {
  const SimState b0 = InitialState(scenario);
  std::vector<Particle> particles;
  particles.reserve(params.size());
  for (const ModelParams& p : params) particles.push_back(Particle{b0, p});
  return particles;
}

std::string InstabilityName(std::uint32_t flags) {
  if (flags == kStable) return "stable";
  std::string s;
  auto add = [&](std::uint32_t bit, const char* name) {
    if (flags & bit) s += (s.empty() ? "" : "|") + std::string(name);
  };
  add(kNonFinite, "nonfinite");
  add(kBadAcceleration, "bad_qacc");
  add(kContactFull, "contact_full");
  add(kConstraintFull, "constraint_full");
  return s;
}

std::string FormatOutcomesCsv(const Scenario& scenario, const std::vector<Particle>& particles,
                              const std::vector<PropagationResult>& results) {
  std::ostringstream out;
  out << "# units: offsets m, friction 1, stiffness Nm/rad, damping Nms/rad, distance m, torque ratio 1 "
         "(|tau|/tau_max), penetration m, force N, time s\n";
  out << "particle,offset_x_m,offset_y_m,friction,stiffness_Nm_per_rad,damping_Nms_per_rad,in_goal,"
         "goal_distance_m,first_goal_time_s,peak_torque_ratio,max_penetration_m,peak_contact_force_N,instability\n";
  char line[512];
  for (size_t i = 0; i < particles.size(); ++i) {
    const ModelParams& p = particles[i].params;
    const PropagationResult& r = results[i];
    std::snprintf(line, sizeof(line), "%zu,%.6g,%.6g,%.6g,%.6g,%.6g,%d,%.6g,%.6g,%.6g,%.6g,%.6g,%s\n", i,
                  p.offset_x_m, p.offset_y_m, p.friction, p.stiffness_Nm_per_rad, p.damping_Nms_per_rad,
                  InGoal(r, scenario.config().goal) ? 1 : 0, r.goal_distance_m,
                  r.first_goal_time_s, r.peak_torque_ratio, r.max_penetration_m, r.peak_contact_force_N,
                  InstabilityName(r.instability).c_str());
    out << line;
  }
  return out.str();
}

}  // namespace rcap
