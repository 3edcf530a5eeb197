#include "planner/sim/belief.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "planner/base/model_params.h"
#include "planner/base/random.h"
#include "planner/sim/assess.h"

namespace rcap {
namespace {

double Draw(const CounterRng& rng, std::uint64_t i, std::uint64_t slot, double lo, double hi, DrawScale scale) {
  switch (scale) {
    case DrawScale::kUniform: return rng.Uniform(i, slot, lo, hi);
    case DrawScale::kLogUniform: return rng.LogUniform(i, slot, lo, hi);
    case DrawScale::kMixed: break;
  }
  return DrawQuantile(scale, lo, hi, rng.Uniform01(i, slot));  // one draw per slot, as the others
}

// The design's key: apart from the random draws' (seed, stream).
constexpr std::uint64_t kDesignTag = 0x6c68730000000000ULL;  // "lhs"
constexpr int kDesignCandidates = 64;

// One varied dimension of a design: its interval and the scale of its lattice quantiles.
struct Dimension {
  double lo, hi;
  DrawScale scale;
  double (*get)(const ModelParams&);
  void (*set)(ModelParams&, double);
};

// The varied dimensions of `uncertainty`'s planning box: offset x and y (uniform); for kOffsetAndModel
// friction, and stiffness and damping of an elastic part, at `scale`.
std::vector<Dimension> PlanningDimensions(const ScenarioConfig& c, Uncertainty uncertainty, DrawScale scale) {
  std::vector<Dimension> dims;
  if (uncertainty == Uncertainty::kNominal) return dims;
  dims.push_back({c.grasp_offset.x_min_m, c.grasp_offset.x_max_m, DrawScale::kUniform,
                  [](const ModelParams& p) { return p.offset_x_m; }, [](ModelParams& p, double v) { p.offset_x_m = v; }});
  dims.push_back({c.grasp_offset.y_min_m, c.grasp_offset.y_max_m, DrawScale::kUniform,
                  [](const ModelParams& p) { return p.offset_y_m; }, [](ModelParams& p, double v) { p.offset_y_m = v; }});
  if (uncertainty != Uncertainty::kOffsetAndModel) return dims;
  dims.push_back({c.friction.plan_min, c.friction.plan_max, scale, [](const ModelParams& p) { return p.friction; },
                  [](ModelParams& p, double v) { p.friction = v; }});
  if (c.stiffness_Nm_per_rad) {
    dims.push_back({c.stiffness_Nm_per_rad->plan_min, c.stiffness_Nm_per_rad->plan_max, scale,
                    [](const ModelParams& p) { return p.stiffness_Nm_per_rad; },
                    [](ModelParams& p, double v) { p.stiffness_Nm_per_rad = v; }});
    dims.push_back({c.damping_Nms_per_rad->plan_min, c.damping_Nms_per_rad->plan_max, scale,
                    [](const ModelParams& p) { return p.damping_Nms_per_rad; },
                    [](ModelParams& p, double v) { p.damping_Nms_per_rad = v; }});
  }
  return dims;
}

}  // namespace

std::vector<double> PlanningBoxCoordinates(const Scenario& scenario, Uncertainty uncertainty, const ModelParams& p) {
  std::vector<double> out;
  // Model parameters on the evaluation's log2 scale, offsets linear; a point interval is no dimension.
  for (const Dimension& dim : PlanningDimensions(scenario.config(), uncertainty, DrawScale::kLogUniform)) {
    if (!(dim.hi > dim.lo)) continue;
    const double v = dim.get(p);
    out.push_back(dim.scale == DrawScale::kUniform ? (v - dim.lo) / (dim.hi - dim.lo)
                                                   : std::log2(v / dim.lo) / std::log2(dim.hi / dim.lo));
  }
  return out;
}

std::vector<int> FarthestFirst(const Scenario& scenario, Uncertainty uncertainty, const std::vector<ModelParams>& belief,
                               const std::vector<ModelParams>& candidates) {
  auto coords = [&](const std::vector<ModelParams>& ps) {
    std::vector<std::vector<double>> out;
    for (const ModelParams& p : ps) out.push_back(PlanningBoxCoordinates(scenario, uncertainty, p));
    return out;
  };
  const std::vector<std::vector<double>> from = coords(belief), cand = coords(candidates);
  auto dist2 = [](const std::vector<double>& a, const std::vector<double>& b) {
    double d = 0.0;
    for (std::size_t k = 0; k < a.size(); ++k) d += (a[k] - b[k]) * (a[k] - b[k]);
    return d;
  };
  // nearest[i]: candidate i's squared distance to the belief and the candidates chosen so far.
  std::vector<double> nearest(cand.size(), INFINITY);
  for (std::size_t i = 0; i < cand.size(); ++i) {
    for (const std::vector<double>& b : from) nearest[i] = std::min(nearest[i], dist2(cand[i], b));
  }
  std::vector<int> order;
  std::vector<bool> taken(cand.size(), false);
  while (order.size() < cand.size()) {
    int best = -1;
    for (std::size_t i = 0; i < cand.size(); ++i) {
      if (!taken[i] && (best < 0 || nearest[i] > nearest[static_cast<std::size_t>(best)])) best = static_cast<int>(i);
    }
    taken[static_cast<std::size_t>(best)] = true;
    order.push_back(best);
    for (std::size_t i = 0; i < cand.size(); ++i) {
      nearest[i] = std::min(nearest[i], dist2(cand[i], cand[static_cast<std::size_t>(best)]));
    }
  }
  return order;
}

std::vector<int> NearestAndNovelAlternating(const Scenario& scenario, Uncertainty uncertainty,
                                            const std::vector<ModelParams>& belief,
                                            const std::vector<ModelParams>& candidates) {
  std::vector<int> order;
  std::vector<bool> taken(candidates.size(), false);
  std::vector<ModelParams> covered = belief;
  while (order.size() < candidates.size()) {
    std::vector<int> open;  // candidates not taken yet, in input (nearest-first) order
    for (std::size_t i = 0; i < candidates.size(); ++i) {
      if (!taken[i]) open.push_back(static_cast<int>(i));
    }
    int next = open.front();
    if (order.size() % 2 == 1) {
      std::vector<ModelParams> rest;
      for (int i : open) rest.push_back(candidates[static_cast<std::size_t>(i)]);
      next = open[static_cast<std::size_t>(FarthestFirst(scenario, uncertainty, covered, rest).front())];
    }
    taken[static_cast<std::size_t>(next)] = true;
    covered.push_back(candidates[static_cast<std::size_t>(next)]);
    order.push_back(next);
  }
  return order;
}

double DrawQuantile(DrawScale scale, double lo, double hi, double u) {
  if (!(u >= 0.0 && u <= 1.0)) throw std::invalid_argument("DrawQuantile: u must be in [0, 1]");
  if (scale != DrawScale::kUniform && !(lo > 0.0 && lo <= hi)) {
    throw std::invalid_argument("DrawQuantile: a log2 scale needs 0 < lo <= hi");
  }
  if (u == 0.0) return lo;  // the ends exactly, whatever the rounding
  if (u == 1.0) return hi;
  if (scale == DrawScale::kUniform) return lo + u * (hi - lo);
  if (scale == DrawScale::kLogUniform) return std::exp2(std::log2(lo) + u * (std::log2(hi) - std::log2(lo)));
  if (lo == hi) return lo;
  // F is increasing from 0 at lo to 1 at hi: bisect until the bracket cannot shrink (at most 200
  // halvings: to the last bit whenever hi/lo < 2^100, as every scenario's intervals are).
  const double log_span = std::log(hi / lo);
  auto cdf = [&](double x) { return 0.5 * (x - lo) / (hi - lo) + 0.5 * std::log(x / lo) / log_span; };
  double a = lo, b = hi;
  for (int k = 0; k < 200; ++k) {
    const double m = 0.5 * (a + b);
    if (m <= a || m >= b) break;
    (cdf(m) < u ? a : b) = m;
  }
  return 0.5 * (a + b);
}

ModelParams PlanningParams(const Scenario& scenario, Uncertainty uncertainty, DrawScale scale, const CounterRng& rng,
                           std::uint64_t i) {
  const ScenarioConfig& c = scenario.config();
  ModelParams p = scenario.NominalParams();
  if (uncertainty == Uncertainty::kNominal) return p;
  p.offset_x_m = rng.Uniform(i, kSlotOffsetX, c.grasp_offset.x_min_m, c.grasp_offset.x_max_m);
  p.offset_y_m = rng.Uniform(i, kSlotOffsetY, c.grasp_offset.y_min_m, c.grasp_offset.y_max_m);
  if (uncertainty != Uncertainty::kOffsetAndModel) return p;
  p.friction = Draw(rng, i, kSlotFriction, c.friction.plan_min, c.friction.plan_max, scale);
  if (c.stiffness_Nm_per_rad) {
    p.stiffness_Nm_per_rad =
        Draw(rng, i, kSlotStiffness, c.stiffness_Nm_per_rad->plan_min, c.stiffness_Nm_per_rad->plan_max, scale);
    p.damping_Nms_per_rad =
        Draw(rng, i, kSlotDamping, c.damping_Nms_per_rad->plan_min, c.damping_Nms_per_rad->plan_max, scale);
  }
  return p;
}

std::vector<ModelParams> DrawPlanningParams(const Scenario& scenario, int n, std::uint64_t seed,
                                            Uncertainty uncertainty, DrawScale scale, std::uint64_t stream) {
  if (n < 1) throw std::invalid_argument("particle count must be >= 1");
  const CounterRng rng(seed, stream);
  std::vector<ModelParams> out;
  for (int i = 0; i < n; ++i) out.push_back(PlanningParams(scenario, uncertainty, scale, rng, i));
  return out;
}

std::vector<ModelParams> DesignPlanningParams(const Scenario& scenario, int n, std::uint64_t seed,
                                              Uncertainty uncertainty, DrawScale scale, std::uint64_t stream,
                                              Design design) {
  if (design == Design::kRandom) return DrawPlanningParams(scenario, n, seed, uncertainty, scale, stream);
  if (n < 1) throw std::invalid_argument("particle count must be >= 1");
  std::vector<ModelParams> out(n, scenario.NominalParams());
  if (uncertainty == Uncertainty::kNominal) return out;
  const ScenarioConfig& c = scenario.config();
  const std::vector<Dimension> dims = PlanningDimensions(c, uncertainty, scale);
  const std::size_t d = dims.size();
  // Candidate c's permutations: level[k][i] is the lattice index of point i in dimension k.
  const CounterRng rng(seed, stream ^ kDesignTag);
  std::vector<std::vector<int>> best;
  double best_score = -1.0;
  for (int cand = 0; cand < (n > 1 ? kDesignCandidates : 1); ++cand) {
    std::vector<std::vector<int>> level(d, std::vector<int>(n));
    for (std::size_t k = 0; k < d; ++k) {
      for (int i = 0; i < n; ++i) level[k][i] = i;
      for (int i = n - 1; i > 0; --i) {  // Fisher-Yates, one draw per swap
        const double u = rng.Uniform01(static_cast<std::uint64_t>(cand) * d + k, static_cast<std::uint64_t>(i));
        const int j = std::min(i, static_cast<int>(u * (i + 1)));
        std::swap(level[k][i], level[k][j]);
      }
    }
    double score = n > 1 ? INFINITY : 0.0;
    for (int a = 0; a < n; ++a) {
      for (int b = a + 1; b < n; ++b) {
        double dist2 = 0.0;
        for (std::size_t k = 0; k < d; ++k) {
          const double du = static_cast<double>(level[k][a] - level[k][b]) / (n - 1);
          dist2 += du * du;
        }
        score = std::min(score, dist2);
      }
    }
    if (score > best_score) {
      best_score = score;
      best = std::move(level);
    }
  }
  for (std::size_t k = 0; k < d; ++k) {
    const Dimension& dim = dims[k];
    for (int i = 0; i < n; ++i) {
      const double u = n > 1 ? static_cast<double>(best[k][i]) / (n - 1) : 0.5;
      dim.set(out[i], DrawQuantile(dim.scale, dim.lo, dim.hi, u));
    }
  }
  return out;
}

std::string VarySpec::Name() const {
  if (friction && stiffness && damping) return "all";
  std::string s;
  for (auto [on, name] : {std::pair{friction, "friction"}, {stiffness, "stiffness"}, {damping, "damping"}}) {
    if (on) s += (s.empty() ? "" : ",") + std::string(name);
  }
  return s.empty() ? "none" : s;
}

VarySpec ParseVary(const std::string& text, const Scenario& scenario) {
  VarySpec v;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    if (item == "all") {
      v.friction = true;
      v.stiffness = v.damping = scenario.elastic();
    } else if (item == "friction") {
      v.friction = true;
    } else if (item == "stiffness" || item == "damping") {
      if (!scenario.elastic()) {
        throw std::invalid_argument("--vary " + item + ": scenario '" + scenario.name() + "' has a rigid part");
      }
      (item == "stiffness" ? v.stiffness : v.damping) = true;
    } else if (item != "none") {
      throw std::invalid_argument("--vary: unknown parameter '" + item + "' (friction, stiffness, damping, all, none)");
    }
  }
  return v;
}

VarySpec VaryAll(const Scenario& scenario) { return ParseVary("all", scenario); }

ModelParams EvaluationParams(const Scenario& s, const VarySpec& vary, const CounterRng& rng, std::uint64_t draw) {
  const ScenarioConfig& c = s.config();
  ModelParams p = s.NominalParams();
  p.offset_x_m = rng.Uniform(draw, kSlotOffsetX, c.grasp_offset.x_min_m, c.grasp_offset.x_max_m);
  p.offset_y_m = rng.Uniform(draw, kSlotOffsetY, c.grasp_offset.y_min_m, c.grasp_offset.y_max_m);
  if (vary.friction) p.friction = rng.LogUniform(draw, kSlotFriction, c.friction.eval_min, c.friction.eval_max);
  if (vary.stiffness) {
    p.stiffness_Nm_per_rad =
        rng.LogUniform(draw, kSlotStiffness, c.stiffness_Nm_per_rad->eval_min, c.stiffness_Nm_per_rad->eval_max);
  }
  if (vary.damping) {
    p.damping_Nms_per_rad =
        rng.LogUniform(draw, kSlotDamping, c.damping_Nms_per_rad->eval_min, c.damping_Nms_per_rad->eval_max);
  }
  return p;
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
  out << "particle";
  for (const ModelParamField& f : kModelParamFields) out << "," << f.name;
  out << ",in_goal,goal_distance_m,first_goal_time_s,peak_torque_ratio,max_penetration_m,peak_contact_force_N,"
         "instability\n";
  char line[512];
  for (size_t i = 0; i < particles.size(); ++i) {
    const ModelParams& p = particles[i].params;
    const PropagationResult& r = results[i];
    out << i;
    for (const ModelParamField& f : kModelParamFields) {
      std::snprintf(line, sizeof(line), ",%.6g", p.*f.member);
      out << line;
    }
    std::snprintf(line, sizeof(line), ",%d,%.6g,%.6g,%.6g,%.6g,%.6g,%s\n",
                  InGoal(r, scenario.config().goal) ? 1 : 0, r.goal_distance_m,
                  r.first_goal_time_s, r.peak_torque_ratio, r.max_penetration_m, r.peak_contact_force_N,
                  InstabilityName(r.instability).c_str());
    out << line;
  }
  return out.str();
}

}  // namespace rcap
