// Renders an episode (or the layout) to an MP4 video, PNG frames or a still:
// the simulation runs under a heuristic policy and a frame is drawn whenever
// simulated time reaches the next frame's moment.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "engine/base/fn_ref.hpp"
#include "engine/sim/model.hpp"
#include "engine/sim/metrics.hpp"
#include "engine/policy/policy.hpp"
#include "engine/scenario/scenario.hpp"
#include "render/camera.hpp"

namespace wire::render {

struct RenderJob {
  engine::PolicyKind policy = engine::PolicyKind::greedy;
  uint64_t seed = 0;
  CameraSpec camera;
  int width = 1280, height = 720;
  int fps = 30;
  double duration = 0;   // s of simulated time; 0 = the whole episode
  double speed = 1;      // simulated seconds per second of video
  bool graph_overlay = false;
  bool hud = true;
  std::string video;       // MP4 path; empty for none
  std::string frames_dir;  // PNG frames; empty for none
  int render_threads = 2;  // llvmpipe rasteriser threads (55 -> 81 fps at 720p on 2 cores)
  int encode_threads = 1;
  int crf = 23;
};

struct RenderReport {
  int frames = 0;
  double sim_time = 0;
  double wall_s = 0;
  bool stopped = false;  // the progress callback asked to stop; the video holds what was drawn
  engine::EpisodeMetrics metrics;
  std::vector<std::string> warnings;
  std::string device;   // the renderer and its threads
  std::string encoder;  // empty without a video
};

// Called after each decision with (simulated time, frames so far); returning
// true stops the render early (Ctrl-C), still writing what was drawn.
using RenderProgress = engine::FnRef<bool(double, int)>;

// What decides the episode a video shows, one decision at a time; frames are
// drawn in `each_physics_step`. Without one, job.policy's heuristic runs on a
// Simulation of the renderer's own; `wire render --policy RUN` passes a
// trained policy acting through an Env (tools/, which links the learners).
class EpisodeDriver {
 public:
  virtual ~EpisodeDriver() = default;
  virtual const engine::Simulation& sim() const = 0;
  virtual void step(engine::FnRef<void()> each_physics_step) = 0;
  virtual std::string name() const = 0;  // for the title
};

// Throws RenderError, engine::OutputError (and InputError for a camera naming
// a responder the scenario does not have).
RenderReport render_episode(const engine::ModelPtr& model, const RenderJob& job, RenderProgress progress = nullptr,
                            EpisodeDriver* driver = nullptr);

// The layout at the start of an episode, as a PNG (the pictures in docs/).
RenderReport render_still(const engine::ModelPtr& model, const RenderJob& job, const std::string& png_path);

}  // namespace wire::render
