// Text for the HUD: a TrueType font baked into a texture with stb_truetype.
// Needs a current GL context for its whole life.
#pragma once

#include <memory>
#include <string>

#include "render/triangle_batch.hpp"

namespace wire::render {

// Where wire looks for a font: $WIRE_FONT, then DejaVu Sans (fonts-dejavu-core).
std::string find_hud_font();

class HudFont {
 public:
  // Throws RenderError when the file is missing or is not a usable TrueType font.
  HudFont(const std::string& path, double pixel_height);
  ~HudFont();
  HudFont(const HudFont&) = delete;
  HudFont& operator=(const HudFont&) = delete;

  // Draws in pixel coordinates of the current 2D projection (y down), the
  // baseline at y; returns the advance in pixels.
  double draw(double x, double y, const std::string& text, Rgba c) const;
  double width(const std::string& text) const;
  double line_height() const { return line_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  double line_;
};

}  // namespace wire::render
