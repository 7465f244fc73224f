// Rendering: frames per second of wire's scene (layout A 3x6 after 90 s of a
// greedy episode), render only and render + H.264 encode, beside a bare
// OSMesa loop drawing the very same triangles (one buffer each for culled,
// double-sided and blended ones) and feeding the same encoder; and a whole episode
// video (simulate + render + encode) as frames/s and times real time.
// llvmpipe fixes its thread count per process, so run once per count:
//
//   WIRE_BENCH_THREADS=1 build/bench/render_bench
//   WIRE_BENCH_THREADS=2 build/bench/render_bench
// GL prototypes before OSMesa pulls in GL/gl.h.
#include "render/gl.hpp"
// clang-format off
#include <GL/osmesa.h>
// clang-format on
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <memory>

#include "engine/layout/layout.hpp"
#include "engine/policy/policy.hpp"
#include "engine/scenario/scenario.hpp"
#include "engine/sim/simulation.hpp"
#include "render/episode_render.hpp"
#include "render/gl_context.hpp"
#include "render/scene.hpp"
#include "render/video_writer.hpp"

namespace {

using namespace wire;

int threads() {
  const char* t = std::getenv("WIRE_BENCH_THREADS");
  return t ? std::atoi(t) : 1;
}

struct World {
  engine::ModelPtr model = engine::Model::load(std::string(WIRE_SOURCE_DIR) + "/scenarios/layout-a-3x6.yaml");
  const engine::Scenario& s = model->scenario;
  engine::Simulation sim{model};
  World() {
    sim.reset(7);
    engine::HeuristicPolicy p(engine::PolicyKind::greedy);
    while (sim.state().time < 90) sim.step(p.act(sim));
  }
};
World& world() {
  static World w;
  return w;
}

std::string tmp_video() { return "/tmp/.wire-render-bench-" + std::to_string(::getpid()) + ".mp4"; }

void report(benchmark::State& state, size_t triangles) {
  // A rate over wall time (the benchmarks use real time: llvmpipe's threads work while this one waits).
  state.counters["fps"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["triangles"] = static_cast<double>(triangles);
  state.SetLabel(std::to_string(render::rasteriser_threads()) + " raster thread(s)");
}

// The scene's triangles of one frame, captured from wire's renderer.
render::FrameGeometry capture(int w, int h) {
  World& wd = world();
  auto ctx = render::make_gl_context({w, h, threads()});
  render::SceneRenderer scene(wd.model, {false, true, "bench", true});
  render::Camera cam({render::CameraKind::iso, 0}, wd.s.floor.size, double(w) / h);
  scene.draw(wd.sim, cam, w, h);
  return scene.last_frame_geometry();
}

// The bare library: an OSMesa context, three vertex buffers, the same state.
void bare(benchmark::State& state, bool encode) {
  const int w = static_cast<int>(state.range(0)), h = static_cast<int>(state.range(1));
  const render::FrameGeometry g = capture(w, h);
  std::vector<uint8_t> pixels(size_t(w) * h * 4);
  OSMesaContext c = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
  OSMesaMakeCurrent(c, pixels.data(), GL_UNSIGNED_BYTE, w, h);
  OSMesaPixelStore(OSMESA_Y_UP, 0);
  GLuint vbo[3];
  glGenBuffers(3, vbo);
  const std::vector<render::Vertex>* parts[3] = {&g.culled, &g.open, &g.blended};
  for (int i = 0; i < 3; ++i) {
    glBindBuffer(GL_ARRAY_BUFFER, vbo[i]);
    glBufferData(GL_ARRAY_BUFFER, parts[i]->size() * sizeof(render::Vertex), parts[i]->data(), GL_STATIC_DRAW);
  }
  render::Camera cam({render::CameraKind::iso, 0}, world().s.floor.size, double(w) / h);
  glMatrixMode(GL_PROJECTION);
  glLoadMatrixf(cam.projection().m.data());
  glMatrixMode(GL_MODELVIEW);
  glLoadMatrixf(cam.view().m.data());
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glEnableClientState(GL_VERTEX_ARRAY);
  glEnableClientState(GL_COLOR_ARRAY);
  std::unique_ptr<render::VideoWriter> video;
  if (encode) video = std::make_unique<render::VideoWriter>(tmp_video(), render::VideoOptions{w, h, 30});
  const size_t tris = (g.culled.size() + g.open.size() + g.blended.size()) / 3;
  for (auto _ : state) {
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    for (int i = 0; i < 3; ++i) {
      if (i == 0) glEnable(GL_CULL_FACE);
      if (i == 1) glDisable(GL_CULL_FACE);
      if (i == 2) glEnable(GL_BLEND), glBlendFunc(GL_SRC_ALPHA, GL_ONE), glDepthMask(GL_FALSE);
      glBindBuffer(GL_ARRAY_BUFFER, vbo[i]);
      glVertexPointer(3, GL_FLOAT, sizeof(render::Vertex), nullptr);
      glColorPointer(4, GL_UNSIGNED_BYTE, sizeof(render::Vertex), reinterpret_cast<void*>(12));
      glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(parts[i]->size()));
    }
    glDisable(GL_BLEND);
    glDepthMask(GL_TRUE);
    glFinish();
    if (video) video->add_frame(pixels.data());
    benchmark::DoNotOptimize(pixels.data());
  }
  if (video) video->finish();
  std::filesystem::remove(tmp_video());
  glDeleteBuffers(3, vbo);
  OSMesaDestroyContext(c);
  report(state, tris);
}

void wire_scene(benchmark::State& state, bool encode) {
  const int w = static_cast<int>(state.range(0)), h = static_cast<int>(state.range(1));
  World& wd = world();
  auto ctx = render::make_gl_context({w, h, threads()});
  render::SceneRenderer scene(wd.model, {false, true, "bench"});
  render::Camera cam({render::CameraKind::iso, 0}, wd.s.floor.size, double(w) / h);
  std::unique_ptr<render::VideoWriter> video;
  if (encode) video = std::make_unique<render::VideoWriter>(tmp_video(), render::VideoOptions{w, h, 30});
  for (auto _ : state) {
    scene.draw(wd.sim, cam, w, h);
    const uint8_t* px = ctx->finish_frame();
    if (video) video->add_frame(px);
    benchmark::DoNotOptimize(px);
  }
  if (video) video->finish();
  std::filesystem::remove(tmp_video());
  report(state, scene.triangles_drawn());
}

void BM_BareRender(benchmark::State& state) { bare(state, false); }
void BM_BareRenderEncode(benchmark::State& state) { bare(state, true); }
void BM_WireRender(benchmark::State& state) { wire_scene(state, false); }
void BM_WireRenderEncode(benchmark::State& state) { wire_scene(state, true); }

// A 20 s stretch of the episode as a 720p, 30 fps video: simulation, frames and encoding.
void BM_WireEpisodeVideo(benchmark::State& state) {
  World& wd = world();
  render::RenderJob job;
  job.seed = 7;
  job.duration = 20;
  job.render_threads = threads();
  job.video = tmp_video();
  render::RenderReport r;
  for (auto _ : state) r = render::render_episode(wd.model, job);
  std::filesystem::remove(tmp_video());
  state.counters["fps"] = r.frames / r.wall_s;
  state.counters["x_real_time"] = r.sim_time / r.wall_s;
}

#define SIZES ->Args({640, 480})->Args({1280, 720})->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3)
BENCHMARK(BM_BareRender) SIZES;
BENCHMARK(BM_WireRender) SIZES;
BENCHMARK(BM_BareRenderEncode) SIZES;
BENCHMARK(BM_WireRenderEncode) SIZES;
BENCHMARK(BM_WireEpisodeVideo)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
