#include "planner/sim/scenario.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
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

// How a number is bounded: within [lo, hi] (hi open for gamma), or > 0.
struct Bound {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool positive = false;  // > 0 (the message says so)
  bool hi_open = false;   // [lo, hi)
  const char* note = "";  // appended to the range in the message
  static Bound In(double lo, double hi) { return Bound{lo, hi, false, false, ""}; }
  static Bound Positive() { return Bound{0.0, std::numeric_limits<double>::infinity(), true, false, ""}; }
};

enum class Need { kOptional, kRequired };

std::string Format(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// The problem with `v` under `b`, or "" when it is within.
std::string Violation(double v, const Bound& b) {
  if (b.positive) return v > 0.0 ? "" : "must be > 0, got " + Format(v);
  const bool ok = v >= b.lo && (b.hi_open ? v < b.hi : v <= b.hi);
  if (ok) return "";
  return "must be in [" + Format(b.lo) + ", " + Format(b.hi) + (b.hi_open ? ")" : "]") + b.note + ", got " + Format(v);
}

// The one field list of a scenario INI: every key of its fixed sections, the member it sets and its
// bound, in INI order. Loading, validation, dumping and the unknown-key check all walk this list
// (Visitor has one method per field kind); the [move.NAME] sections and the parameter ranges
// ([friction], [stiffness], [damping]) have their own lists below. Bounds may depend on fields
// visited earlier (durations on the timestep).
template <class Config, class Visitor>
void VisitFields(Config& c, Visitor& v) {
  v.Text("scenario.name", c.name, Need::kOptional);
  v.Text("scenario.description", c.description, Need::kOptional);
  v.Text("scenario.mjcf", c.mjcf_path, Need::kRequired);
  v.Number("model.timestep_s", c.timestep_s, Bound::In(1e-5, 0.05));
  v.Joints("controller.stiffness_Nm_per_rad", c.controller.stiffness_Nm_per_rad, Bound::Positive());
  v.Number("controller.damping_ratio", c.controller.damping_ratio, Bound::In(0.0, 5.0));
  v.Integer("controller.damping_update_steps", c.controller.damping_update_steps, Bound::In(1, 1000));
  v.Joints("controller.velocity_limit_rad_per_s", c.joint_limits.velocity_rad_per_s, Bound::Positive());
  v.Joints("controller.acceleration_limit_rad_per_s2", c.joint_limits.acceleration_rad_per_s2, Bound::Positive());
  v.Configuration("robot.initial_q_rad", c.initial_q_rad);
  v.Text("part.body", c.part_body, Need::kRequired);
  v.Text("part.tip_site", c.tip_site, Need::kRequired);
  v.Text("goal.site", c.goal.site, Need::kRequired);
  v.Number("goal.threshold_m", c.goal.threshold_m, Bound::In(1e-6, 0.1), Need::kRequired);
  v.Number("goal.lateral_tolerance_m", c.goal.lateral_tolerance_m, Bound::In(0.0, 0.1));
  v.Number("goal.gamma", c.goal.gamma,
           Bound{0.0, 1.0, false, true, " (more than gamma of the particles must reach the goal)"});
  v.Number("goal.settle_time_s", c.goal.settle_time_s, Bound::In(0.0, 60.0));
  v.Flag("goal.hold", c.goal.hold);
  v.Flag("goal.end_when_held", c.goal.end_when_held);
  v.Number("validity.torque_ratio_max", c.validity.torque_ratio_max, Bound::In(1e-3, 1.0));
  v.Number("validity.penetration_max_m", c.validity.penetration_max_m, Bound::Positive());
  v.Number("validity.contact_force_max_N", c.validity.contact_force_max_N, Bound::Positive());
  v.Flag("validity.keep_goal", c.validity.keep_goal);
  v.Number("validity.max_plan_duration_s", c.validity.max_plan_duration_s, Bound::In(0.0, 1e6));
  v.Vector3("sampler.task_box_min_m", c.sampler.task_box_min_m, Bound::In(-0.5, 0.5));
  v.Vector3("sampler.task_box_max_m", c.sampler.task_box_max_m, Bound::In(-0.5, 0.5));
  v.Number("sampler.orientation_tolerance_rad", c.sampler.orientation_tolerance_rad, Bound::In(0.0, 0.5));
  v.Number("sampler.duration_min_s", c.sampler.duration_min_s, Bound::In(c.timestep_s, 60.0));
  v.Number("sampler.duration_max_s", c.sampler.duration_max_s, Bound::In(c.timestep_s, 60.0));
  v.Number("sampler.max_tip_speed_m_per_s", c.sampler.max_tip_speed_m_per_s, Bound::In(1e-4, 1.0));
  v.Number("selection.grid_cell_m", c.selection.grid_cell_m, Bound::In(1e-5, 1.0));
  v.Number("selection.progress_bias", c.selection.progress_bias, Bound::In(0.0, 1.0));
  v.Integer("selection.progress_pool", c.selection.progress_pool, Bound::In(1.0, 1e6));
  v.Number("selection.progress_distance_m", c.selection.progress_distance_m, Bound::In(0.0, 1.0));
  v.OptionalNumber("selection.progress_entry_height_m", c.selection.progress_entry_height_m, Bound::In(-0.5, 0.5));
  v.Integer("belief.particles", c.belief.particles, Bound::In(1, 10000));
  v.Choice("belief.design", c.belief.design, ParseDesign, DesignName);
  v.Choice("belief.scale", c.belief.scale, ParseDrawScale, DrawScaleName);
  v.Integer("validation.particles", c.validation.particles, Bound::In(0, 100000));
  v.Number("validation.bar", c.validation.bar, Bound::In(0.0, 1.0));
  v.Integer("validation.rounds", c.validation.rounds, Bound::In(0, 255));
  v.Integer("validation.add", c.validation.add, Bound::In(1, 1000));
  v.Choice("validation.pick", c.validation.pick, ParseCounterexamplePick, CounterexamplePickName);
  v.Integer("validation.restart_after", c.validation.restart_after, Bound::In(0, 1e9));
  v.OptionalChoice("validation.scale", c.validation.scale, ParseDrawScale, DrawScaleName);
  v.Integer("validation.estimate_particles", c.validation.estimate_particles, Bound::In(0, 1000000));
  v.Integer("shorten.checks", c.shorten.checks, Bound::In(0, 100000));
  v.Integer("shorten.particles", c.shorten.particles, Bound::In(0, 100000));
  v.Integer("shorten.guard", c.shorten.guard, Bound::In(0, 100000));
  v.Integer("budget.max_iterations", c.budget.max_iterations, Bound::In(0, 1e9));
  v.Number("budget.time_s", c.budget.time_s, Bound::In(0.0, 1e7));
  v.Number("grasp_offset.x_min_m", c.grasp_offset.x_min_m, Bound::In(-0.05, 0.05));
  v.Number("grasp_offset.x_max_m", c.grasp_offset.x_max_m, Bound::In(-0.05, 0.05));
  v.Number("grasp_offset.y_min_m", c.grasp_offset.y_min_m, Bound::In(-0.05, 0.05));
  v.Number("grasp_offset.y_max_m", c.grasp_offset.y_max_m, Bound::In(-0.05, 0.05));
}

// The parameter-range sections, each with the same five keys; `nominal` is required, the intervals
// default to nominal / 8 ... 8 x nominal. Physically meaningful bounds keep derived intervals finite:
// a friction coefficient above 100, or a joint stiffness or damping above 1e6 (SI), is a typo.
const char* const kRangeSections[] = {"friction", "stiffness", "damping"};
const char* const kRangeKeys[] = {"nominal", "plan_min", "plan_max", "eval_min", "eval_max"};
double RangeLimit(const std::string& section) { return section == "friction" ? 100.0 : 1e6; }

template <class Range, class F>
void VisitRange(Range& r, F&& f) {
  f("nominal", r.nominal);
  f("plan_min", r.plan_min);
  f("plan_max", r.plan_max);
  f("eval_min", r.eval_min);
  f("eval_max", r.eval_max);
}

// The keys of a move section by type (besides type, weight and the durations).
std::set<std::string> MoveKeys(MoveConfig::Type t) {
  using Type = MoveConfig::Type;
  switch (t) {
    case Type::kUniform: return {};
    case Type::kPlunge: return {"depth_m", "press_force_N"};
    case Type::kLocal: return {"step_m", "rotation_rad"};
    case Type::kSearch: return {"height_m", "boxes_m", "tilt_rad", "press_force_N"};
    case Type::kAlign: return {"height_m", "tilt_rad", "max_outside", "jitter_m", "press_force_N"};
    case Type::kDescend: return {"depth_m", "press_force_N"};
  }
  return {};
}

// Collects the keys of the field list (for the INI parser's registry and ScenarioKeys()).
struct KeyCollector {
  std::vector<std::string> keys;
  template <class... T> void Text(const char* k, T&&...) { keys.emplace_back(k); }
  template <class... T> void Number(const char* k, T&&...) { keys.emplace_back(k); }
  template <class... T> void Integer(const char* k, T&&...) { keys.emplace_back(k); }
  template <class... T> void OptionalNumber(const char* k, T&&...) { keys.emplace_back(k); }
  template <class... T> void Joints(const char* k, T&&...) { keys.emplace_back(k); }
  template <class... T> void Configuration(const char* k, T&&...) { keys.emplace_back(k); }
  template <class... T> void Vector3(const char* k, T&&...) { keys.emplace_back(k); }
  template <class... T> void Flag(const char* k, T&&...) { keys.emplace_back(k); }
  template <class... T> void Choice(const char* k, T&&...) { keys.emplace_back(k); }
  template <class... T> void OptionalChoice(const char* k, T&&...) { keys.emplace_back(k); }
};

std::vector<std::string> AllKeys() {
  ScenarioConfig c;
  KeyCollector keys;
  VisitFields(c, keys);
  for (const char* section : kRangeSections) {
    for (const char* key : kRangeKeys) keys.keys.push_back(std::string(section) + "." + key);
  }
  return keys.keys;
}

// The parsed INI: typed access to its values; every error names the file and the field.
class Ini {
 public:
  Ini(std::string file, po::variables_map vm) : file_(std::move(file)), vm_(std::move(vm)) {}

  [[noreturn]] void Fail(const std::string& key, const std::string& problem) const {
    throw ScenarioError(file_ + ": field '" + key + "': " + problem);
  }
  bool Has(const std::string& key) const { return vm_.count(key) > 0; }
  std::string Raw(const std::string& key) const { return vm_[key].as<std::string>(); }

  std::vector<double> Numbers(const std::string& key) const { return ParseNumbers(key, Raw(key)); }
  // Whitespace-separated finite numbers.
  std::vector<double> ParseNumbers(const std::string& key, const std::string& text) const {
    std::istringstream in(text);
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
  double One(const std::string& key) const {
    const std::vector<double> v = Numbers(key);
    if (v.size() != 1) Fail(key, "expected one number, got " + std::to_string(v.size()));
    return v[0];
  }
  // An integer within `b` (checked here: the value must fit an int).
  int WholeNumber(const std::string& key, double v, const Bound& b) const {
    if (const std::string problem = Violation(v, b); !problem.empty()) Fail(key, problem);
    if (v != std::floor(v)) Fail(key, "must be an integer");
    return static_cast<int>(v);
  }
  const std::string& file() const { return file_; }

 private:
  std::string file_;
  po::variables_map vm_;
};

// Reads the fields the INI gives into the config (which holds the defaults); checks syntax, counts
// and presence. Bounds are ValidateScenarioConfig's.
struct IniReader {
  const Ini& ini;
  void Text(const char* k, std::string& x, Need need) {
    if (!ini.Has(k)) {
      if (need == Need::kRequired) ini.Fail(k, "missing (required)");
      return;
    }
    x = ini.Raw(k);
    if (x.empty() && need == Need::kRequired) ini.Fail(k, "empty");
  }
  void Number(const char* k, double& x, const Bound&, Need need = Need::kOptional) {
    if (ini.Has(k)) x = ini.One(k);
    else if (need == Need::kRequired) ini.Fail(k, "missing (required)");
  }
  void OptionalNumber(const char* k, double& x, const Bound& b) { Number(k, x, b); }
  void Integer(const char* k, int& x, const Bound& b) {
    if (ini.Has(k)) x = ini.WholeNumber(k, ini.One(k), b);
  }
  // One number for all joints or one per joint.
  void Joints(const char* k, Vector7& x, const Bound&) {
    if (!ini.Has(k)) return;
    const std::vector<double> v = ini.Numbers(k);
    if (v.size() == 1) x = Vector7::Constant(v[0]);
    else if (v.size() == kArmDof) x = Eigen::Map<const Vector7>(v.data());
    else ini.Fail(k, "expected 1 or 7 numbers, got " + std::to_string(v.size()));
  }
  // Exactly one number per joint, required.
  void Configuration(const char* k, Vector7& x) {
    if (!ini.Has(k)) ini.Fail(k, "missing (required)");
    const std::vector<double> v = ini.Numbers(k);
    if (v.size() != kArmDof) ini.Fail(k, "expected 7 numbers, got " + std::to_string(v.size()));
    x = Eigen::Map<const Vector7>(v.data());
  }
  void Vector3(const char* k, Eigen::Vector3d& x, const Bound&) {
    if (!ini.Has(k)) return;
    const std::vector<double> v = ini.Numbers(k);
    if (v.size() != 3) ini.Fail(k, "expected 3 numbers, got " + std::to_string(v.size()));
    x = Eigen::Vector3d(v[0], v[1], v[2]);
  }
  void Flag(const char* k, bool& x) {
    if (!ini.Has(k)) return;
    const std::string s = ini.Raw(k);
    if (s != "true" && s != "false") ini.Fail(k, "must be true or false, got '" + s + "'");
    x = s == "true";
  }
  template <class E, class Parse, class Name>
  void Choice(const char* k, E& x, Parse parse, Name) {
    if (!ini.Has(k)) return;
    try {
      x = parse(ini.Raw(k));
    } catch (const std::invalid_argument& e) {
      ini.Fail(k, e.what());
    }
  }
  template <class E, class Parse, class Name>
  void OptionalChoice(const char* k, std::optional<E>& x, Parse parse, Name name) {
    if (!ini.Has(k)) return;
    E value{};
    Choice(k, value, parse, name);
    x = value;
  }
};

// Checks every field against its bound; the first violation throws, naming the file and the field.
struct BoundChecker {
  std::string file;
  [[noreturn]] void Fail(const std::string& key, const std::string& problem) const {
    throw ScenarioError(file + ": field '" + key + "': " + problem);
  }
  void Check(const std::string& k, double x, const Bound& b) const {
    if (const std::string problem = Violation(x, b); !problem.empty()) Fail(k, problem);
  }
  void Text(const char* k, const std::string& x, Need need) const {
    if (need == Need::kRequired && x.empty()) Fail(k, "missing (required)");
  }
  void Number(const char* k, double x, const Bound& b, Need = Need::kOptional) const {
    if (!std::isfinite(x)) Fail(k, "must be finite, got '" + Format(x) + "'");
    Check(k, x, b);
  }
  void OptionalNumber(const char* k, double x, const Bound& b) const {
    if (!std::isnan(x)) Number(k, x, b);
  }
  void Integer(const char* k, int x, const Bound& b) const { Check(k, x, b); }
  void Joints(const char* k, const Vector7& x, const Bound& b) const {
    for (int i = 0; i < kArmDof; ++i) Number(k, x[i], b);
  }
  void Configuration(const char* k, const Vector7& x) const {
    for (int i = 0; i < kArmDof; ++i) Number(k, x[i], Bound{});
  }
  void Vector3(const char* k, const Eigen::Vector3d& x, const Bound& b) const {
    for (int i = 0; i < 3; ++i) Number(k, x[i], b);
  }
  void Flag(const char*, bool) const {}
  template <class... T> void Choice(const char*, T&&...) const {}
  template <class... T> void OptionalChoice(const char*, T&&...) const {}
};

// Writes every field as INI text that IniReader reads back to the same values.
struct IniWriter {
  std::ostringstream out;
  std::string section;
  // The shortest of 15, 16 or 17 significant digits that reads back to x exactly.
  static std::string Number(double x) {
    for (int digits = 15;; ++digits) {
      std::ostringstream s;
      s << std::setprecision(digits) << x;
      if (digits == 17 || std::strtod(s.str().c_str(), nullptr) == x) return s.str();
    }
  }
  void Key(const std::string& key, const std::string& value) {
    const std::string sec = key.substr(0, key.find('.'));
    if (sec != section) {
      out << (section.empty() ? "" : "\n") << "[" << sec << "]\n";
      section = sec;
    }
    out << key.substr(key.find('.') + 1) << " = " << value << "\n";
  }
  template <class V> static std::string List(const V& v) {
    std::string s;
    for (int i = 0; i < v.size(); ++i) s += (i ? " " : "") + Number(v[i]);
    return s;
  }
  void Text(const char* k, const std::string& x, Need) {
    if (!x.empty()) Key(k, x);
  }
  void Number(const char* k, double x, const Bound&, Need = Need::kOptional) { Key(k, Number(x)); }
  void OptionalNumber(const char* k, double x, const Bound& b) {
    if (!std::isnan(x)) Number(k, x, b);
  }
  void Integer(const char* k, int x, const Bound&) { Key(k, std::to_string(x)); }
  void Joints(const char* k, const Vector7& x, const Bound&) { Key(k, List(x)); }
  void Configuration(const char* k, const Vector7& x) { Key(k, List(x)); }
  void Vector3(const char* k, const Eigen::Vector3d& x, const Bound&) { Key(k, List(x)); }
  void Flag(const char* k, bool x) { Key(k, x ? "true" : "false"); }
  template <class E, class Parse, class Name>
  void Choice(const char* k, const E& x, Parse, Name name) { Key(k, name(x)); }
  template <class E, class Parse, class Name>
  void OptionalChoice(const char* k, const std::optional<E>& x, Parse, Name name) {
    if (x) Key(k, name(*x));
  }
};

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

MoveConfig::Type ParseMoveType(const std::string& s) {
  using Type = MoveConfig::Type;
  for (Type t : {Type::kUniform, Type::kPlunge, Type::kLocal, Type::kSearch, Type::kAlign, Type::kDescend}) {
    if (s == MoveTypeName(t)) return t;
  }
  throw std::invalid_argument("unknown move type '" + s + "' (uniform, plunge, local, search, align, descend)");
}

// The move sections as written (syntax, counts, keys of the type); bounds are ValidateMoves'.
std::vector<MoveConfig> ReadMoves(const std::string& file,
                                  const std::vector<std::pair<std::string, std::map<std::string, std::string>>>& sections) {
  std::vector<MoveConfig> moves;
  const Ini ini(file, po::variables_map());
  for (const auto& [name, fields] : sections) {
    const std::string prefix = "move." + name + ".";
    auto numbers = [&](const std::string& field) { return ini.ParseNumbers(prefix + field, fields.at(field)); };
    auto number = [&](const std::string& field) {
      const std::vector<double> v = numbers(field);
      if (v.size() != 1) ini.Fail(prefix + field, "expected one number, got " + std::to_string(v.size()));
      return v[0];
    };
    MoveConfig m;
    m.name = name;
    try {
      m.type = ParseMoveType(fields.count("type") ? fields.at("type") : name);
    } catch (const std::invalid_argument& e) {
      ini.Fail(prefix + "type", e.what());
    }
    std::set<std::string> allowed = MoveKeys(m.type);
    allowed.insert({"type", "weight", "duration_min_s", "duration_max_s"});
    for (const auto& [field, value] : fields) {
      if (!allowed.count(field)) ini.Fail(prefix + field, "unknown key for a move of type " + std::string(MoveTypeName(m.type)));
    }
    if (!fields.count("weight")) ini.Fail(prefix + "weight", "missing (required)");
    m.weight = number("weight");
    if (fields.count("duration_min_s")) m.duration_min_s = number("duration_min_s");
    if (fields.count("duration_max_s")) m.duration_max_s = number("duration_max_s");
    if (fields.count("depth_m")) m.depth_m = number("depth_m");
    if (fields.count("step_m")) {
      const std::vector<double> v = numbers("step_m");
      if (v.size() != 3) ini.Fail(prefix + "step_m", "expected 3 numbers, got " + std::to_string(v.size()));
      m.step_m = Eigen::Vector3d(v[0], v[1], v[2]);
    }
    if (fields.count("rotation_rad")) m.rotation_rad = number("rotation_rad");
    if (fields.count("height_m")) m.height_m = number("height_m");
    if (fields.count("tilt_rad")) m.tilt_rad = number("tilt_rad");
    if (fields.count("jitter_m")) m.jitter_m = number("jitter_m");
    if (fields.count("press_force_N")) {
      const std::vector<double> v = numbers("press_force_N");
      if (v.size() != 1 && v.size() != 2) {
        ini.Fail(prefix + "press_force_N",
                 "expected one force or 'min max' (N), got " + std::to_string(v.size()) + " numbers");
      }
      m.press_force_min_N = v.front();
      m.press_force_max_N = v.back();
    }
    if (fields.count("max_outside")) m.max_outside = ini.WholeNumber(prefix + "max_outside", number("max_outside"), Bound::In(1.0, 1e6));
    if (fields.count("boxes_m")) {
      const std::vector<double> v = numbers("boxes_m");
      if (v.size() % 6 != 0) {
        ini.Fail(prefix + "boxes_m",
                 "expected boxes of 6 numbers (x y z min, x y z max), got " + std::to_string(v.size()) + " numbers");
      }
      for (std::size_t b = 0; b < v.size(); b += 6) {
        GoalFrameBox box;
        box.min_m = Eigen::Vector3d(v[b], v[b + 1], v[b + 2]);
        box.max_m = Eigen::Vector3d(v[b + 3], v[b + 4], v[b + 5]);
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
    plunge.type = MoveConfig::Type::kPlunge;
    plunge.weight = 0.1;
    moves = {uniform, plunge};
  }
  return moves;
}

void ValidateMoves(const BoundChecker& check, const std::vector<MoveConfig>& moves, double timestep_s) {
  if (moves.empty()) check.Fail("move", "no move primitives (a scenario needs at least one [move.NAME] with weight > 0)");
  double total = 0.0;
  for (const MoveConfig& m : moves) {
    const std::string prefix = "move." + m.name + ".";
    if (m.name.empty() || m.name.find_first_of(".[] \t") != std::string::npos) {
      check.Fail("move." + m.name, "a move needs a name without dots, brackets or spaces");
    }
    check.Number((prefix + "weight").c_str(), m.weight, Bound::In(0.0, 1e6));
    total += m.weight;
    if (!std::isnan(m.duration_min_s)) check.Number((prefix + "duration_min_s").c_str(), m.duration_min_s, Bound::In(timestep_s, 60.0));
    if (!std::isnan(m.duration_max_s)) check.Number((prefix + "duration_max_s").c_str(), m.duration_max_s, Bound::In(timestep_s, 60.0));
    if (m.duration_min_s > m.duration_max_s) check.Fail(prefix + "duration_min_s", "min > max");
    const std::set<std::string> keys = MoveKeys(m.type);
    auto has = [&](const char* k) { return keys.count(k) > 0; };
    if (has("depth_m")) check.Number((prefix + "depth_m").c_str(), m.depth_m, Bound::In(-0.1, 0.1));
    if (has("step_m")) {
      for (int i = 0; i < 3; ++i) check.Number((prefix + "step_m").c_str(), m.step_m[i], Bound::In(0.0, 0.5));
    }
    if (has("rotation_rad")) check.Number((prefix + "rotation_rad").c_str(), m.rotation_rad, Bound::In(0.0, 0.5));
    if (has("height_m")) check.Number((prefix + "height_m").c_str(), m.height_m, Bound::In(-0.5, 0.5));
    if (has("tilt_rad")) check.Number((prefix + "tilt_rad").c_str(), m.tilt_rad, Bound::In(0.0, 0.5));
    if (has("jitter_m")) check.Number((prefix + "jitter_m").c_str(), m.jitter_m, Bound::In(0.0, 0.1));
    if (has("max_outside")) check.Integer((prefix + "max_outside").c_str(), m.max_outside, Bound::In(1.0, 1e6));
    if (has("press_force_N")) {
      check.Number((prefix + "press_force_N").c_str(), m.press_force_min_N, Bound::In(0.0, 1000.0));
      check.Number((prefix + "press_force_N").c_str(), m.press_force_max_N, Bound::In(0.0, 1000.0));
      if (m.press_force_min_N > m.press_force_max_N) check.Fail(prefix + "press_force_N", "min > max");
    }
    for (std::size_t b = 0; b < m.boxes_m.size(); ++b) {
      const GoalFrameBox& box = m.boxes_m[b];
      for (int i = 0; i < 3; ++i) {
        if (!(box.min_m[i] >= -0.5 && box.max_m[i] <= 0.5)) check.Fail(prefix + "boxes_m", "corners must be in [-0.5, 0.5]");
        if (box.min_m[i] > box.max_m[i]) check.Fail(prefix + "boxes_m", "box " + std::to_string(b + 1) + ": min > max");
      }
    }
  }
  if (!(total > 0.0)) check.Fail("move." + moves.front().name + ".weight", "the moves' weights sum to 0");
}

void WriteMoves(IniWriter& w, const std::vector<MoveConfig>& moves) {
  for (const MoveConfig& m : moves) {
    const std::string p = "move." + m.name + ".";
    // A key "move.NAME.field" has two dots: IniWriter::Key splits at the first, so write the
    // section header here.
    w.out << "\n[move." << m.name << "]\n";
    w.section = "move." + m.name;
    auto key = [&](const char* k, const std::string& v) { w.out << k << " = " << v << "\n"; };
    key("type", MoveTypeName(m.type));
    key("weight", IniWriter::Number(m.weight));
    if (!std::isnan(m.duration_min_s)) key("duration_min_s", IniWriter::Number(m.duration_min_s));
    if (!std::isnan(m.duration_max_s)) key("duration_max_s", IniWriter::Number(m.duration_max_s));
    const std::set<std::string> keys = MoveKeys(m.type);
    auto has = [&](const char* k) { return keys.count(k) > 0; };
    if (has("depth_m")) key("depth_m", IniWriter::Number(m.depth_m));
    if (has("step_m")) key("step_m", IniWriter::List(m.step_m));
    if (has("rotation_rad")) key("rotation_rad", IniWriter::Number(m.rotation_rad));
    if (has("height_m")) key("height_m", IniWriter::Number(m.height_m));
    if (has("tilt_rad")) key("tilt_rad", IniWriter::Number(m.tilt_rad));
    if (has("max_outside")) key("max_outside", std::to_string(m.max_outside));
    if (has("jitter_m")) key("jitter_m", IniWriter::Number(m.jitter_m));
    if (has("press_force_N")) {
      key("press_force_N", IniWriter::Number(m.press_force_min_N) + " " + IniWriter::Number(m.press_force_max_N));
    }
    if (has("boxes_m") && !m.boxes_m.empty()) {
      std::string boxes;
      for (const GoalFrameBox& b : m.boxes_m) {
        boxes += (boxes.empty() ? "" : "  ") + IniWriter::List(b.min_m) + " " + IniWriter::List(b.max_m);
      }
      key("boxes_m", boxes);
    }
  }
}

ParameterRange ReadRange(const Ini& ini, const std::string& section) {
  ParameterRange r;
  const std::string nominal = section + ".nominal";
  if (!ini.Has(nominal)) ini.Fail(nominal, "missing (required)");
  r.nominal = ini.One(nominal);
  if (!(r.nominal > 0.0)) ini.Fail(nominal, "must be > 0, got " + Format(r.nominal));
  if (r.nominal > RangeLimit(section)) ini.Fail(nominal, Format(r.nominal) + " is above " + Format(RangeLimit(section)));
  r.plan_min = r.eval_min = r.nominal / 8.0;
  r.plan_max = r.eval_max = r.nominal * 8.0;
  VisitRange(r, [&](const char* key, double& x) {
    const std::string k = section + "." + key;
    if (ini.Has(k)) {
      x = ini.One(k);
    } else if (x > RangeLimit(section)) {
      ini.Fail(k, Format(x) + " is above " + Format(RangeLimit(section)) + " (derived as 8 x nominal)");
    }
  });
  return r;
}

bool HasSection(const Ini& ini, const std::string& section) {
  for (const char* k : kRangeKeys) {
    if (ini.Has(section + "." + k)) return true;
  }
  return false;
}

void ValidateRange(const BoundChecker& check, const std::string& section, const ParameterRange& r) {
  VisitRange(r, [&](const char* key, double x) {
    const std::string k = section + "." + key;
    check.Number(k.c_str(), x, Bound::Positive());
    if (x > RangeLimit(section)) check.Fail(k, Format(x) + " is above " + Format(RangeLimit(section)));
  });
  if (r.plan_min > r.plan_max) check.Fail(section + ".plan_min", "min " + Format(r.plan_min) + " > max " + Format(r.plan_max));
  if (r.eval_min > r.eval_max) check.Fail(section + ".eval_min", "min " + Format(r.eval_min) + " > max " + Format(r.eval_max));
}

bool IsDescendant(const mjModel& m, int body, int ancestor) {
  for (int b = body; b > 0; b = m.body_parentid[b]) {
    if (b == ancestor) return true;
  }
  return false;
}

// The config, validated (the Scenario constructor's first step).
ScenarioConfig Validated(ScenarioConfig c) {
  ValidateScenarioConfig(c);
  return c;
}

}  // namespace


const char* MoveTypeName(MoveConfig::Type t) {
  switch (t) {
    case MoveConfig::Type::kUniform: return "uniform";
    case MoveConfig::Type::kPlunge: return "plunge";
    case MoveConfig::Type::kLocal: return "local";
    case MoveConfig::Type::kSearch: return "search";
    case MoveConfig::Type::kAlign: return "align";
    case MoveConfig::Type::kDescend: return "descend";
  }
  return "?";
}

const char* DrawScaleName(DrawScale s) {
  switch (s) {
    case DrawScale::kUniform: return "uniform";
    case DrawScale::kLogUniform: return "log-uniform";
    case DrawScale::kMixed: return "mixed";
  }
  return "?";
}

DrawScale ParseDrawScale(const std::string& s) {
  if (s == "uniform") return DrawScale::kUniform;
  if (s == "log-uniform") return DrawScale::kLogUniform;
  if (s == "mixed") return DrawScale::kMixed;
  throw std::invalid_argument("draw scale must be uniform, log-uniform or mixed, got '" + s + "'");
}

const char* DesignName(Design d) { return d == Design::kLatinHypercube ? "lhs" : "random"; }

Design ParseDesign(const std::string& s) {
  if (s == "random") return Design::kRandom;
  if (s == "lhs") return Design::kLatinHypercube;
  throw std::invalid_argument("particle design must be random or lhs, got '" + s + "'");
}

const char* CounterexamplePickName(CounterexamplePick p) {
  switch (p) {
    case CounterexamplePick::kNovel:
      return "novel";
    case CounterexamplePick::kMixed:
      return "mixed";
    case CounterexamplePick::kNearest:
      break;
  }
  return "nearest";
}

CounterexamplePick ParseCounterexamplePick(const std::string& s) {
  if (s == "nearest") return CounterexamplePick::kNearest;
  if (s == "novel") return CounterexamplePick::kNovel;
  if (s == "mixed") return CounterexamplePick::kMixed;
  throw std::invalid_argument("counterexample pick must be nearest, novel or mixed, got '" + s + "'");
}

ScenarioConfig LoadScenarioConfig(const std::string& ini_path) {
  std::ifstream file(ini_path);
  if (!file) throw ScenarioError(ini_path + ": cannot open scenario file");
  std::stringstream buffer;
  buffer << file.rdbuf();

  po::options_description desc;
  for (const std::string& k : AllKeys()) desc.add_options()(k.c_str(), po::value<std::string>());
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
  c.name = fs::path(ini_path).stem().string();
  IniReader reader{ini};
  VisitFields(c, reader);
  const fs::path mjcf = c.mjcf_path;
  c.mjcf_path = (mjcf.is_absolute() ? mjcf : fs::path(ini_path).parent_path() / mjcf).lexically_normal().string();
  c.sampler.moves = ReadMoves(ini_path, moves);
  c.friction = ReadRange(ini, "friction");
  if (HasSection(ini, "stiffness")) c.stiffness_Nm_per_rad = ReadRange(ini, "stiffness");
  if (HasSection(ini, "damping")) c.damping_Nms_per_rad = ReadRange(ini, "damping");
  ValidateScenarioConfig(c);
  return c;
}

void ValidateScenarioConfig(const ScenarioConfig& c) {
  const BoundChecker check{c.ini_path.empty() ? std::string("scenario config") : c.ini_path};
  VisitFields(c, check);
  const SamplerConfig& sm = c.sampler;
  for (int i = 0; i < 3; ++i) {
    if (sm.task_box_min_m[i] > sm.task_box_max_m[i]) check.Fail("sampler.task_box_min_m", "min > max");
  }
  if (sm.duration_min_s > sm.duration_max_s) check.Fail("sampler.duration_min_s", "min > max");
  ValidateMoves(check, sm.moves, c.timestep_s);
  if (c.budget.max_iterations == 0 && c.budget.time_s == 0) {
    check.Fail("budget.max_iterations", "budget.max_iterations and budget.time_s are both 0: a search needs a budget");
  }
  if (c.validation.rounds > 0 && c.validation.particles == 0) {
    check.Fail("validation.rounds", "augmentation rounds need validation.particles > 0");
  }
  const GraspOffsetBounds& g = c.grasp_offset;
  if (g.x_min_m > g.x_max_m) check.Fail("grasp_offset.x_min_m", "min > max");
  if (g.y_min_m > g.y_max_m) check.Fail("grasp_offset.y_min_m", "min > max");

  ValidateRange(check, "friction", c.friction);
  if (c.stiffness_Nm_per_rad) ValidateRange(check, "stiffness", *c.stiffness_Nm_per_rad);
  if (c.damping_Nms_per_rad) ValidateRange(check, "damping", *c.damping_Nms_per_rad);
  if (c.stiffness_Nm_per_rad.has_value() != c.damping_Nms_per_rad.has_value()) {
    check.Fail(c.stiffness_Nm_per_rad ? "damping.nominal" : "stiffness.nominal",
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
      check.Fail("damping.plan_min", "unstable at dt: needs damping > stiffness*dt/2 = " + Format(need_plan));
    }
    if (!(d.eval_min > need_eval)) {
      check.Fail("damping.eval_min", "unstable at dt: needs damping > stiffness*dt/2 = " + Format(need_eval));
    }
  }
}

std::string ScenarioConfigIni(const ScenarioConfig& c) {
  IniWriter w;
  w.out << "# " << (c.ini_path.empty() ? std::string("scenario config") : c.ini_path)
        << ", every field written by rcap (defaults included)\n";
  ScenarioConfig absolute = c;  // the dump may be read from another directory
  if (!absolute.mjcf_path.empty()) absolute.mjcf_path = fs::absolute(c.mjcf_path).lexically_normal().string();
  VisitFields(absolute, w);
  auto range = [&](const std::string& section, const ParameterRange& r) {
    VisitRange(r, [&](const char* key, double x) { w.Key(section + "." + key, IniWriter::Number(x)); });
  };
  range("friction", c.friction);
  if (c.stiffness_Nm_per_rad) range("stiffness", *c.stiffness_Nm_per_rad);
  if (c.damping_Nms_per_rad) range("damping", *c.damping_Nms_per_rad);
  WriteMoves(w, c.sampler.moves);
  return w.out.str();
}

std::vector<std::string> ScenarioKeys() { return AllKeys(); }


Scenario::Scenario(ScenarioConfig config)
    : config_(Validated(std::move(config))),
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
        fail("robot.initial_q_rad", "joint " + std::to_string(i + 1) + " = " + Format(q) +
                                        " outside its range [" + Format(lo) + ", " + Format(hi) + "]");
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

Scenario LoadScenario(const std::string& name_or_path, std::optional<Execution> execution) {
  ScenarioConfig c = LoadScenarioConfig(ResolveScenarioPath(name_or_path));
  if (execution) c.goal.hold = *execution == Execution::kGoalHeld;
  return Scenario(std::move(c));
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
