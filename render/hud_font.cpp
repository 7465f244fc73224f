#include "render/hud_font.hpp"

#include <stb_truetype.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

#include "render/gl.hpp"
#include "render/gl_context.hpp"

namespace wire::render {
namespace {
constexpr int kAtlas = 512;
constexpr int kFirst = 32, kCount = 95;  // printable ASCII
constexpr size_t kMaxFontBytes = size_t{32} << 20;
}  // namespace

std::string find_hud_font() {
  if (const char* env = std::getenv("WIRE_FONT"); env && *env) return env;
  for (const char* p : {"/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
                        "/usr/share/fonts/truetype/dejavu/DejaVuSansMono.ttf",
                        "/usr/share/fonts/truetype/liberation/LiberationSans-Regular.ttf"})
    if (std::filesystem::exists(p)) return p;
  return "";
}

struct HudFont::Impl {
  std::vector<stbtt_bakedchar> chars = std::vector<stbtt_bakedchar>(kCount);
  GLuint texture = 0;
};

HudFont::HudFont(const std::string& path, double pixel_height) : impl_(std::make_unique<Impl>()), line_(pixel_height * 1.25) {
  if (path.empty()) throw RenderError("no HUD font found (install fonts-dejavu-core or set WIRE_FONT)");
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (ec || size == 0 || size > kMaxFontBytes) throw RenderError("font " + path + ": missing, empty or too large");
  std::ifstream in(path, std::ios::binary);
  const std::vector<unsigned char> data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  stbtt_fontinfo info;
  if (data.size() != size || stbtt_GetNumberOfFonts(data.data()) < 1 ||
      !stbtt_InitFont(&info, data.data(), stbtt_GetFontOffsetForIndex(data.data(), 0)))
    throw RenderError("font " + path + " is not a TrueType font");
  std::vector<unsigned char> bitmap(kAtlas * kAtlas);
  if (stbtt_BakeFontBitmap(data.data(), 0, static_cast<float>(pixel_height), bitmap.data(), kAtlas, kAtlas, kFirst,
                           kCount, impl_->chars.data()) <= 0)
    throw RenderError("font " + path + " does not fit the HUD atlas at " + std::to_string(pixel_height) + " px");
  glGenTextures(1, &impl_->texture);
  glBindTexture(GL_TEXTURE_2D, impl_->texture);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_ALPHA, kAtlas, kAtlas, 0, GL_ALPHA, GL_UNSIGNED_BYTE, bitmap.data());
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
}

HudFont::~HudFont() {
  if (impl_->texture) glDeleteTextures(1, &impl_->texture);
}

double HudFont::width(const std::string& text) const {
  double w = 0;
  for (unsigned char ch : text)
    if (ch >= kFirst && ch < kFirst + kCount) w += impl_->chars[ch - kFirst].xadvance;
  return w;
}

double HudFont::draw(double x, double y, const std::string& text, Rgba c) const {
  float fx = static_cast<float>(x), fy = static_cast<float>(y);
  const float x0 = fx;
  glEnable(GL_TEXTURE_2D);
  glBindTexture(GL_TEXTURE_2D, impl_->texture);
  glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_MODULATE);
  glColor4ub(c.r, c.g, c.b, c.a);
  glBegin(GL_QUADS);
  for (unsigned char ch : text) {
    if (ch < kFirst || ch >= kFirst + kCount) continue;
    stbtt_aligned_quad q;
    stbtt_GetBakedQuad(impl_->chars.data(), kAtlas, kAtlas, ch - kFirst, &fx, &fy, &q, 1);
    glTexCoord2f(q.s0, q.t0), glVertex2f(q.x0, q.y0);
    glTexCoord2f(q.s1, q.t0), glVertex2f(q.x1, q.y0);
    glTexCoord2f(q.s1, q.t1), glVertex2f(q.x1, q.y1);
    glTexCoord2f(q.s0, q.t1), glVertex2f(q.x0, q.y1);
  }
  glEnd();
  glDisable(GL_TEXTURE_2D);
  return fx - x0;
}

}  // namespace wire::render
