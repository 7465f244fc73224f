// An off-screen OpenGL context and its framebuffer. OSMesa (Mesa's llvmpipe,
// no display, no GPU) is the one backend today; the interface is all callers
// see, so a surfaceless-EGL backend can join when Mesa drops OSMesa.
#pragma once

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>

namespace wire::render {

class RenderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ContextOptions {
  int width = 1280, height = 720;
  // Rasteriser threads (llvmpipe's LP_NUM_THREADS). Mesa reads it once per
  // process, when the first context is made; 0 rasterises on the caller's thread.
  int threads = 1;
};

class GlContext {
 public:
  virtual ~GlContext() = default;
  int width() const { return width_; }
  int height() const { return height_; }
  // Makes this context current on the calling thread.
  virtual void make_current() = 0;
  // Waits for drawing to finish; returns the frame as RGBA, top row first,
  // width x height x 4 bytes, valid until the next drawing call.
  virtual const uint8_t* finish_frame() = 0;
  // "llvmpipe (LLVM 15.0.6, 256 bits), 1 thread" and the like.
  virtual std::string description() const = 0;

 protected:
  GlContext(int w, int h) : width_(w), height_(h) {}
  int width_, height_;
};

// Throws RenderError when no context can be made (size out of range, Mesa missing).
std::unique_ptr<GlContext> make_gl_context(const ContextOptions& opt);

// The rasteriser thread count in effect for this process (after the first context).
int rasteriser_threads();

}  // namespace wire::render
