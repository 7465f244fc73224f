#include "python/frames.hpp"

#include "render/camera.hpp"
#include "render/gl_context.hpp"
#include "render/scene.hpp"

namespace wire::python {

struct FrameRenderer::Impl {
  Impl(engine::ModelPtr model, int w, int h, const render::CameraSpec& spec)
      : ctx(render::make_gl_context({w, h, 1})),
        scene(model, {false, true, model->scenario.name}),
        cam(spec, model->scenario.floor.size, static_cast<double>(w) / h) {}

  std::unique_ptr<render::GlContext> ctx;
  render::SceneRenderer scene;
  render::Camera cam;
  double last_time = -1;  // simulated time of the last frame; < 0 before the first
};

void check_camera(const engine::Model& model, const std::string& camera) {
  const render::CameraSpec spec = render::parse_camera(camera);
  if (spec.kind == render::CameraKind::follow && spec.responder >= model.scenario.responders.count)
    throw std::invalid_argument("camera " + camera + ": the scenario has " +
                                std::to_string(model.scenario.responders.count) + " responders");
}

FrameRenderer::FrameRenderer(engine::ModelPtr model, int width, int height, const std::string& camera) {
  check_camera(*model, camera);
  impl_ = std::make_unique<Impl>(std::move(model), width, height, render::parse_camera(camera));
}

FrameRenderer::~FrameRenderer() = default;
int FrameRenderer::width() const { return impl_->ctx->width(); }
int FrameRenderer::height() const { return impl_->ctx->height(); }

void FrameRenderer::draw(const engine::Simulation& sim, uint8_t* rgb) {
  Impl& m = *impl_;
  m.ctx->make_current();
  const double t = sim.state().time;
  // The follow camera eases toward its responder over the time since the
  // last frame; a new episode (time went back) jumps.
  m.cam.update(sim.state(), m.last_time < 0 || t < m.last_time ? 0 : t - m.last_time);
  m.last_time = t;
  const int w = width(), h = height();
  m.scene.draw(sim, m.cam, w, h);
  const uint8_t* rgba = m.ctx->finish_frame();
  for (size_t p = 0, n = size_t(w) * h; p < n; ++p)
    for (int c = 0; c < 3; ++c) rgb[3 * p + c] = rgba[4 * p + c];
}

}  // namespace wire::python
