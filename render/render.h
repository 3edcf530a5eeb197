#pragma once
// Headless rendering of replays with MuJoCo's own renderer on OSMesa (docs/RENDERING.md): PNG frames
// of the same closed-loop simulation the evaluator runs, and the part-tip traces of the Fig. 4 view.
// One-way layering: this library uses sim, formats and the evaluator; nothing uses it.

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <mujoco/mujoco.h>

#include "planner/base/model_params.h"
#include "planner/base/reference.h"
#include "planner/io/outcome_file.h"
#include "planner/sim/mujoco_handle.h"
#include "planner/sim/particles.h"
#include "planner/sim/scenario.h"

namespace rcap {

/// "part": framed on the part and the opening (the fixture transparent); "wide": the whole arm.
enum class CameraView { kPart, kWide };
/// Parses "part" or "wide"; throws std::invalid_argument naming `option` otherwise.
CameraView ParseCameraView(const std::string& text, const std::string& option = "--camera");
/// Parses "WxH" (16 <= W, H <= 4096); throws std::invalid_argument naming `option` otherwise.
std::array<int, 2> ParseFrameSize(const std::string& text, const std::string& option = "--size");

struct RenderOptions {
  int width = 640;
  int height = 480;
  CameraView camera = CameraView::kPart;
  /// Alpha of the fixture's geoms (the body holding the goal site and its children): see-through.
  float fixture_alpha = 0.3f;
  /// Colour of the part's geoms; alpha < 0 keeps the model's colours.
  std::array<float, 4> part_rgba{0.1f, 0.9f, 0.2f, 1.0f};
  /// Draw a text overlay (time etc.) in the frames' top-left corner.
  bool overlay = true;
};

/// An offscreen renderer: its own OSMesa context, its own copy of the scenario model (with the
/// particle's parameters, so the grasp offset shows) and its own mjData for kinematics. Not
/// thread-safe; one per thread. Throws std::runtime_error if no GL context can be made.
class FrameRenderer {
 public:
  FrameRenderer(const Scenario& s, const ModelParams& params, const RenderOptions& options);
  ~FrameRenderer();
  FrameRenderer(const FrameRenderer&) = delete;
  FrameRenderer& operator=(const FrameRenderer&) = delete;

  /// Renders the configuration (qpos, mocap) of `d`, a state of the scenario's model; kinematics are
  /// recomputed on the renderer's own data, so `d` is only read. Returns RGB, rows from the top.
  const std::vector<unsigned char>& Render(const mjData& d, const std::string& overlay = "");
  /// Where a world point appears in the last rendered frame: (column, row from the top), in pixels.
  Eigen::Vector2d Project(const Eigen::Vector3d& world) const;
  /// The part tip's world position in the last rendered configuration.
  Eigen::Vector3d TipPosition() const;
  /// The renderer's data: the kinematics of the last rendered configuration.
  const mjData& data() const { return *data_; }
  int width() const { return options_.width; }
  int height() const { return options_.height; }

 private:
  struct Gl;
  const Scenario& scenario_;
  RenderOptions options_;
  UniqueMjModel model_;
  UniqueMjData data_;
  std::unique_ptr<Gl> gl_;
  std::vector<unsigned char> rgb_;
};

/// Writes RGB pixels (rows from the top) as a PNG (libpng); throws std::runtime_error naming `path`.
void WritePng(const std::string& path, const unsigned char* rgb, int width, int height);

/// The tip of the part in the goal site's frame (m; z > 0 above the goal, along the hole axis), from
/// current kinematics in `d`.
Eigen::Vector3d TipInGoalFrame(const Scenario& s, const mjData& d);

struct ReplayRender {
  PropagationResult result;
  ExecutionOutcome outcome;  ///< Classify(result): the evaluator's verdict
  int frames = 0;
  double render_ms = 0.0;  ///< total time in mjr_render + readPixels (first frame excluded below)
  double first_frame_ms = 0.0;
  double png_ms = 0.0;
  std::string frames_csv;  ///< frame,time_s,step,tip_x_mm,tip_y_mm,tip_z_mm,goal_distance_mm
};

/// Simulates `params` from the scenario's initial state through `ref` (exactly as the evaluator's
/// ParticleSimulator does) and renders the state at t = 0 and every 1/fps s after it, plus the last
/// state, into frames_dir/frame_NNNNN.png. `progress(frames_done, frames_total)` is called per frame.
/// The frames RenderReplay draws at most for a replay of `steps` simulation steps of `dt_s`: the
/// initial state, one per 1/fps of simulated time, and the last state.
int ReplayFrameBound(int steps, double dt_s, double fps);
/// The frame rate that keeps a replay within `max_frames` frames (>= 3): `fps` if it already does,
/// else the rate at which ReplayFrameBound is max_frames (the video then plays in real time, with
/// fewer frames). Throws std::invalid_argument for max_frames < 3.
double CappedFps(int steps, double dt_s, double fps, int max_frames);

ReplayRender RenderReplay(const Scenario& s, const ModelParams& params, const Reference& ref,
                          const RenderOptions& options, double fps, const std::string& frames_dir,
                          const std::function<void(int, int)>& progress = {});

/// One row of a part-tip trace: which simulation (a planning particle or a replay), its friction
/// and offsets, and the tip in the goal frame over time.
struct TraceSeries {
  std::string kind;  ///< "particle" (the plan's belief, through the plan) or "replay" (plan + settle hold)
  int id = 0;
  ModelParams params;
  std::vector<double> time_s;
  std::vector<Eigen::Vector3d> tip_goal_m;
  bool success = false;  ///< replays: the evaluator's verdict; particles: in the goal at the plan's end
  Failure failure = Failure::kNone;
};

/// The Fig. 4 view of one plan: its belief particles through the plan, and replays at the
/// evaluation interval's friction extremes (nominal offset) through the executed reference, sampled
/// every `every` steps. Runs on `threads` OpenMP threads; results independent of the count.
std::vector<TraceSeries> TracePlan(const Scenario& s, const Reference& plan_ref, const Reference& executed_ref,
                                   const std::vector<ModelParams>& particles, int every, int threads);
/// CSV: plan,kind,id,friction,offset_x_mm,offset_y_mm,success,failure,time_s,tip_x_mm,tip_y_mm,tip_z_mm
std::string TraceCsv(std::uint64_t plan, const std::vector<TraceSeries>& series, bool header);

}  // namespace rcap
