#include "planner/sim/scenario.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <boost/program_options.hpp>

#include "planner/base/utf8.h"

#ifndef RCAP_DATA_DIR
#define RCAP_DATA_DIR "data"
#endif

namespace rcap {
namespace po = boost::program_options;
namespace fs = std::filesystem;

namespace {

// Every key a scenario INI may contain, as "section.key".
const char* const kKeys[] = {
    "scenario.name", "scenario.description", "scenario.mjcf",
    "model.timestep_s",
    "controller.stiffness_Nm_per_rad", "controller.damping_ratio",
    "controller.damping_update_steps", "controller.velocity_limit_rad_per_s",
    "controller.acceleration_limit_rad_per_s2",
    "robot.initial_q_rad",
    "part.body", "part.tip_site",
    "goal.site", "goal.threshold_m", "goal.lateral_tolerance_m", "goal.gamma", "goal.settle_time_s",
    "validity.torque_ratio_max", "validity.penetration_max_m", "validity.contact_force_max_N", "validity.keep_goal",
    "sampler.task_box_min_m", "sampler.task_box_max_m", "sampler.orientation_tolerance_rad",
    "sampler.duration_min_s", "sampler.duration_max_s", "sampler.max_tip_speed_m_per_s",
    "selection.grid_cell_m", "selection.progress_bias", "selection.progress_pool", "selection.progress_distance_m",
    "selection.progress_entry_height_m",
    "belief.design", "belief.scale",
    "shorten.checks", "shorten.particles",
    "validation.particles", "validation.bar", "validation.rounds", "validation.add", "validation.scale", "validation.estimate_particles",
    "grasp_offset.x_min_m", "grasp_offset.x_max_m", "grasp_offset.y_min_m", "grasp_offset.y_max_m",
    "friction.nominal", "friction.plan_min", "friction.plan_max", "friction.eval_min", "friction.eval_max",
    "stiffness.nominal", "stiffness.plan_min", "stiffness.plan_max", "stiffness.eval_min", "stiffness.eval_max",
    "damping.nominal", "damping.plan_min", "damping.plan_max", "damping.eval_min", "damping.eval_max",
};

// Typed, validated access to the parsed INI; every error names the file and the field.
class Ini {
 public:
  Ini(std::string file, po::variables_map vm) : file_(std::move(file)), vm_(std::move(vm)) {}

  [[noreturn]] void Fail(const std::string& key, const std::string& problem) const {
    throw ScenarioError(file_ + ": field '" + key + "': " + problem);
  }
  bool Has(const std::string& key) const { return vm_.count(key) > 0; }
  std::string Raw(const std::string& key) const { return vm_[key].as<std::string>(); }

  std::string String(const std::string& key) const {
    if (!Has(key)) Fail(key, "missing (required)");
    const std::string s = Raw(key);
    if (s.empty()) Fail(key, "empty");
    return s;
  }
  std::string String(const std::string& key, const std::string& def) const { return Has(key) ? Raw(key) : def; }

  std::vector<double> Numbers(const std::string& key) const {
    std::istringstream in(Raw(key));
    std::vector<double> out;
    std::string tok;
    while (in >> tok) {
      char* end = nullptr;
      const double v = std::strtod(tok.c_str(), &end);
      if (end == tok.c_str() || *end != '\0') Fail(key, "'" + tok + "' is not a number");
      if (!std::isfinite(v)) Fail(key, "must be finite, got '" + tok + "'");
      out.push_back(v);
    }
    if (out.empty()) Fail(key, "empty");
    return out;
  }
  double Number(const std::string& key) const {
    if (!Has(key)) Fail(key, "missing (required)");
    const std::vector<double> v = Numbers(key);
    if (v.size() != 1) Fail(key, "expected one number, got " + std::to_string(v.size()));
    return v[0];
  }
  double Number(const std::string& key, double def) const { return Has(key) ? Number(key) : def; }
  // One number for all joints or one per joint.
  Vector7 Joints(const std::string& key, double def) const {
    if (!Has(key)) return Vector7::Constant(def);
    const std::vector<double> v = Numbers(key);
    if (v.size() == 1) return Vector7::Constant(v[0]);
    if (v.size() != kArmDof) Fail(key, "expected 1 or 7 numbers, got " + std::to_string(v.size()));
    return Eigen::Map<const Vector7>(v.data());
  }
  Eigen::Vector3d Vector3(const std::string& key, const Eigen::Vector3d& def) const {
    if (!Has(key)) return def;
    const std::vector<double> v = Numbers(key);
    if (v.size() != 3) Fail(key, "expected 3 numbers, got " + std::to_string(v.size()));
    return Eigen::Vector3d(v[0], v[1], v[2]);
  }
  Vector7 RequiredJoints(const std::string& key) const {
    if (!Has(key)) Fail(key, "missing (required)");
    const std::vector<double> v = Numbers(key);
    if (v.size() != kArmDof) Fail(key, "expected 7 numbers, got " + std::to_string(v.size()));
    return Eigen::Map<const Vector7>(v.data());
  }
  void Positive(const std::string& key, double v) const {
    if (!(v > 0.0)) Fail(key, "must be > 0, got " + Format(v));
  }
  void InRange(const std::string& key, double v, double lo, double hi) const {
    if (!(v >= lo && v <= hi)) Fail(key, "must be in [" + Format(lo) + ", " + Format(hi) + "], got " + Format(v));
  }
  // An integer key in [lo, hi], or `def` when absent.
  int Integer(const std::string& key, int def, double lo, double hi) const {
    const double v = Number(key, def);
    InRange(key, v, lo, hi);
    if (v != std::floor(v)) Fail(key, "must be an integer");
    return static_cast<int>(v);
  }
  static std::string Format(double v) {
    std::ostringstream s;
    s << v;
    return s.str();
  }
  const std::string& file() const { return file_; }

 private:
  std::string file_;
  po::variables_map vm_;
};

ParameterRange ReadRange(const Ini& ini, const std::string& section) {
  ParameterRange r;
  r.nominal = ini.Number(section + ".nominal");
  ini.Positive(section + ".nominal", r.nominal);
  r.plan_min = ini.Number(section + ".plan_min", r.nominal / 8.0);
  r.plan_max = ini.Number(section + ".plan_max", r.nominal * 8.0);
  r.eval_min = ini.Number(section + ".eval_min", r.nominal / 8.0);
  r.eval_max = ini.Number(section + ".eval_max", r.nominal * 8.0);
  ini.Positive(section + ".plan_min", r.plan_min);
  ini.Positive(section + ".eval_min", r.eval_min);
  // Physically meaningful bounds, so derived intervals (nominal x 8) stay finite: a friction
  // coefficient above 100, or a joint stiffness or damping above 1e6 (SI), is a typo.
  const double limit = section == "friction" ? 100.0 : 1e6;
  for (const auto& [key, v] : {std::pair<const char*, double>{".nominal", r.nominal}, {".plan_max", r.plan_max},
                               {".eval_max", r.eval_max}}) {
    if (v > limit) {
      ini.Fail(section + key, Ini::Format(v) + " is above " + Ini::Format(limit) +
                                  (ini.Has(section + key) ? "" : " (derived as 8 x nominal)"));
    }
  }
  if (r.plan_min > r.plan_max) {
    ini.Fail(section + ".plan_min", "min " + Ini::Format(r.plan_min) + " > max " + Ini::Format(r.plan_max));
  }
  if (r.eval_min > r.eval_max) {
    ini.Fail(section + ".eval_min", "min " + Ini::Format(r.eval_min) + " > max " + Ini::Format(r.eval_max));
  }
  return r;
}

bool HasSection(const Ini& ini, const std::string& section) {
  for (const char* k : {".nominal", ".plan_min", ".plan_max", ".eval_min", ".eval_max"}) {
    if (ini.Has(section + k)) return true;
  }
  return false;
}

bool IsDescendant(const mjModel& m, int body, int ancestor) {
  for (int b = body; b > 0; b = m.body_parentid[b]) {
    if (b == ancestor) return true;
  }
  return false;
}

// Where the sampler keys of earlier rcap versions went.
const char* MovedKey(const std::string& key) {
  static const std::pair<const char*, const char*> kMoved[] = {
      {"sampler.goal_bias", "now the weight of a [move.NAME] section of type plunge"},
      {"sampler.plunge_depth_m", "now depth_m of a [move.NAME] section of type plunge"},
      {"sampler.local_bias", "now the weight of a [move.NAME] section of type local"},
      {"sampler.local_step_m", "now step_m of a [move.NAME] section of type local"},
      {"sampler.local_rotation_rad", "now rotation_rad of a [move.NAME] section of type local"},
      {"sampler.search_bias", "now the weight of a [move.NAME] section of type search"},
      {"sampler.search_height_m", "now height_m of a [move.NAME] section of type search"},
      {"sampler.search_boxes_m", "now boxes_m of a [move.NAME] section of type search"},
      {"sampler.search_tilt_rad", "now tilt_rad of a [move.NAME] section of type search"},
      {"sampler.align_bias", "now the weight of a [move.NAME] section of type align"},
      {"sampler.align_max_outside", "now max_outside of a [move.NAME] section of type align"},
      {"sampler.align_jitter_m", "now jitter_m of a [move.NAME] section of type align"},
      {"sampler.grid_cell_m", "now selection.grid_cell_m"},
      {"sampler.progress_bias", "now selection.progress_bias"},
      {"sampler.progress_pool", "now selection.progress_pool"},
      {"sampler.progress_distance_m", "now selection.progress_distance_m"},
      {"sampler.progress_entry_height_m", "now selection.progress_entry_height_m"},
  };
  for (const auto& [old_key, where] : kMoved) {
    if (key == old_key) return where;
  }
  return nullptr;
}

// The move sections, validated; every error names the file and the field.
std::vector<MoveConfig> ReadMoves(const std::string& file,
                                  const std::vector<std::pair<std::string, std::map<std::string, std::string>>>& sections,
                                  double timestep_s) {
  using Type = MoveConfig::Type;
  std::vector<MoveConfig> moves;
  for (const auto& [name, fields] : sections) {
    const std::string prefix = "move." + name + ".";
    auto fail = [&](const std::string& field, const std::string& problem) -> void {
      throw ScenarioError(file + ": field '" + prefix + field + "': " + problem);
    };
    auto numbers = [&](const std::string& field) {
      std::istringstream in(fields.at(field));
      std::vector<double> out;
      std::string tok;
      while (in >> tok) {
        char* end = nullptr;
        const double v = std::strtod(tok.c_str(), &end);
        if (end == tok.c_str() || *end != '\0') fail(field, "'" + tok + "' is not a number");
        if (!std::isfinite(v)) fail(field, "must be finite, got '" + tok + "'");
        out.push_back(v);
      }
      if (out.empty()) fail(field, "empty");
      return out;
    };
    auto number = [&](const std::string& field, double lo, double hi) {
      const std::vector<double> v = numbers(field);
      if (v.size() != 1) fail(field, "expected one number, got " + std::to_string(v.size()));
      if (!(v[0] >= lo && v[0] <= hi)) {
        fail(field, "must be in [" + Ini::Format(lo) + ", " + Ini::Format(hi) + "], got " + Ini::Format(v[0]));
      }
      return v[0];
    };
    MoveConfig m;
    m.name = name;
    const std::string type = fields.count("type") ? fields.at("type") : name;
    if (type == "uniform") m.type = Type::kUniform;
    else if (type == "plunge") m.type = Type::kPlunge;
    else if (type == "local") m.type = Type::kLocal;
    else if (type == "search") m.type = Type::kSearch;
    else if (type == "align") m.type = Type::kAlign;
    else fail("type", "unknown move type '" + type + "' (uniform, plunge, local, search, align)");
    std::set<std::string> allowed = {"type", "weight", "duration_min_s", "duration_max_s"};
    switch (m.type) {
      case Type::kUniform: break;
      case Type::kPlunge: allowed.insert({"depth_m", "press_force_N"}); break;
      case Type::kLocal: allowed.insert({"step_m", "rotation_rad"}); break;
      case Type::kSearch: allowed.insert({"height_m", "boxes_m", "tilt_rad", "press_force_N"}); break;
      case Type::kAlign: allowed.insert({"height_m", "tilt_rad", "max_outside", "jitter_m", "press_force_N"}); break;
    }
    for (const auto& [field, value] : fields) {
      if (!allowed.count(field)) fail(field, "unknown key for a move of type " + std::string(MoveTypeName(m.type)));
    }
    if (!fields.count("weight")) fail("weight", "missing (required)");
    m.weight = number("weight", 0.0, 1e6);
    if (fields.count("duration_min_s")) m.duration_min_s = number("duration_min_s", timestep_s, 60.0);
    if (fields.count("duration_max_s")) m.duration_max_s = number("duration_max_s", timestep_s, 60.0);
    if (m.duration_min_s > m.duration_max_s) fail("duration_min_s", "min > max");
    if (fields.count("depth_m")) m.depth_m = number("depth_m", -0.1, 0.1);
    if (fields.count("step_m")) {
      const std::vector<double> v = numbers("step_m");
      if (v.size() != 3) fail("step_m", "expected 3 numbers, got " + std::to_string(v.size()));
      for (double x : v) {
        if (!(x >= 0.0 && x <= 0.5)) fail("step_m", "must be in [0, 0.5], got " + Ini::Format(x));
      }
      m.step_m = Eigen::Vector3d(v[0], v[1], v[2]);
    }
    if (fields.count("rotation_rad")) m.rotation_rad = number("rotation_rad", 0.0, 0.5);
    if (fields.count("height_m")) m.height_m = number("height_m", -0.5, 0.5);
    if (fields.count("tilt_rad")) m.tilt_rad = number("tilt_rad", 0.0, 0.5);
    if (fields.count("jitter_m")) m.jitter_m = number("jitter_m", 0.0, 0.1);
    if (fields.count("press_force_N")) {
      const std::vector<double> v = numbers("press_force_N");
      if (v.size() != 1 && v.size() != 2) {
        fail("press_force_N", "expected one force or 'min max' (N), got " + std::to_string(v.size()) + " numbers");
      }
      m.press_force_min_N = v.front();
      m.press_force_max_N = v.back();
      for (double f : v) {
        if (!(f >= 0.0 && f <= 1000.0)) fail("press_force_N", "must be in [0, 1000], got " + Ini::Format(f));
      }
      if (m.press_force_min_N > m.press_force_max_N) fail("press_force_N", "min > max");
    }
    if (fields.count("max_outside")) {
      const double v = number("max_outside", 1.0, 1e6);
      if (v != std::floor(v)) fail("max_outside", "must be an integer");
      m.max_outside = static_cast<int>(v);
    }
    if (fields.count("boxes_m")) {
      const std::vector<double> v = numbers("boxes_m");
      if (v.size() % 6 != 0) {
        fail("boxes_m", "expected boxes of 6 numbers (x y z min, x y z max), got " + std::to_string(v.size()) + " numbers");
      }
      for (std::size_t b = 0; b < v.size(); b += 6) {
        GoalFrameBox box;
        box.min_m = Eigen::Vector3d(v[b], v[b + 1], v[b + 2]);
        box.max_m = Eigen::Vector3d(v[b + 3], v[b + 4], v[b + 5]);
        for (int i = 0; i < 3; ++i) {
          if (!(box.min_m[i] >= -0.5 && box.max_m[i] <= 0.5)) fail("boxes_m", "corners must be in [-0.5, 0.5]");
          if (box.min_m[i] > box.max_m[i]) fail("boxes_m", "box " + std::to_string(b / 6 + 1) + ": min > max");
        }
        m.boxes_m.push_back(box);
      }
    }
    moves.push_back(m);
  }
  if (sections.empty()) {  // the defaults: uniform moves and plunges
    MoveConfig uniform, plunge;
    uniform.name = "uniform";
    uniform.weight = 0.9;
    plunge.name = "plunge";
    plunge.type = Type::kPlunge;
    plunge.weight = 0.1;
    moves = {uniform, plunge};
  }
  double total = 0.0;
  for (const MoveConfig& m : moves) total += m.weight;
  if (!(total > 0.0)) {
    throw ScenarioError(file + ": field 'move." + moves.front().name + ".weight': the moves' weights sum to 0");
  }
  return moves;
}

}  // namespace

const char* MoveTypeName(MoveConfig::Type t) {
  switch (t) {
    case MoveConfig::Type::kUniform: return "uniform";
    case MoveConfig::Type::kPlunge: return "plunge";
    case MoveConfig::Type::kLocal: return "local";
    case MoveConfig::Type::kSearch: return "search";
    case MoveConfig::Type::kAlign: return "align";
  }
  return "?";
}

const char* DrawScaleName(DrawScale s) { return s == DrawScale::kLogUniform ? "log-uniform" : "uniform"; }

DrawScale ParseDrawScale(const std::string& s) {
  if (s == "uniform") return DrawScale::kUniform;
  if (s == "log-uniform") return DrawScale::kLogUniform;
  throw std::invalid_argument("draw scale must be uniform or log-uniform, got '" + s + "'");
}

const char* DesignName(Design d) { return d == Design::kLatinHypercube ? "lhs" : "random"; }

Design ParseDesign(const std::string& s) {
  if (s == "random") return Design::kRandom;
  if (s == "lhs") return Design::kLatinHypercube;
  throw std::invalid_argument("particle design must be random or lhs, got '" + s + "'");
}

ScenarioConfig LoadScenarioConfig(const std::string& ini_path) {
  std::ifstream file(ini_path);
  if (!file) throw ScenarioError(ini_path + ": cannot open scenario file");
  std::stringstream buffer;
  buffer << file.rdbuf();

  po::options_description desc;
  for (const char* k : kKeys) desc.add_options()(k, po::value<std::string>());
  po::variables_map vm;
  // [move.NAME] sections: NAME -> (key -> value), in order of first appearance.
  std::vector<std::pair<std::string, std::map<std::string, std::string>>> moves;
  try {
    try {
      RequireUtf8(buffer.str(), ini_path);  // the INI text is stored as a UTF-8 attribute of every file
    } catch (const std::runtime_error& e) {
      throw ScenarioError(e.what());
    }
    std::istringstream in(buffer.str());
    const po::parsed_options parsed = po::parse_config_file(in, desc, /*allow_unregistered=*/true);
    for (const po::option& o : parsed.options) {
      if (!o.unregistered) continue;
      const std::string& key = o.string_key;
      const std::string value = o.value.empty() ? std::string() : o.value.front();
      if (key.rfind("move.", 0) == 0 && key.find('.', 5) != std::string::npos) {
        const std::string name = key.substr(5, key.find('.', 5) - 5), field = key.substr(key.find('.', 5) + 1);
        auto it = std::find_if(moves.begin(), moves.end(), [&](const auto& m) { return m.first == name; });
        if (it == moves.end()) it = moves.insert(moves.end(), {name, {}});
        if (!it->second.emplace(field, value).second) {
          throw ScenarioError(ini_path + ": field '" + key + "': given more than once");
        }
        continue;
      }
      if (const char* moved = MovedKey(key)) {
        throw ScenarioError(ini_path + ": field '" + key + "': " + moved + " (docs/SCENARIOS.md)");
      }
      throw ScenarioError(ini_path + ": field '" + key + "': unknown key");
    }
    po::store(parsed, vm);
    po::notify(vm);
  } catch (const po::multiple_occurrences& e) {
    throw ScenarioError(ini_path + ": field '" + e.get_option_name() + "': given more than once");
  } catch (const po::error& e) {
    throw ScenarioError(ini_path + ": " + e.what());
  }
  const Ini ini(ini_path, std::move(vm));

  ScenarioConfig c;
  c.ini_path = ini_path;
  c.ini_text = buffer.str();
  c.name = ini.String("scenario.name", fs::path(ini_path).stem().string());
  c.description = ini.String("scenario.description", "");
  const fs::path mjcf = ini.String("scenario.mjcf");
  c.mjcf_path = (mjcf.is_absolute() ? mjcf : fs::path(ini_path).parent_path() / mjcf).lexically_normal().string();

  c.timestep_s = ini.Number("model.timestep_s", 0.005);
  ini.InRange("model.timestep_s", c.timestep_s, 1e-5, 0.05);

  c.controller.stiffness_Nm_per_rad = ini.Joints("controller.stiffness_Nm_per_rad", 200.0);
  for (int i = 0; i < kArmDof; ++i) ini.Positive("controller.stiffness_Nm_per_rad", c.controller.stiffness_Nm_per_rad[i]);
  c.controller.damping_ratio = ini.Number("controller.damping_ratio", 0.7);
  ini.InRange("controller.damping_ratio", c.controller.damping_ratio, 0.0, 5.0);
  const double update = ini.Number("controller.damping_update_steps", 10);
  ini.InRange("controller.damping_update_steps", update, 1, 1000);
  if (update != std::floor(update)) ini.Fail("controller.damping_update_steps", "must be a whole number");
  c.controller.damping_update_steps = static_cast<int>(update);
  c.joint_limits.velocity_rad_per_s = ini.Joints("controller.velocity_limit_rad_per_s", 0.5);
  c.joint_limits.acceleration_rad_per_s2 = ini.Joints("controller.acceleration_limit_rad_per_s2", 1.0);
  for (int i = 0; i < kArmDof; ++i) {
    ini.Positive("controller.velocity_limit_rad_per_s", c.joint_limits.velocity_rad_per_s[i]);
    ini.Positive("controller.acceleration_limit_rad_per_s2", c.joint_limits.acceleration_rad_per_s2[i]);
  }

  c.initial_q_rad = ini.RequiredJoints("robot.initial_q_rad");
  c.part_body = ini.String("part.body");
  c.tip_site = ini.String("part.tip_site");

  c.goal.site = ini.String("goal.site");
  c.goal.threshold_m = ini.Number("goal.threshold_m");
  ini.InRange("goal.threshold_m", c.goal.threshold_m, 1e-6, 0.1);
  c.goal.lateral_tolerance_m = ini.Number("goal.lateral_tolerance_m", 0.002);
  ini.InRange("goal.lateral_tolerance_m", c.goal.lateral_tolerance_m, 0.0, 0.1);
  c.goal.gamma = ini.Number("goal.gamma", 0.9);
  if (!(c.goal.gamma >= 0.0 && c.goal.gamma < 1.0)) {
    ini.Fail("goal.gamma", "must be in [0, 1) (more than gamma of the particles must reach the goal), got " +
                               Ini::Format(c.goal.gamma));
  }
  c.goal.settle_time_s = ini.Number("goal.settle_time_s", 0.5);
  ini.InRange("goal.settle_time_s", c.goal.settle_time_s, 0.0, 60.0);

  c.validity.torque_ratio_max = ini.Number("validity.torque_ratio_max", 1.0);
  ini.InRange("validity.torque_ratio_max", c.validity.torque_ratio_max, 1e-3, 1.0);
  c.validity.penetration_max_m = ini.Number("validity.penetration_max_m", 0.001);
  ini.Positive("validity.penetration_max_m", c.validity.penetration_max_m);
  c.validity.contact_force_max_N = ini.Number("validity.contact_force_max_N", 200.0);
  ini.Positive("validity.contact_force_max_N", c.validity.contact_force_max_N);
  {
    const std::string keep = ini.String("validity.keep_goal", "false");
    if (keep != "true" && keep != "false") ini.Fail("validity.keep_goal", "must be true or false, got '" + keep + "'");
    c.validity.keep_goal = keep == "true";
  }

  SamplerConfig& sm = c.sampler;
  sm.task_box_min_m = ini.Vector3("sampler.task_box_min_m", sm.task_box_min_m);
  sm.task_box_max_m = ini.Vector3("sampler.task_box_max_m", sm.task_box_max_m);
  for (int i = 0; i < 3; ++i) {
    ini.InRange("sampler.task_box_min_m", sm.task_box_min_m[i], -0.5, 0.5);
    ini.InRange("sampler.task_box_max_m", sm.task_box_max_m[i], -0.5, 0.5);
    if (sm.task_box_min_m[i] > sm.task_box_max_m[i]) ini.Fail("sampler.task_box_min_m", "min > max");
  }
  sm.orientation_tolerance_rad = ini.Number("sampler.orientation_tolerance_rad", sm.orientation_tolerance_rad);
  ini.InRange("sampler.orientation_tolerance_rad", sm.orientation_tolerance_rad, 0.0, 0.5);
  sm.duration_min_s = ini.Number("sampler.duration_min_s", sm.duration_min_s);
  sm.duration_max_s = ini.Number("sampler.duration_max_s", sm.duration_max_s);
  ini.InRange("sampler.duration_min_s", sm.duration_min_s, c.timestep_s, 60.0);
  ini.InRange("sampler.duration_max_s", sm.duration_max_s, c.timestep_s, 60.0);
  if (sm.duration_min_s > sm.duration_max_s) ini.Fail("sampler.duration_min_s", "min > max");
  sm.max_tip_speed_m_per_s = ini.Number("sampler.max_tip_speed_m_per_s", sm.max_tip_speed_m_per_s);
  ini.InRange("sampler.max_tip_speed_m_per_s", sm.max_tip_speed_m_per_s, 1e-4, 1.0);
  sm.moves = ReadMoves(ini_path, moves, c.timestep_s);

  SelectionConfig& sel = c.selection;
  sel.grid_cell_m = ini.Number("selection.grid_cell_m", sel.grid_cell_m);
  ini.InRange("selection.grid_cell_m", sel.grid_cell_m, 1e-5, 1.0);
  sel.progress_bias = ini.Number("selection.progress_bias", sel.progress_bias);
  ini.InRange("selection.progress_bias", sel.progress_bias, 0.0, 1.0);
  sel.progress_pool = ini.Integer("selection.progress_pool", sel.progress_pool, 1.0, 1e6);
  sel.progress_distance_m = ini.Number("selection.progress_distance_m", sel.progress_distance_m);
  ini.InRange("selection.progress_distance_m", sel.progress_distance_m, 0.0, 1.0);
  if (ini.Has("selection.progress_entry_height_m")) {
    sel.progress_entry_height_m = ini.Number("selection.progress_entry_height_m");
    ini.InRange("selection.progress_entry_height_m", sel.progress_entry_height_m, -0.5, 0.5);
  }

  try {
    c.belief.design = ParseDesign(ini.String("belief.design", DesignName(c.belief.design)));
  } catch (const std::invalid_argument& e) {
    ini.Fail("belief.design", e.what());
  }
  try {
    c.belief.scale = ParseDrawScale(ini.String("belief.scale", DrawScaleName(c.belief.scale)));
  } catch (const std::invalid_argument& e) {
    ini.Fail("belief.scale", e.what());
  }
  ValidationConfig& v = c.validation;
  v.particles = ini.Integer("validation.particles", v.particles, 0, 100000);
  v.bar = ini.Number("validation.bar", v.bar);
  ini.InRange("validation.bar", v.bar, 0.0, 1.0);
  v.rounds = ini.Integer("validation.rounds", v.rounds, 0, 255);
  v.add = ini.Integer("validation.add", v.add, 1, 1000);
  v.estimate_particles = ini.Integer("validation.estimate_particles", v.estimate_particles, 0, 1000000);
  if (ini.Has("validation.scale")) {
    try {
      v.scale = ParseDrawScale(ini.String("validation.scale"));
    } catch (const std::invalid_argument& e) {
      ini.Fail("validation.scale", e.what());
    }
  }
  if (v.rounds > 0 && v.particles == 0) ini.Fail("validation.rounds", "augmentation rounds need validation.particles > 0");

  c.shorten.checks = ini.Integer("shorten.checks", c.shorten.checks, 0, 100000);
  c.shorten.particles = ini.Integer("shorten.particles", c.shorten.particles, 0, 100000);

  GraspOffsetBounds& g = c.grasp_offset;
  g.x_min_m = ini.Number("grasp_offset.x_min_m", g.x_min_m);
  g.x_max_m = ini.Number("grasp_offset.x_max_m", g.x_max_m);
  g.y_min_m = ini.Number("grasp_offset.y_min_m", g.y_min_m);
  g.y_max_m = ini.Number("grasp_offset.y_max_m", g.y_max_m);
  for (const char* k : {"grasp_offset.x_min_m", "grasp_offset.x_max_m", "grasp_offset.y_min_m", "grasp_offset.y_max_m"}) {
    ini.InRange(k, ini.Number(k, 0.0), -0.05, 0.05);
  }
  if (g.x_min_m > g.x_max_m) ini.Fail("grasp_offset.x_min_m", "min > max");
  if (g.y_min_m > g.y_max_m) ini.Fail("grasp_offset.y_min_m", "min > max");

  c.friction = ReadRange(ini, "friction");
  if (HasSection(ini, "stiffness")) c.stiffness_Nm_per_rad = ReadRange(ini, "stiffness");
  if (HasSection(ini, "damping")) c.damping_Nms_per_rad = ReadRange(ini, "damping");
  if (c.stiffness_Nm_per_rad.has_value() != c.damping_Nms_per_rad.has_value()) {
    ini.Fail(c.stiffness_Nm_per_rad ? "damping.nominal" : "stiffness.nominal",
             "an elastic part needs both [stiffness] and [damping]");
  }
  if (c.stiffness_Nm_per_rad) {
    // Explicit stiffness with implicit damping under Euler is stable only if d > k dt / 2
    // (docs/MODEL.md); every (k, d) the scenario can draw must satisfy it.
    const ParameterRange& k = *c.stiffness_Nm_per_rad;
    const ParameterRange& d = *c.damping_Nms_per_rad;
    const double need_plan = std::max(k.plan_max, k.nominal) * c.timestep_s / 2.0;
    const double need_eval = k.eval_max * c.timestep_s / 2.0;
    if (!(std::min(d.plan_min, d.nominal) > need_plan)) {
      ini.Fail("damping.plan_min", "unstable at dt: needs damping > stiffness*dt/2 = " + Ini::Format(need_plan));
    }
    if (!(d.eval_min > need_eval)) {
      ini.Fail("damping.eval_min", "unstable at dt: needs damping > stiffness*dt/2 = " + Ini::Format(need_eval));
    }
  }
  return c;
}

Scenario::Scenario(ScenarioConfig config)
    : config_(std::move(config)),
      model_([this] {
        try {
          return LoadMjcfFile(config_.mjcf_path);
        } catch (const std::exception& e) {
          throw ScenarioError(config_.ini_path + ": field 'scenario.mjcf': " + e.what());
        }
      }()),
      controller_(config_.controller, Vector7::Ones()) {
  const std::string& file = config_.ini_path;
  mjModel& m = *model_;
  auto fail = [&](const std::string& key, const std::string& problem) -> void {
    throw ScenarioError(file + ": field '" + key + "': " + problem);
  };

  // Robot: the first kArmDof joints must be the arm's hinges, in chain order.
  if (m.njnt < kArmDof) fail("scenario.mjcf", "the model has fewer than 7 joints; rcap needs the iiwa arm first");
  for (int i = 0; i < kArmDof; ++i) {
    if (m.jnt_type[i] != mjJNT_HINGE || m.jnt_qposadr[i] != i || m.jnt_dofadr[i] != i ||
        (i > 0 && m.dof_parentid[i] != i - 1)) {
      fail("scenario.mjcf", "joints 1..7 must be the arm's hinge chain (first in the model)");
    }
    if (m.jnt_limited[i]) {
      const double q = config_.initial_q_rad[i], lo = m.jnt_range[2 * i], hi = m.jnt_range[2 * i + 1];
      if (q < lo || q > hi) {
        fail("robot.initial_q_rad", "joint " + std::to_string(i + 1) + " = " + Ini::Format(q) +
                                        " outside its range [" + Ini::Format(lo) + ", " + Ini::Format(hi) + "]");
      }
    }
  }
  const int limits_id = mj_name2id(&m, mjOBJ_NUMERIC, "rcap_torque_limits_Nm");
  if (limits_id < 0 || m.numeric_size[limits_id] != kArmDof) {
    fail("scenario.mjcf", "custom numeric 'rcap_torque_limits_Nm' with 7 values is missing");
  }
  const Vector7 limits = Eigen::Map<const Vector7>(m.numeric_data + m.numeric_adr[limits_id]);
  controller_ = ImpedanceController(config_.controller, limits);

  part_body_ = mj_name2id(&m, mjOBJ_BODY, config_.part_body.c_str());
  if (part_body_ < 0) fail("part.body", "no body '" + config_.part_body + "' in " + config_.mjcf_path);
  if (m.body_dofnum[part_body_] > 0 || m.body_jntnum[part_body_] > 0) {
    fail("part.body", "the grasped part's root body must be welded to the flange (no joint)");
  }
  tip_site_ = mj_name2id(&m, mjOBJ_SITE, config_.tip_site.c_str());
  if (tip_site_ < 0) fail("part.tip_site", "no site '" + config_.tip_site + "' in " + config_.mjcf_path);
  goal_site_ = mj_name2id(&m, mjOBJ_SITE, config_.goal.site.c_str());
  if (goal_site_ < 0) fail("goal.site", "no site '" + config_.goal.site + "' in " + config_.mjcf_path);

  for (int g = 0; g < m.ngeom; ++g) {
    if (IsDescendant(m, m.geom_bodyid[g], part_body_)) part_geoms_.push_back(g);
  }
  if (part_geoms_.empty()) fail("part.body", "the part has no geoms");
  for (int j = kArmDof; j < m.njnt; ++j) {
    if (!IsDescendant(m, m.jnt_bodyid[j], part_body_)) continue;
    if (m.jnt_type[j] != mjJNT_HINGE && m.jnt_type[j] != mjJNT_SLIDE) {
      fail("part.body", "the part's joints must be hinges or slides");
    }
    part_joints_.push_back(j);
    part_dofs_.push_back(m.jnt_dofadr[j]);
  }
  if (m.nv != kArmDof + static_cast<int>(part_dofs_.size())) {
    fail("scenario.mjcf", "every degree of freedom must belong to the arm or the grasped part");
  }
  if (elastic() && !config_.stiffness_Nm_per_rad) {
    fail("stiffness.nominal", "the part '" + config_.part_body + "' has joints: [stiffness] and [damping] are required");
  }
  if (!elastic() && config_.stiffness_Nm_per_rad) {
    fail("stiffness.nominal", "the part '" + config_.part_body + "' is rigid (no joints): remove [stiffness] and [damping]");
  }
  std::copy(m.body_pos + 3 * part_body_, m.body_pos + 3 * part_body_ + 3, part_body_pos_);

  m.opt.timestep = config_.timestep_s;
  ApplyParams(NominalParams(), &m);
}

ModelParams Scenario::NominalParams() const {
  ModelParams p;
  p.friction = config_.friction.nominal;
  if (config_.stiffness_Nm_per_rad) p.stiffness_Nm_per_rad = config_.stiffness_Nm_per_rad->nominal;
  if (config_.damping_Nms_per_rad) p.damping_Nms_per_rad = config_.damping_Nms_per_rad->nominal;
  return p;
}

void Scenario::ApplyParams(const ModelParams& theta, mjModel* target) const {
  target->body_pos[3 * part_body_ + 0] = part_body_pos_[0] + theta.offset_x_m;
  target->body_pos[3 * part_body_ + 1] = part_body_pos_[1] + theta.offset_y_m;
  target->body_pos[3 * part_body_ + 2] = part_body_pos_[2];
  for (int g : part_geoms_) target->geom_friction[3 * g] = theta.friction;
  for (size_t i = 0; i < part_joints_.size(); ++i) {
    target->jnt_stiffness[part_joints_[i]] = theta.stiffness_Nm_per_rad;
    target->dof_damping[part_dofs_[i]] = theta.damping_Nms_per_rad;
  }
}

double Scenario::GoalDistance(const mjData& d) const {
  const Eigen::Map<const Eigen::Vector3d> tip(d.site_xpos + 3 * tip_site_), goal(d.site_xpos + 3 * goal_site_);
  const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R(d.site_xmat + 9 * goal_site_);
  const Eigen::Vector3d p = R.transpose() * (tip - goal);
  const double depth = std::max(0.0, p.z());
  const double lateral = std::max(0.0, p.head<2>().norm() - config_.goal.lateral_tolerance_m);
  return std::sqrt(depth * depth + lateral * lateral);
}

std::string DataDir() {
  const char* env = std::getenv("RCAP_DATA_DIR");
  return (env && *env) ? std::string(env) : std::string(RCAP_DATA_DIR);
}

std::string ResolveScenarioPath(const std::string& name_or_path) {
  const fs::path p(name_or_path);
  if (fs::is_regular_file(p)) return p.string();
  if (fs::is_directory(p)) return (p / (p.filename().string() + ".ini")).string();
  if (name_or_path.find('/') == std::string::npos && p.extension().empty()) {
    return (fs::path(DataDir()) / "scenarios" / name_or_path / (name_or_path + ".ini")).string();
  }
  return p.string();  // a missing file: LoadScenarioConfig reports it by name
}

Scenario LoadScenario(const std::string& name_or_path) {
  return Scenario(LoadScenarioConfig(ResolveScenarioPath(name_or_path)));
}

std::vector<std::string> ListScenarioNames() {
  std::vector<std::string> names;
  const fs::path root = fs::path(DataDir()) / "scenarios";
  if (!fs::is_directory(root)) return names;
  for (const auto& e : fs::directory_iterator(root)) {
    const std::string n = e.path().filename().string();
    if (e.is_directory() && fs::is_regular_file(e.path() / (n + ".ini"))) names.push_back(n);
  }
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace rcap
