// rcap-render: renders a replay of one plan headless (MuJoCo's renderer on OSMesa): PNG frames, an MP4
// and a GIF (ffmpeg), the tip's track per frame; or re-creates a recorded execution from an outcomes
// row; or, with --trace, writes the part-tip traces of the Fig. 4 view without rendering.
#include <cmath>
#include <cstring>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>

#include <omp.h>
#include <spawn.h>
#include <sys/wait.h>

#include "evaluator/model_check.h"
#include "evaluator/replay.h"
#include "planner/base/atomic_file.h"
#include "planner/base/cli.h"
#include "planner/base/hash.h"
#include "planner/base/progress.h"
#include "planner/base/verdict.h"
#include "planner/sim/model_source.h"
#include "render/render.h"

extern char** environ;

namespace po = boost::program_options;
namespace fs = std::filesystem;

namespace {

// Runs `args` (args[0] looked up on PATH) and waits; returns its exit status, 127 if it cannot start.
int RunProgram(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawnp(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0) return 127;
  int status = 0;
  if (waitpid(pid, &status, 0) != pid) return 127;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

void Ffmpeg(const std::vector<std::string>& args, const std::string& what) {
  std::vector<std::string> all{"ffmpeg", "-nostdin", "-hide_banner", "-loglevel", "error", "-y"};
  all.insert(all.end(), args.begin(), args.end());
  const int code = RunProgram(all);
  if (code == 127) throw std::runtime_error("ffmpeg not found or not runnable (needed for " + what + "; install ffmpeg or pass --no-video)");
  if (code != 0) throw std::runtime_error("ffmpeg failed (exit " + std::to_string(code) + ") making " + what);
}

std::pair<double, double> ParseOffset(const std::string& text) {
  double x = 0, y = 0;
  int used = 0;
  if (std::sscanf(text.c_str(), "%lf,%lf%n", &x, &y, &used) != 2 || used != static_cast<int>(text.size())) {
    throw po::error("--offset must be X,Y in mm (e.g. 0.3,-0.2), not '" + text + "'");
  }
  rcap::cli::RequireInRange("--offset x (mm)", x, -50, 50);
  rcap::cli::RequireInRange("--offset y (mm)", y, -50, 50);
  return {x, y};
}

// The scenario a plans file was made on, checked as rcap-evaluate checks it, its plans executed as
// they were made (the file's `execution`, as rcap-evaluate replays them by default). Re-creating a
// recorded execution (`replayed`: its outcomes file), the scenario its executions were replayed with:
// their execution mode (rcap-evaluate --execution), their INI text (rcap-evaluate --scenario) and how
// goal-held executions ended (goal.end_when_held), each refused by name when it differs.
rcap::Scenario ScenarioOf(const std::string& plans_path, const rcap::PlanFile& file, const std::string& explicit_name,
                          const std::string& outcomes_path = "", const rcap::OutcomeFileHeader* replayed = nullptr) {
  const rcap::Provenance& made = file.header.provenance;
  const rcap::Execution execution = rcap::ParseExecution(replayed ? replayed->execution : file.header.execution);
  rcap::Scenario s = rcap::LoadScenario(explicit_name.empty() ? made.scenario : explicit_name, execution);
  if (explicit_name.empty() && replayed && s.config().ini_text != replayed->provenance.scenario_ini) {
    throw std::runtime_error(outcomes_path + ": its executions were replayed with a different version of scenario '" +
                             replayed->provenance.scenario + "' than " + s.config().ini_path +
                             " (its INI text differs; rcap-evaluate --scenario?): pass --scenario with that INI");
  }
  if (explicit_name.empty() && !replayed && s.config().ini_text != made.scenario_ini) {
    throw std::runtime_error(plans_path + ": the plans were made with a different version of scenario '" + made.scenario +
                             "' (its INI text differs); pass --scenario to render anyway");
  }
  const int ends = rcap::EndsAtInsertion(s.config().goal) ? 1 : 0;
  if (replayed && replayed->ends_at_insertion < 0) {  // goal-held outcomes written before 2026-12-22
    std::fprintf(stderr,
                 "rcap-render: warning: %s does not record how its goal-held executions ended (a file written before "
                 "2026-12-22); re-creating them as scenario %s says (goal.end_when_held = %s)\n",
                 outcomes_path.c_str(), s.config().ini_path.c_str(), s.config().goal.end_when_held ? "true" : "false");
  }
  if (replayed && replayed->ends_at_insertion >= 0 && replayed->ends_at_insertion != ends) {
    throw std::runtime_error(outcomes_path + ": its goal-held executions " +
                             (replayed->ends_at_insertion ? "ended at the confirmed insertion" : "were held to the plan's end") +
                             " (execution_ends_at_insertion = " + std::to_string(replayed->ends_at_insertion) +
                             "), but scenario " + s.config().ini_path + " says goal.end_when_held = " +
                             (s.config().goal.end_when_held ? "true" : "false"));
  }
  const rcap::ModelCheck check = rcap::CheckPlansModel(plans_path, file.header, rcap::ScenarioModelSource(s));
  if (check.result == rcap::ModelCheck::Result::kDifferent) throw std::runtime_error(check.message);
  return s;
}

const rcap::StoredPlan& PlanAt(const std::string& plans_path, const rcap::PlanFile& file, std::int64_t k) {
  if (k < 0 || k >= static_cast<std::int64_t>(file.plans.size())) {
    throw std::runtime_error(plans_path + ": --trajectory " + std::to_string(k) + " is out of range (the file has " +
                             std::to_string(file.plans.size()) + " trajectories, 0.." +
                             std::to_string(static_cast<std::int64_t>(file.plans.size()) - 1) + ")");
  }
  const rcap::StoredPlan& p = file.plans[k];
  if (!p.solved()) {
    throw std::runtime_error(plans_path + ": trajectory " + std::to_string(k) + " is not solved (status " +
                             rcap::StatusName(p.status) + "): there is no plan to render");
  }
  return p;
}

}  // namespace

int main(int argc, char** argv) {
  return rcap::cli::Run("rcap-render", argc, argv, [&] {
    rcap::InstallMujocoHandlers();
    std::string plans_path, outcomes_path, offset_text = "0,0", size_text = "640x480", camera_text = "part", out,
        scenario_name, trace_path;
    std::int64_t trajectory = 0, execution = -1;
    double friction = 0, fps = 30, settle = 0;
    int trace_every = 2, threads = 0, max_frames = 0;
    bool no_video = false, overwrite = false;
    po::options_description desc(
        "Usage: rcap-render --plans P [--trajectory K] [--friction MU] [--offset X,Y] --out DIR\n"
        "       rcap-render --outcomes O --execution I --out DIR\n"
        "       rcap-render --plans P [--trajectory K] --trace FILE.csv\nOptions");
    desc.add_options()("help,h", "show this help")(
        "plans", po::value(&plans_path), "plans file (rcap-plan); with --outcomes: instead of the one it records")(
        "trajectory", po::value(&trajectory), "trajectory index in the plans file (default 0; --trace: every solved one)")(
        "friction", po::value(&friction), "part friction (default: the scenario's nominal)")(
        "offset", po::value(&offset_text)->default_value("0,0"), "grasp offset X,Y in mm")(
        "settle-time", po::value(&settle), "hold after the plan, s (default: the scenario's goal.settle_time_s)")(
        "outcomes", po::value(&outcomes_path), "outcomes file (rcap-evaluate): re-create a recorded execution")(
        "execution", po::value(&execution), "row of the outcomes file to re-create (0-based)")(
        "scenario", po::value(&scenario_name), "scenario to replay on (default: the one the plans were made on)")(
        "fps", po::value(&fps)->default_value(30), "frames per simulated second")(
        "max-frames", po::value(&max_frames)->default_value(0),
        "at most N frames (>= 3): a long replay is drawn at a lower frame rate, the video still in real time (0: no "
        "limit)")(
        "size", po::value(&size_text)->default_value("640x480"), "frame size WxH in pixels")(
        "camera", po::value(&camera_text)->default_value("part"), "part (the part and the opening) | wide (the arm)")(
        "no-video", po::bool_switch(&no_video), "PNG frames only (no MP4 and GIF, no ffmpeg)")(
        "overwrite", po::bool_switch(&overwrite), "replace DIR if it holds an earlier rcap-render output")(
        "out", po::value(&out), "output directory (written as DIR.tmp, renamed when complete)")(
        "trace", po::value(&trace_path), "write part-tip traces (belief particles and friction-extreme replays) as CSV")(
        "trace-every", po::value(&trace_every)->default_value(2), "--trace: sample every N simulation steps")(
        "threads", po::value(&threads)->default_value(0), "--trace: OpenMP threads (0: default)");
    po::variables_map vm;
    if (!rcap::cli::ParseCommandLine(argc, argv, desc, &vm)) return rcap::cli::kExitOk;
    const bool from_outcomes = vm.count("outcomes") > 0, tracing = vm.count("trace") > 0;
    if (from_outcomes != (vm.count("execution") > 0)) throw po::error("--outcomes and --execution go together");
    if (from_outcomes && tracing) throw po::error("--trace takes --plans, not --outcomes");
    if (from_outcomes && (vm.count("friction") || vm.count("trajectory") || !vm["offset"].defaulted() || vm.count("settle-time"))) {
      throw po::error("--outcomes re-creates a recorded execution: its row fixes --trajectory, --friction, --offset and --settle-time");
    }
    if (!from_outcomes && plans_path.empty()) throw po::error("give --plans P (or --outcomes O --execution I)");
    if (tracing == (vm.count("out") > 0)) throw po::error(tracing ? "--trace writes a file: no --out" : "--out DIR is required");
    if (vm.count("friction")) rcap::cli::RequireInRange("--friction", friction, 1e-6, 100);
    if (vm.count("settle-time")) rcap::cli::RequireInRange("--settle-time", settle, 0, 3600);
    rcap::cli::RequireInRange("--fps", fps, 1, 1000);
    if (max_frames != 0 && (max_frames < 3 || max_frames > 10000000)) {
      throw po::error("--max-frames must be 0 (no limit) or in [3, 10000000], got " + std::to_string(max_frames));
    }
    if (trace_every < 1 || trace_every > 100000) throw po::error("--trace-every must be in [1, 100000]");
    rcap::cli::RequireThreads(threads);
    const auto [offset_x_mm, offset_y_mm] = ParseOffset(offset_text);
    rcap::RenderOptions options;
    try {
      const std::array<int, 2> size = rcap::ParseFrameSize(size_text);
      options.width = size[0];
      options.height = size[1];
      options.camera = rcap::ParseCameraView(camera_text);
    } catch (const std::invalid_argument& e) {
      throw po::error(e.what());
    }
    if (tracing) rcap::cli::CheckOutputPath("--trace", trace_path, {{"--plans", plans_path}});
    std::string tmp;
    if (!tracing) {
      while (out.size() > 1 && out.back() == '/') out.pop_back();
      rcap::cli::CheckOutputPath("--out", out + "/render.txt", {{"--plans", plans_path}, {"--outcomes", outcomes_path}});
      std::error_code ec;
      if (fs::exists(out, ec) && !(fs::is_directory(out, ec) && fs::is_empty(out, ec))) {
        if (!overwrite) throw po::error("--out " + out + " exists: pass --overwrite to replace an earlier rendering");
        if (!fs::exists(fs::path(out) / "render.txt", ec)) {
          throw po::error("--out " + out + " exists and holds no render.txt: not an rcap-render output, not replaced");
        }
      }
      tmp = out + ".tmp";
    }

    // What to simulate: a plan under chosen parameters, or an outcomes row.
    rcap::OutcomeTable table;
    if (from_outcomes) {
      table = rcap::ReadOutcomeFile(outcomes_path);
      if (execution < 0 || execution >= static_cast<std::int64_t>(table.rows.size())) {
        throw std::runtime_error(outcomes_path + ": --execution " + std::to_string(execution) + " is out of range (the file has " +
                                 std::to_string(table.rows.size()) + " executions)");
      }
      if (plans_path.empty()) {
        plans_path = table.header.plans_file;
        if (!fs::exists(plans_path) && fs::exists(fs::path(outcomes_path).parent_path() / fs::path(plans_path).filename())) {
          plans_path = (fs::path(outcomes_path).parent_path() / fs::path(plans_path).filename()).string();
        }
      }
      if (!fs::exists(plans_path)) {
        throw std::runtime_error(outcomes_path + ": its plans file " + plans_path + " does not exist (pass --plans)");
      }
      if (rcap::FileHash(plans_path) != table.header.plans_hash) {
        throw std::runtime_error(plans_path + " is not the plans file " + outcomes_path + " was evaluated on (its hash differs)");
      }
    }
    const rcap::PlanFile file = rcap::ReadPlanFile(plans_path);
    const rcap::Scenario s = from_outcomes ? ScenarioOf(plans_path, file, scenario_name, outcomes_path, &table.header)
                                           : ScenarioOf(plans_path, file, scenario_name);

    if (tracing) {
      std::string csv;
      const double hold = vm.count("settle-time") ? settle : s.config().goal.settle_time_s;
      int traced = 0;
      if (vm.count("trajectory")) PlanAt(plans_path, file, trajectory);  // throws naming what is wrong
      for (std::size_t k = 0; k < file.plans.size(); ++k) {
        if (vm.count("trajectory") ? static_cast<std::int64_t>(k) != trajectory : !file.plans[k].solved()) continue;
        const rcap::StoredPlan& p = file.plans[k];
        const std::vector<rcap::TraceSeries> series =
            rcap::TracePlan(s, p.reference, rcap::ExecutedReference(p, hold), p.particles, trace_every,
                            threads > 0 ? threads : omp_get_max_threads());
        csv += rcap::TraceCsv(p.index, series, traced == 0);
        ++traced;
      }
      if (traced == 0) throw std::runtime_error(plans_path + ": no solved trajectory to trace");
      rcap::WriteFileAtomically(trace_path, csv);
      std::cout << "wrote " << trace_path << " (" << traced << " plans)\n";
      return rcap::cli::kExitOk;
    }

    const rcap::StoredPlan* plan = nullptr;
    rcap::ModelParams params = s.NominalParams();
    double hold = s.config().goal.settle_time_s;
    const rcap::ExecutionOutcome* row = nullptr;
    if (from_outcomes) {
      row = &table.rows[execution];
      for (const rcap::StoredPlan& p : file.plans) {
        if (static_cast<std::int64_t>(p.index) == row->plan) plan = &p;
      }
      if (!plan) throw std::runtime_error(outcomes_path + ": execution " + std::to_string(execution) + " names plan " +
                                          std::to_string(row->plan) + ", which " + plans_path + " does not hold");
      params = row->params;
      hold = table.header.settle_time_s;
    } else {
      plan = &PlanAt(plans_path, file, trajectory);
      if (vm.count("friction")) params.friction = friction;
      params.offset_x_m = 1e-3 * offset_x_mm;
      params.offset_y_m = 1e-3 * offset_y_mm;
      if (vm.count("settle-time")) hold = settle;
    }
    const rcap::Reference ref = rcap::ExecutedReference(*plan, hold);
    if (max_frames > 0) fps = rcap::CappedFps(static_cast<int>(ref.points.size()), s.model().opt.timestep, fps, max_frames);

    std::error_code ec;
    fs::remove_all(tmp, ec);
    fs::create_directories(fs::path(tmp) / "frames");
    try {
      rcap::cli::ProgressLine progress("rcap-render");
      const rcap::ReplayRender r = rcap::RenderReplay(s, params, ref, options, fps, tmp + "/frames", [&](int done, int total) {
        progress.Print("frame " + std::to_string(done) + "/" + std::to_string(total), done == total);
      });
      progress.Done();
      if (row) {
        const rcap::ExecutionOutcome& o = r.outcome;
        const bool same = o.success == row->success && o.failure == row->failure &&
                          std::memcmp(&o.goal_distance_m, &row->goal_distance_m, sizeof(double)) == 0 &&
                          std::memcmp(&o.peak_torque_ratio, &row->peak_torque_ratio, sizeof(double)) == 0;
        if (!same) {
          throw std::runtime_error(outcomes_path + ": the re-simulated execution " + std::to_string(execution) +
                                   " differs from its record (" + rcap::FailureName(o.failure) + " vs " +
                                   rcap::FailureName(row->failure) + "): a different build or model?");
        }
      }
      if (!no_video) {
        const std::string in = tmp + "/frames/frame_%05d.png", rate = rcap::cli::Format("%g", fps);
        Ffmpeg({"-framerate", rate, "-i", in, "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-c:v", "libx264", "-pix_fmt",
                "yuv420p", "-movflags", "+faststart", tmp + "/video.mp4"}, "the MP4");
        const std::string gif_fps = rcap::cli::Format("%g", std::min(fps, 10.0));
        const int gif_width = std::min(options.width, 320);
        Ffmpeg({"-framerate", rate, "-i", in, "-vf",
                "fps=" + gif_fps + ",scale=" + std::to_string(gif_width) +
                    ":-1:flags=lanczos,split[a][b];[a]palettegen=max_colors=64[p];[b][p]paletteuse",
                tmp + "/video.gif"}, "the GIF");
      }
      const int later = std::max(1, r.frames - 1);
      std::ostringstream info;
      info << "scenario: " << s.name() << "\n"
           << "execution_mode: " << rcap::ExecutionName(rcap::ExecutionOf(s.config().goal.hold)) << "\n"
           << "ends_at_insertion: " << (rcap::EndsAtInsertion(s.config().goal) ? 1 : 0) << "\n"
           << "plans: " << plans_path << "\n"
           << "trajectory: " << plan->index << "\n";
      if (row) info << "outcomes: " << outcomes_path << "\nexecution: " << execution << "\n";
      info << "friction: " << rcap::cli::Format("%.17g", params.friction) << "\n"
           << "offset_x_mm: " << rcap::cli::Format("%.6f", 1e3 * params.offset_x_m) << "\n"
           << "offset_y_mm: " << rcap::cli::Format("%.6f", 1e3 * params.offset_y_m) << "\n"
           << "settle_time_s: " << hold << "\n"
           << "success: " << (r.outcome.success ? 1 : 0) << "\n"
           << "failure: " << rcap::FailureName(r.outcome.failure) << "\n"
           << "goal_distance_mm: " << rcap::cli::Format("%.6f", 1e3 * r.outcome.goal_distance_m) << "\n"
           << "steps: " << r.result.steps << "\n"
           << "duration_s: " << rcap::cli::Format("%.3f", r.result.steps * s.model().opt.timestep) << "\n"
           << "frames: " << r.frames << "\n"
           << "fps: " << fps << "\n"
           << "size: " << options.width << "x" << options.height << "\n"
           << "camera: " << camera_text << "\n"
           << "first_frame_ms: " << rcap::cli::Format("%.1f", r.first_frame_ms) << "\n"
           << "render_ms_per_frame: " << rcap::cli::Format("%.2f", r.render_ms / later) << "\n"
           << "png_ms_per_frame: " << rcap::cli::Format("%.2f", r.png_ms / r.frames) << "\n"
           << "video: " << (no_video ? "" : "video.mp4") << "\n"
           << "gif: " << (no_video ? "" : "video.gif") << "\n";
      rcap::WriteFileAtomically(tmp + "/frames.csv", r.frames_csv);
      rcap::WriteFileAtomically(tmp + "/render.txt", info.str());
      fs::remove_all(out, ec);
      fs::rename(tmp, out);
      std::cout << info.str() << "wrote " << out << "/ (" << r.frames << " frames"
                << (no_video ? "" : ", video.mp4, video.gif") << ")\n";
    } catch (...) {
      fs::remove_all(tmp, ec);
      throw;
    }
    return rcap::cli::kExitOk;
  }, mj_versionString());
}
