#include "render/render.h"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include <GL/osmesa.h>
#include <png.h>

#include "evaluator/replay.h"
#include "planner/base/verdict.h"
#include "planner/sim/assess.h"
#include "planner/sim/parallel.h"

namespace rcap {
namespace {

double Ms(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - since).count();
}

// Geoms of the fixture: those on the body holding the goal site and on its descendants.
bool OnFixture(const mjModel& m, int geom, int fixture_body) {
  for (int b = m.geom_bodyid[geom]; b > 0; b = m.body_parentid[b]) {
    if (b == fixture_body) return true;
  }
  return false;
}

}  // namespace

CameraView ParseCameraView(const std::string& text, const std::string& option) {
  if (text == "part") return CameraView::kPart;
  if (text == "wide") return CameraView::kWide;
  throw std::invalid_argument(option + " must be 'part' or 'wide', not '" + text + "'");
}

std::array<int, 2> ParseFrameSize(const std::string& text, const std::string& option) {
  int w = 0, h = 0, used = 0;
  if (std::sscanf(text.c_str(), "%dx%d%n", &w, &h, &used) != 2 || used != static_cast<int>(text.size()) ||
      w < 16 || h < 16 || w > 4096 || h > 4096) {
    throw std::invalid_argument(option + " must be WxH with 16 <= W, H <= 4096 (e.g. 640x480), not '" + text + "'");
  }
  return {w, h};
}

struct FrameRenderer::Gl {
  OSMesaContext context = nullptr;
  std::vector<unsigned char> buffer;
  mjvScene scene;
  mjvCamera camera;
  mjvOption option;
  mjrContext con;
  ~Gl() {
    mjr_freeContext(&con);
    mjv_freeScene(&scene);
    if (context) OSMesaDestroyContext(context);
  }
};

FrameRenderer::FrameRenderer(const Scenario& s, const ModelParams& params, const RenderOptions& options)
    : scenario_(s), options_(options), model_(CopyModel(s.model())), gl_(std::make_unique<Gl>()) {
  mjModel* m = model_.get();
  s.ApplyParams(params, m);
  const int fixture = m->site_bodyid[s.goal_site()];
  for (int g = 0; g < m->ngeom; ++g) {
    const bool part = std::find(s.part_geoms().begin(), s.part_geoms().end(), g) != s.part_geoms().end();
    if (part && options.part_rgba[3] >= 0) std::copy(options.part_rgba.begin(), options.part_rgba.end(), m->geom_rgba + 4 * g);
    if (!part && fixture > 0 && OnFixture(*m, g, fixture)) m->geom_rgba[4 * g + 3] = options.fixture_alpha;
  }
  m->vis.global.offwidth = options.width;
  m->vis.global.offheight = options.height;
  m->vis.headlight.ambient[0] = m->vis.headlight.ambient[1] = m->vis.headlight.ambient[2] = 0.25f;
  m->vis.headlight.diffuse[0] = m->vis.headlight.diffuse[1] = m->vis.headlight.diffuse[2] = 0.45f;
  data_ = MakeData(*m);

  Gl& gl = *gl_;
  gl.context = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
  if (!gl.context) throw std::runtime_error("OSMesa: cannot create a GL context (OSMesaCreateContextExt failed)");
  gl.buffer.resize(static_cast<std::size_t>(options.width) * options.height * 4);
  if (!OSMesaMakeCurrent(gl.context, gl.buffer.data(), GL_UNSIGNED_BYTE, options.width, options.height)) {
    throw std::runtime_error("OSMesa: cannot make the GL context current (OSMesaMakeCurrent failed)");
  }
  mjv_defaultScene(&gl.scene);
  mjv_defaultCamera(&gl.camera);
  mjv_defaultOption(&gl.option);
  mjr_defaultContext(&gl.con);
  mjv_makeScene(m, &gl.scene, 2000);
  mjr_makeContext(m, &gl.con, mjFONTSCALE_100);
  mjr_setBuffer(mjFB_OFFSCREEN, &gl.con);
  if (gl.con.currentBuffer != mjFB_OFFSCREEN || gl.con.offWidth < options.width || gl.con.offHeight < options.height) {
    throw std::runtime_error("MuJoCo: the offscreen buffer is not available at " + std::to_string(options.width) + "x" +
                             std::to_string(options.height));
  }
  // A free camera aimed at the opening (the goal site raised to the fixture's top and a bit above), or
  // at the arm from further away.
  mj_resetData(m, data_.get());
  mj_kinematics(m, data_.get());
  const mjtNum* goal = data_->site_xpos + 3 * s.goal_site();
  gl.camera.type = mjCAMERA_FREE;
  if (options.camera == CameraView::kPart) {
    gl.camera.lookat[0] = goal[0];
    gl.camera.lookat[1] = goal[1];
    gl.camera.lookat[2] = goal[2] + 0.035;
    gl.camera.distance = 0.24;
    gl.camera.azimuth = 115;
    gl.camera.elevation = -12;
  } else {
    gl.camera.lookat[0] = 0.5 * goal[0];
    gl.camera.lookat[1] = 0.5 * goal[1];
    gl.camera.lookat[2] = 0.4;
    gl.camera.distance = 1.35;
    gl.camera.azimuth = 120;
    gl.camera.elevation = -18;
  }
  rgb_.resize(static_cast<std::size_t>(options.width) * options.height * 3);
}

FrameRenderer::~FrameRenderer() = default;

const std::vector<unsigned char>& FrameRenderer::Render(const mjData& d, const std::string& overlay) {
  const mjModel* m = model_.get();
  mjData* v = data_.get();
  std::copy(d.qpos, d.qpos + m->nq, v->qpos);
  std::copy(d.mocap_pos, d.mocap_pos + 3 * m->nmocap, v->mocap_pos);
  std::copy(d.mocap_quat, d.mocap_quat + 4 * m->nmocap, v->mocap_quat);
  v->time = d.time;
  mj_kinematics(m, v);
  mj_camlight(m, v);
  Gl& gl = *gl_;
  OSMesaMakeCurrent(gl.context, gl.buffer.data(), GL_UNSIGNED_BYTE, options_.width, options_.height);
  mjv_updateScene(m, v, &gl.option, nullptr, &gl.camera, mjCAT_ALL, &gl.scene);
  // A key light from above and in front of the camera (the models have none).
  if (gl.scene.nlight < mjMAXLIGHT) {
    mjvLight& light = gl.scene.lights[gl.scene.nlight++];
    std::memset(&light, 0, sizeof(light));
    const float dir[3] = {-0.3f, 0.5f, -1.0f};
    const float n = std::sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
    for (int i = 0; i < 3; ++i) {
      light.dir[i] = dir[i] / n;
      light.pos[i] = static_cast<float>(gl.camera.lookat[i]) - light.dir[i];
      light.ambient[i] = 0.1f;
      light.diffuse[i] = 0.6f;
      light.specular[i] = 0.2f;
    }
    light.attenuation[0] = 1;
    light.cutoff = 180;
    light.directional = 1;
    light.castshadow = 0;
  }
  const mjrRect viewport{0, 0, options_.width, options_.height};
  mjr_render(viewport, &gl.scene, &gl.con);
  if (options_.overlay && !overlay.empty()) {
    mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, viewport, overlay.c_str(), nullptr, &gl.con);
  }
  std::vector<unsigned char> bottom_up(rgb_.size());
  mjr_readPixels(bottom_up.data(), nullptr, viewport, &gl.con);
  const std::size_t row = static_cast<std::size_t>(options_.width) * 3;
  for (int y = 0; y < options_.height; ++y) {
    std::memcpy(rgb_.data() + y * row, bottom_up.data() + (options_.height - 1 - y) * row, row);
  }
  return rgb_;
}

Eigen::Vector2d FrameRenderer::Project(const Eigen::Vector3d& world) const {
  const mjvGLCamera c = mjv_averageCamera(&gl_->scene.camera[0], &gl_->scene.camera[1]);
  const Eigen::Vector3d pos(c.pos[0], c.pos[1], c.pos[2]), forward(c.forward[0], c.forward[1], c.forward[2]),
      up(c.up[0], c.up[1], c.up[2]);
  const Eigen::Vector3d right = forward.cross(up);
  const Eigen::Vector3d v = world - pos;
  const double z = v.dot(forward);
  // mjr_render's frustum: left/right from the aspect ratio around frustum_center.
  const double aspect = static_cast<double>(options_.width) / options_.height;
  const double half_w = 0.5 * aspect * (c.frustum_top - c.frustum_bottom);
  const double half_h = 0.5 * (c.frustum_top - c.frustum_bottom);
  const double x_ndc = (c.frustum_near * v.dot(right) / z - c.frustum_center) / half_w;
  const double y_ndc = (c.frustum_near * v.dot(up) / z - 0.5 * (c.frustum_top + c.frustum_bottom)) / half_h;
  return {0.5 * (x_ndc + 1) * options_.width, 0.5 * (1 - y_ndc) * options_.height};
}

Eigen::Vector3d FrameRenderer::TipPosition() const {
  return Eigen::Map<const Eigen::Vector3d>(data_->site_xpos + 3 * scenario_.tip_site());
}

void WritePng(const std::string& path, const unsigned char* rgb, int width, int height) {
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) throw std::runtime_error(path + ": cannot write (" + std::strerror(errno) + ")");
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    std::fclose(f);
    throw std::runtime_error(path + ": libpng could not write the frame");
  }
  png_init_io(png, f);
  png_set_compression_level(png, 3);
  png_set_IHDR(png, info, width, height, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < height; ++y) png_write_row(png, const_cast<unsigned char*>(rgb) + static_cast<std::size_t>(y) * width * 3);
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  if (std::fclose(f) != 0) throw std::runtime_error(path + ": cannot write (" + std::strerror(errno) + ")");
}

Eigen::Vector3d TipInGoalFrame(const Scenario& s, const mjData& d) {
  const Eigen::Map<const Eigen::Vector3d> tip(d.site_xpos + 3 * s.tip_site());
  const Eigen::Map<const Eigen::Vector3d> goal(d.site_xpos + 3 * s.goal_site());
  const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> r(d.site_xmat + 9 * s.goal_site());
  return r.transpose() * (tip - goal);
}

int ReplayFrameBound(int steps, double dt_s, double fps) {
  return 2 + static_cast<int>(std::floor(steps * dt_s * fps + 1e-9));
}

double CappedFps(int steps, double dt_s, double fps, int max_frames) {
  if (max_frames < 3) throw std::invalid_argument("max_frames must be >= 3 (the first and last states and one more)");
  if (ReplayFrameBound(steps, dt_s, fps) <= max_frames || steps <= 0) return fps;
  double capped = (max_frames - 2) / (steps * dt_s);
  while (capped > 0 && ReplayFrameBound(steps, dt_s, capped) > max_frames) capped = std::nextafter(capped, 0.0);
  return capped;
}

ReplayRender RenderReplay(const Scenario& s, const ModelParams& params, const Reference& ref,
                          const RenderOptions& options, double fps, const std::string& frames_dir,
                          const std::function<void(int, int)>& progress) {
  if (!(fps > 0)) throw std::invalid_argument("fps must be positive");
  FrameRenderer renderer(s, params, options);
  const double dt = s.model().opt.timestep;
  const int total_steps = static_cast<int>(ref.points.size());
  const int frames_total = ReplayFrameBound(total_steps, dt, fps);
  ReplayRender out;
  out.frames_csv = "frame,time_s,step,tip_x_mm,tip_y_mm,tip_z_mm,goal_distance_mm\n";
  int last_rendered_step = -1;
  // `time_s`: the frame's time (an execution that ended at its insertion has its clock run on to the
  // reference's end; its last frame shows the time at which it ended).
  const auto frame = [&](const mjData& d, int step, double time_s) {
    char label[160];
    std::snprintf(label, sizeof(label), "t = %.2f s\nfriction %.3g\noffset %.2f, %.2f mm", time_s, params.friction,
                  1e3 * params.offset_x_m, 1e3 * params.offset_y_m);
    const auto t0 = std::chrono::steady_clock::now();
    const std::vector<unsigned char>& rgb = renderer.Render(d, label);
    const double ms = Ms(t0);
    (out.frames == 0 ? out.first_frame_ms : out.render_ms) += ms;
    const auto t1 = std::chrono::steady_clock::now();
    char name[32];
    std::snprintf(name, sizeof(name), "/frame_%05d.png", out.frames);
    WritePng(frames_dir + name, rgb.data(), renderer.width(), renderer.height());
    out.png_ms += Ms(t1);
    const Eigen::Vector3d tip = 1e3 * TipInGoalFrame(s, renderer.data());
    char line[200];
    std::snprintf(line, sizeof(line), "%d,%.6f,%d,%.6f,%.6f,%.6f,%.6f\n", out.frames, time_s, step, tip.x(), tip.y(),
                  tip.z(), 1e3 * s.GoalDistance(renderer.data()));
    out.frames_csv += line;
    last_rendered_step = step;
    ++out.frames;
    if (progress) progress(out.frames, frames_total);
  };
  // Frame 0: the initial state b0, as the evaluator starts every execution.
  const SimState b0 = InitialState(s);
  {
    UniqueMjData d0 = MakeData(s.model());
    ImpedanceState unused;
    b0.Restore(s.model(), d0.get(), &unused);
    frame(*d0, 0, d0->time);
  }
  int next = 1;
  ParticleSimulator sim(s);
  double last_time_s = b0.time_s();
  out.result = sim.Simulate(Particle{b0, params}, ref, [&](const mjModel&, const mjData& d, int steps) {
    last_time_s = d.time;
    if (steps * dt * fps + 1e-9 >= next) {
      frame(d, steps, d.time);
      while (steps * dt * fps + 1e-9 >= next) ++next;
    }
  });
  if (last_rendered_step != out.result.steps) frame(sim.data(), out.result.steps, last_time_s);
  out.outcome = Classify(s, out.result);
  return out;
}

std::vector<TraceSeries> TracePlan(const Scenario& s, const Reference& plan_ref, const Reference& executed_ref,
                                   const std::vector<ModelParams>& particles, int every, int threads) {
  if (every < 1) throw std::invalid_argument("TracePlan: every must be >= 1");
  std::vector<TraceSeries> series;
  for (std::size_t i = 0; i < particles.size(); ++i) {
    TraceSeries t;
    t.kind = "particle";
    t.id = static_cast<int>(i);
    t.params = particles[i];
    series.push_back(t);
  }
  const ParameterRange& mu = s.config().friction;
  int id = 0;
  for (double friction : {mu.eval_min, mu.eval_max}) {
    TraceSeries t;
    t.kind = "replay";
    t.id = id++;
    t.params = s.NominalParams();
    t.params.friction = friction;
    series.push_back(t);
  }
  const SimState b0 = InitialState(s);
  const int n = std::max(1, threads);
  std::vector<std::unique_ptr<ParticleSimulator>> workers;
  std::vector<UniqueMjData> scratch;
  for (int i = 0; i < n; ++i) {
    workers.push_back(std::make_unique<ParticleSimulator>(s));
    scratch.push_back(MakeData(s.model()));
  }
  ParallelFor(0, static_cast<std::int64_t>(series.size()), n, [&](std::int64_t i, int thread) {
    TraceSeries& t = series[i];
    mjData* v = scratch[thread].get();
    const auto sample = [&](const mjModel& m, const mjData& d, double time_s) {
      std::copy(d.qpos, d.qpos + m.nq, v->qpos);
      mj_kinematics(&m, v);
      t.time_s.push_back(time_s);
      t.tip_goal_m.push_back(TipInGoalFrame(s, *v));
    };
    {
      UniqueMjModel m = CopyModel(s.model());
      s.ApplyParams(t.params, m.get());
      UniqueMjData d0 = MakeData(*m);
      ImpedanceState unused;
      b0.Restore(*m, d0.get(), &unused);
      sample(*m, *d0, d0->time);
    }
    const Reference& ref = t.kind == "replay" ? executed_ref : plan_ref;
    double last_time_s = b0.time_s();
    const PropagationResult r = workers[thread]->Simulate(Particle{b0, t.params}, ref,
        [&](const mjModel& m, const mjData& d, int steps) {
          last_time_s = d.time;
          if (steps % every == 0 || steps == static_cast<int>(ref.points.size())) sample(m, d, d.time);
        });
    // An execution that ended at its insertion (goal.end_when_held): its last state, at the time it ended.
    if (r.ended_steps > 0 && r.steps % every != 0) sample(workers[thread]->model(), workers[thread]->data(), last_time_s);
    const ExecutionOutcome o = Classify(s, r);
    t.success = t.kind == "replay" ? o.success : InGoal(r, s.config().goal);
    t.failure = t.kind == "replay" ? o.failure : (t.success ? Failure::kNone : o.failure);
  });
  return series;
}

std::string TraceCsv(std::uint64_t plan, const std::vector<TraceSeries>& series, bool header) {
  std::string out = header ? "plan,kind,id,friction,offset_x_mm,offset_y_mm,success,failure,time_s,tip_x_mm,tip_y_mm,tip_z_mm\n" : "";
  char line[320];
  for (const TraceSeries& t : series) {
    for (std::size_t k = 0; k < t.time_s.size(); ++k) {
      const Eigen::Vector3d& p = t.tip_goal_m[k];
      std::snprintf(line, sizeof(line), "%llu,%s,%d,%.9g,%.6f,%.6f,%d,%s,%.6f,%.6f,%.6f,%.6f\n",
                    static_cast<unsigned long long>(plan), t.kind.c_str(), t.id, t.params.friction,
                    1e3 * t.params.offset_x_m, 1e3 * t.params.offset_y_m, t.success ? 1 : 0, FailureName(t.failure),
                    t.time_s[k], 1e3 * p.x(), 1e3 * p.y(), 1e3 * p.z());
      out += line;
    }
  }
  return out;
}

}  // namespace rcap
