// GlContext on OSMesa: the framebuffer is a plain buffer we own.
#include "render/gl.hpp"
// clang-format off
#include <GL/osmesa.h>
// clang-format on

#include <cstdlib>
#include <mutex>
#include <string>
#include <vector>

#include "render/gl_context.hpp"

namespace wire::render {
namespace {

std::once_flag g_threads_once;
int g_threads = -1;

// llvmpipe reads LP_NUM_THREADS when OSMesa makes its screen (the first
// context); setting it later changes nothing, so the first caller decides.
void set_rasteriser_threads(int threads) {
  std::call_once(g_threads_once, [threads] {
    g_threads = threads;
    ::setenv("LP_NUM_THREADS", std::to_string(threads).c_str(), 1);
  });
}

class OsmesaContext final : public GlContext {
 public:
  OsmesaContext(int w, int h) : GlContext(w, h), pixels_(static_cast<size_t>(w) * h * 4) {
    const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24, OSMESA_STENCIL_BITS, 0,
                           OSMESA_PROFILE, OSMESA_COMPAT_PROFILE, 0};
    ctx_ = OSMesaCreateContextAttribs(attribs, nullptr);
    if (!ctx_) throw RenderError("cannot create an OSMesa context (is libosmesa6 installed?)");
    make_current();
    OSMesaPixelStore(OSMESA_Y_UP, 0);  // row 0 of the buffer is the top row
  }
  ~OsmesaContext() override { OSMesaDestroyContext(ctx_); }

  void make_current() override {
    if (!OSMesaMakeCurrent(ctx_, pixels_.data(), GL_UNSIGNED_BYTE, width_, height_))
      throw RenderError("cannot make the OSMesa context current");
  }

  const uint8_t* finish_frame() override {
    glFinish();
    return pixels_.data();
  }

  std::string description() const override {
    const auto* r = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    return std::string(r ? r : "unknown renderer") + ", " + std::to_string(rasteriser_threads()) + " thread" +
           (rasteriser_threads() == 1 ? "" : "s");
  }

 private:
  OSMesaContext ctx_ = nullptr;
  std::vector<uint8_t> pixels_;
};

}  // namespace

std::unique_ptr<GlContext> make_gl_context(const ContextOptions& opt) {
  if (opt.width < 16 || opt.height < 16 || opt.width > 8192 || opt.height > 8192)
    throw RenderError("frame size " + std::to_string(opt.width) + "x" + std::to_string(opt.height) +
                      " is out of range (16 to 8192 pixels a side)");
  if (opt.threads < 0 || opt.threads > 64) throw RenderError("rasteriser threads must be 0 to 64");
  set_rasteriser_threads(opt.threads);
  return std::make_unique<OsmesaContext>(opt.width, opt.height);
}

int rasteriser_threads() { return g_threads; }

}  // namespace wire::render
