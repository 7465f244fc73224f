// wire render: episode videos (MP4), PNG frames and layout stills, off-screen.
#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "engine/base/output_file.hpp"
#include "engine/sim/model.hpp"
#include "engine/policy/policy.hpp"
#include "tools/train_target.hpp"
#include "tools/trained_policy.hpp"
#include "engine/scenario/scenario.hpp"
#include "render/episode_render.hpp"
#include "tools/commands.hpp"
#include "tools/progress.hpp"

namespace wire::tools {

namespace {
struct RenderArgs {
  std::string file, policy = "greedy", camera = "iso", size = "1280x720", out, frames, still;
  int fps = 30, threads = 2, encode_threads = 1, crf = 23;
  double duration = 0, speed = 1;
  uint64_t seed = 0;
  bool seed_given = false, graph = false, no_hud = false, force = false;
};

bool parse_size(const std::string& text, int& w, int& h) {
  int n = 0;
  if (std::sscanf(text.c_str(), "%dx%d%n", &w, &h, &n) != 2 || n != static_cast<int>(text.size())) return false;
  return w >= 16 && h >= 16 && w <= 7680 && h <= 4320 && w % 2 == 0 && h % 2 == 0;
}

bool has_extension(const std::string& path, const char* ext) {
  std::string e = std::filesystem::path(path).extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return e == ext;
}

// What is wrong with the outputs asked for, or "": each the right kind of
// file, and no two the same place.
std::string output_clash(const RenderArgs& a) {
  if (!a.out.empty() && !has_extension(a.out, ".mp4")) return "--out " + a.out + ": the video is an MP4; name it .mp4";
  if (!a.still.empty() && !has_extension(a.still, ".png")) return "--still " + a.still + ": the still is a PNG; name it .png";
  std::error_code ec;
  const auto same = [&](const std::string& x, const std::string& y) {
    return !x.empty() && !y.empty() && std::filesystem::weakly_canonical(x, ec) == std::filesystem::weakly_canonical(y, ec);
  };
  if (same(a.out, a.still)) return "--out and --still both name " + a.out;
  if (same(a.out, a.frames) || same(a.still, a.frames)) return "--frames " + a.frames + " is also a file to write";
  const auto inside = [&](const std::string& file) {
    return !file.empty() && !a.frames.empty() &&
           std::filesystem::weakly_canonical(file, ec).parent_path() == std::filesystem::weakly_canonical(a.frames, ec);
  };
  if (inside(a.out) || inside(a.still)) return "--frames " + a.frames + " must hold only frames; write --out and --still elsewhere";
  return "";
}

void print_warnings(const render::RenderReport& r) {
  for (const std::string& w : r.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
}

int run_render(const RenderArgs& a) {
  render::RenderJob job;
  if (!parse_size(a.size, job.width, job.height)) {
    std::fprintf(stderr, "wire render: --size %s: expected WxH, even numbers from 16x16 to 7680x4320\n", a.size.c_str());
    return kUsage;
  }
  try {
    job.camera = render::parse_camera(a.camera);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "wire render: --camera: %s\n", e.what());
    return kUsage;
  }
  if (a.out.empty() && a.frames.empty() && a.still.empty()) {
    std::fprintf(stderr, "wire render: say what to write: --out VIDEO.mp4, --frames DIR or --still PICTURE.png\n");
    return kUsage;
  }
  if (const std::string bad = output_clash(a); !bad.empty()) {
    std::fprintf(stderr, "wire render: %s\n", bad.c_str());
    return kUsage;
  }
  // Every output is checked before any work, so none is written and then another fails.
  if (!a.out.empty()) engine::check_output_file(a.out);
  if (!a.still.empty()) engine::check_output_file(a.still);
  std::optional<engine::OutputDir> frames;
  if (!a.frames.empty()) frames.emplace(a.frames, /*fresh=*/!a.force);
  const engine::Scenario s = engine::load_scenario(a.file);
  const engine::ModelPtr model = engine::Model::make(s);
  print_input_warnings(s, model->layout);
  if (job.camera.kind == render::CameraKind::follow && job.camera.responder >= s.responders.count) {
    std::fprintf(stderr, "wire render: --camera %s: %s has %d responders (follow:0 to follow:%d)\n", a.camera.c_str(),
                 a.file.c_str(), s.responders.count, s.responders.count - 1);
    return kUsage;
  }
  std::unique_ptr<TrainedDriver> trained;
  if (is_run_directory(a.policy)) {
    trained = std::make_unique<TrainedDriver>(model, a.policy, scenario_digest(a.file));
  } else {
    job.policy = engine::parse_policy(a.policy);
  }
  job.seed = a.seed_given ? a.seed : s.seed;
  job.fps = a.fps;
  job.duration = a.duration;
  job.speed = a.speed;
  job.graph_overlay = a.graph;
  job.hud = !a.no_hud;
  job.render_threads = a.threads;
  job.encode_threads = a.encode_threads;
  job.crf = a.crf;

  if (!a.still.empty()) {
    const render::RenderReport r = render::render_still(model, job, a.still);
    print_warnings(r);
    std::printf("%s: still %dx%d (%s camera) written to %s in %.2f s\n", s.name.c_str(), job.width, job.height,
                a.camera.c_str(), a.still.c_str(), r.wall_s);
    if (a.out.empty() && a.frames.empty()) return kOk;
  }
  job.video = a.out;
  job.frames_dir = a.frames;
  install_interrupt_handler();
  const double span = job.duration > 0 ? std::min(job.duration, s.episode.duration) : s.episode.duration;
  Progress progress("render " + s.name, static_cast<long>(std::ceil(span)));
  if (trained) trained->reset(job.seed);
  const render::RenderReport r = render::render_episode(
      model, job,
      [&](double t, int frames) {
        progress.update(static_cast<long>(t), std::to_string(frames) + " frames");
        return interrupted();
      },
      trained.get());
  progress.finish();
  if (frames) frames->keep();  // (a failed render's folder goes only if it holds nothing)
  print_warnings(r);
  const double fps = r.wall_s > 0 ? r.frames / r.wall_s : 0;
  std::printf("%s: %d frames %dx%d, %.1f s simulated, %.1f s wall (%.1f frames/s, %.1fx real time) on %s%s%s\n",
              s.name.c_str(), r.frames, job.width, job.height, r.sim_time, r.wall_s, fps,
              r.wall_s > 0 ? r.sim_time / r.wall_s : 0, r.device.c_str(), r.encoder.empty() ? "" : ", encoder ",
              r.encoder.c_str());
  std::printf("  rate_s %.3f  rate_f %.3f  rate_sf %.3f  loss %.0f\n", r.metrics.rate_s, r.metrics.rate_f,
              r.metrics.rate_sf, r.metrics.loss);
  if (!a.out.empty()) std::printf("  video: %s\n", a.out.c_str());
  if (!a.frames.empty()) std::printf("  frames: %s/frame-NNNNNN.png\n", a.frames.c_str());
  if (r.stopped) {
    std::fprintf(stderr, "wire: interrupted; the video holds the %d frames drawn\n", r.frames);
    return kInterrupted;
  }
  return kOk;
}
}  // namespace

void add_render(CLI::App& app, Action& action) {
  auto a = std::make_shared<RenderArgs>();
  CLI::App* cmd = app.add_subcommand("render", "Render an episode to an MP4 video or PNG frames, or a still of the layout");
  cmd->footer(
      "Renders off-screen with OSMesa (no display, no GPU). The episode runs under --policy; frame k shows\n"
      "simulated time k x speed / fps. Outputs are written under a temporary name and renamed when complete;\n"
      "Ctrl-C stops early and still writes the frames drawn. Examples:\n"
      "  wire render scenarios/layout-a-3x6.yaml --out episode.mp4 --duration 60 --speed 2\n"
      "  wire render scenarios/layout-a-3x6.yaml --camera top --still layout.png --no-hud");
  cmd->add_option("SCENARIO", a->file, "Scenario YAML file")->required();
  cmd->add_option("-p,--policy", a->policy, "idle | greedy | assign | RUN (a run directory of wire train: its best policy)")
      ->check(CLI::Validator(check_policy_name, "POLICY"))
      ->capture_default_str();
  cmd->add_option("-c,--camera", a->camera, "top | iso | follow:N (responder N)")->capture_default_str();
  cmd->add_option("--size", a->size, "Frame size WxH (even numbers)")->capture_default_str();
  cmd->add_option("--fps", a->fps, "Frames per second of video")->check(CLI::Range(1, 240))->capture_default_str();
  cmd->add_option("-d,--duration", a->duration, "Simulated seconds to render (0: the whole episode)")
      ->check(CLI::Range(0.0, 1e6))
      ->capture_default_str();
  cmd->add_option("--speed", a->speed, "Simulated seconds per second of video")->check(CLI::Range(0.01, 1000.0))->capture_default_str();
  add_seed_option(cmd, a->seed, a->seed_given, "Episode seed");
  cmd->add_flag("--graph", a->graph, "Draw G' over the floor (blocked nodes and edges in red)");
  cmd->add_flag("--no-hud", a->no_hud, "Leave out the time, incident and metric overlay");
  cmd->add_option("-o,--out", a->out, "Write an H.264 MP4 video here");
  cmd->add_option("--frames", a->frames, "Write PNG frames into this folder (new or empty, unless --force)");
  cmd->add_flag("--force", a->force, "Write --frames into a folder that already holds files (frames of the same names are replaced)");
  cmd->add_option("--still", a->still, "Write a PNG of the layout at the episode's start");
  cmd->add_option("--threads", a->threads, "Rasteriser threads (llvmpipe LP_NUM_THREADS; 0 = the calling thread)")
      ->check(CLI::Range(0, 64))
      ->capture_default_str();
  cmd->add_option("--encode-threads", a->encode_threads, "H.264 encoder threads")->check(CLI::Range(1, 64))->capture_default_str();
  cmd->add_option("--crf", a->crf, "H.264 quality, 0 (lossless) to 51")->check(CLI::Range(0, 51))->capture_default_str();
  cmd->callback([&action, a] { action = [a] { return run_render(*a); }; });
}

}  // namespace wire::tools
