#include "render/frame_check.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

#include "render/gl_context.hpp"

namespace wire::render {

SceneOptions no_hud() {
  SceneOptions o;
  o.hud = false;
  return o;
}

Image render_frame(const engine::Simulation& sim, const CameraSpec& camera, int width, int height,
                   const SceneOptions& opt) {
  auto ctx = make_gl_context({width, height, 1});
  SceneRenderer scene(sim.model(), opt);
  Camera cam(camera, sim.context().s.floor.size, static_cast<double>(width) / height);
  cam.update(sim.state(), 0);
  scene.draw(sim, cam, width, height);
  return image_from_rgba(ctx->finish_frame(), width, height);
}

FrameDiff compare(const Image& a, const Image& b) {
  if (a.width != b.width || a.height != b.height || a.rgb.size() != b.rgb.size()) return {0, 1};
  double sq = 0;
  size_t far = 0;
  for (size_t p = 0; p + 2 < a.rgb.size(); p += 3) {
    int worst = 0;
    for (int c = 0; c < 3; ++c) {
      const int d = int(a.rgb[p + c]) - int(b.rgb[p + c]);
      sq += d * d;
      worst = std::max(worst, std::abs(d));
    }
    far += worst > 48;
  }
  const double mse = sq / static_cast<double>(a.rgb.size());
  FrameDiff d;
  d.psnr = mse > 0 ? 10 * std::log10(255.0 * 255.0 / mse) : std::numeric_limits<double>::infinity();
  d.far_fraction = static_cast<double>(far) / static_cast<double>(a.rgb.size() / 3);
  return d;
}

ColourClass colour_class(Rgb c) {
  const int r = c[0], g = c[1], b = c[2];
  const int hi = std::max({r, g, b}), lo = std::min({r, g, b});
  if (hi - lo < 24 && hi > 110) return ColourClass::floor;  // the greys of floor and aisles
  if (b > r + 50 && b > g + 30) return ColourClass::shelf;
  if (g > 150 && g > r + 60 && g > b + 40) return ColourClass::responder;
  if (r > 200 && g < 0.95 * r && b < 0.55 * r) return ColourClass::fire;  // red through yellow flames
  return ColourClass::other;
}

std::map<std::string, std::string> probe_video(const std::string& path) {
  const std::string cmd = "ffprobe -v error -count_frames -select_streams v:0 -show_entries "
                          "stream=codec_name,width,height,nb_read_frames,duration,pix_fmt -of default=nw=1 '" +
                          path + "' 2>&1";
  std::map<std::string, std::string> out;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return out;
  char line[512];
  while (std::fgets(line, sizeof line, p)) {
    std::string s(line);
    while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
    const size_t eq = s.find('=');
    if (eq != std::string::npos) out[s.substr(0, eq)] = s.substr(eq + 1);
    else out["error"] += s;
  }
  pclose(p);
  return out;
}

int distance(Rgb a, Rgba b) { return std::abs(a[0] - b.r) + std::abs(a[1] - b.g) + std::abs(a[2] - b.b); }

std::string describe(Rgb c) {
  return "pixel (" + std::to_string(c[0]) + ", " + std::to_string(c[1]) + ", " + std::to_string(c[2]) + ")";
}

}  // namespace wire::render
