// An 8-bit RGB raster with the few 2D primitives maps need.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "engine/base/geometry.hpp"

namespace wire::render {

using Rgb = std::array<uint8_t, 3>;

struct Image {
  int width = 0, height = 0;
  std::vector<uint8_t> rgb;  // row-major, top row first

  Image() = default;
  Image(int w, int h, Rgb fill);
  Rgb at(int x, int y) const;
  void set(int x, int y, Rgb c);
  // Blends c over the pixel with opacity a in [0, 1].
  void blend(int x, int y, Rgb c, double a);
};

// An RGBA frame (top row first, as GlContext::finish_frame gives it) without its alpha.
Image image_from_rgba(const uint8_t* rgba, int width, int height);

// Draws in floor coordinates (metres, y up) onto an image (pixels, y down).
class Canvas {
 public:
  Canvas(Image& img, double px_per_m, double margin_px, double floor_height_m);

  void fill_polygon(const std::vector<engine::Vec2>& pts, Rgb c, double alpha = 1.0);
  void line(engine::Vec2 a, engine::Vec2 b, double width_m, Rgb c, double alpha = 1.0);
  void polyline(const std::vector<engine::Vec2>& pts, double width_m, Rgb c, double alpha = 1.0);
  void disc(engine::Vec2 centre, double radius_m, Rgb c, double alpha = 1.0);
  void outline(const std::vector<engine::Vec2>& pts, double width_m, Rgb c, double alpha = 1.0);
  engine::Vec2 to_px(engine::Vec2 p) const;

 private:
  Image& img_;
  double scale_, margin_, floor_h_;
};

// Averages each factor x factor block (for supersampled drawing).
Image downsample(const Image& big, int factor);

}  // namespace wire::render
