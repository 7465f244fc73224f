#include "render/episode_render.hpp"

#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>

#include "engine/base/output_file.hpp"
#include "engine/sim/simulation.hpp"
#include "render/gl_context.hpp"
#include "render/image.hpp"
#include "render/png_io.hpp"
#include "render/scene.hpp"
#include "render/video_writer.hpp"

namespace wire::render {
namespace {

void check_job(const engine::Scenario& s, const RenderJob& job) {
  if (job.camera.kind == CameraKind::follow && job.camera.responder >= s.responders.count)
    throw RenderError("camera follow:" + std::to_string(job.camera.responder) + ": the scenario has " +
                      std::to_string(s.responders.count) + " responders (0 to " + std::to_string(s.responders.count - 1) + ")");
  if (job.fps < 1 || job.fps > 240) throw RenderError("fps must be 1 to 240");
  if (!(job.speed > 0 && job.speed <= 1000)) throw RenderError("speed must be above 0 and at most 1000");
  if (!(job.duration >= 0)) throw RenderError("duration must not be negative");
}

std::string title(const engine::Scenario& s, const std::string& policy, const RenderJob& job) {
  return s.name + "  |  " + policy + "  |  seed " + std::to_string(job.seed);
}

// The default driver: a heuristic on a Simulation of its own.
class HeuristicDriver : public EpisodeDriver {
 public:
  HeuristicDriver(const engine::ModelPtr& model, const RenderJob& job)
      : sim_(model), policy_(job.policy), kind_(job.policy) {
    sim_.reset(job.seed);
    policy_.reset();
  }
  const engine::Simulation& sim() const override { return sim_; }
  void step(engine::FnRef<void()> each) override { sim_.step(policy_.act(sim_), each); }
  std::string name() const override { return engine::to_string(kind_); }

 private:
  engine::Simulation sim_;
  engine::HeuristicPolicy policy_;
  engine::PolicyKind kind_;
};

}  // namespace

RenderReport render_episode(const engine::ModelPtr& model, const RenderJob& job, RenderProgress progress,
                            EpisodeDriver* driver) {
  const engine::Scenario& s = model->scenario;
  check_job(s, job);
  const auto start = std::chrono::steady_clock::now();
  if (!job.frames_dir.empty()) engine::make_output_dir(job.frames_dir);
  auto ctx = make_gl_context({job.width, job.height, job.render_threads});
  std::unique_ptr<VideoWriter> video;
  if (!job.video.empty())
    video = std::make_unique<VideoWriter>(job.video, VideoOptions{job.width, job.height, job.fps, job.encode_threads, job.crf});

  std::optional<HeuristicDriver> heuristic;
  if (!driver) {
    heuristic.emplace(model, job);
    driver = &*heuristic;
  }
  const engine::Simulation& sim = driver->sim();
  SceneRenderer scene(model, {job.graph_overlay, job.hud, title(s, driver->name(), job)});
  Camera cam(job.camera, s.floor.size, static_cast<double>(job.width) / job.height);

  const double span = job.duration > 0 ? std::min(job.duration, s.episode.duration) : s.episode.duration;
  const double frame_dt = job.speed / job.fps;  // simulated seconds between frames
  const int total = static_cast<int>(std::floor(span / frame_dt + 1e-9)) + 1;
  RenderReport rep;
  double last_frame_time = 0;
  auto draw = [&] {
    const double t = sim.state().time;
    cam.update(sim.state(), rep.frames == 0 ? 0 : t - last_frame_time);
    last_frame_time = t;
    scene.draw(sim, cam, job.width, job.height);
    const uint8_t* rgba = ctx->finish_frame();
    if (video) video->add_frame(rgba);
    if (!job.frames_dir.empty()) {
      char name[32];
      std::snprintf(name, sizeof name, "/frame-%06d.png", rep.frames);
      write_png(job.frames_dir + name, image_from_rgba(rgba, job.width, job.height), 1);
    }
    ++rep.frames;
  };
  draw();
  auto each_step = [&] {
    while (rep.frames < total && sim.state().time + 1e-9 >= rep.frames * frame_dt) draw();
  };
  while (rep.frames < total && !sim.done()) {
    driver->step(each_step);
    if (progress && progress(sim.state().time, rep.frames)) {
      rep.stopped = true;
      break;
    }
  }
  if (video) {
    video->finish();
    rep.encoder = video->encoder();
  }
  rep.sim_time = last_frame_time;  // the simulation may have run on to the end of a decision
  rep.metrics = sim.metrics();
  rep.warnings = scene.warnings();
  rep.device = ctx->description();
  rep.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return rep;
}

RenderReport render_still(const engine::ModelPtr& model, const RenderJob& job, const std::string& png_path) {
  const engine::Scenario& s = model->scenario;
  check_job(s, job);
  const auto start = std::chrono::steady_clock::now();
  auto ctx = make_gl_context({job.width, job.height, job.render_threads});
  engine::Simulation sim(model);
  sim.reset(job.seed);
  SceneRenderer scene(model, {job.graph_overlay, job.hud, s.name});
  Camera cam(job.camera, s.floor.size, static_cast<double>(job.width) / job.height);
  cam.update(sim.state(), 0);
  scene.draw(sim, cam, job.width, job.height);
  write_png(png_path, image_from_rgba(ctx->finish_frame(), job.width, job.height));
  RenderReport rep;
  rep.frames = 1;
  rep.warnings = scene.warnings();
  rep.device = ctx->description();
  rep.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return rep;
}

}  // namespace wire::render
