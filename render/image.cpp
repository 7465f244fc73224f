#include "render/image.hpp"

#include <algorithm>
#include <cmath>

namespace wire::render {

using engine::Vec2;

Image::Image(int w, int h, Rgb fill) : width(w), height(h), rgb(static_cast<size_t>(w) * h * 3) {
  for (size_t i = 0; i < rgb.size(); i += 3) std::copy(fill.begin(), fill.end(), rgb.begin() + i);
}

Rgb Image::at(int x, int y) const {
  const size_t i = (static_cast<size_t>(y) * width + x) * 3;
  return {rgb[i], rgb[i + 1], rgb[i + 2]};
}

void Image::set(int x, int y, Rgb c) {
  if (x < 0 || y < 0 || x >= width || y >= height) return;
  const size_t i = (static_cast<size_t>(y) * width + x) * 3;
  std::copy(c.begin(), c.end(), rgb.begin() + i);
}

void Image::blend(int x, int y, Rgb c, double a) {
  if (x < 0 || y < 0 || x >= width || y >= height) return;
  const size_t i = (static_cast<size_t>(y) * width + x) * 3;
  for (int k = 0; k < 3; ++k) rgb[i + k] = static_cast<uint8_t>(std::lround(rgb[i + k] * (1 - a) + c[k] * a));
}

Canvas::Canvas(Image& img, double px_per_m, double margin_px, double floor_height_m)
    : img_(img), scale_(px_per_m), margin_(margin_px), floor_h_(floor_height_m) {}

Vec2 Canvas::to_px(Vec2 p) const { return {margin_ + p.x * scale_, margin_ + (floor_h_ - p.y) * scale_}; }

void Canvas::fill_polygon(const std::vector<Vec2>& pts, Rgb c, double alpha) {
  if (pts.size() < 3) return;
  std::vector<Vec2> px;
  double ymin = 1e300, ymax = -1e300;
  for (Vec2 p : pts) {
    px.push_back(to_px(p));
    ymin = std::min(ymin, px.back().y);
    ymax = std::max(ymax, px.back().y);
  }
  const int y0 = std::max(0, static_cast<int>(std::floor(ymin))), y1 = std::min(img_.height - 1, static_cast<int>(std::ceil(ymax)));
  std::vector<double> xs;
  for (int y = y0; y <= y1; ++y) {
    const double sy = y + 0.5;
    xs.clear();
    for (size_t i = 0; i < px.size(); ++i) {
      const Vec2 a = px[i], b = px[(i + 1) % px.size()];
      if ((a.y <= sy && b.y > sy) || (b.y <= sy && a.y > sy)) xs.push_back(a.x + (sy - a.y) / (b.y - a.y) * (b.x - a.x));
    }
    std::sort(xs.begin(), xs.end());
    for (size_t i = 0; i + 1 < xs.size(); i += 2) {
      const int x0 = std::max(0, static_cast<int>(std::ceil(xs[i] - 0.5)));
      const int x1 = std::min(img_.width - 1, static_cast<int>(std::floor(xs[i + 1] - 0.5)));
      for (int x = x0; x <= x1; ++x) alpha >= 1 ? img_.set(x, y, c) : img_.blend(x, y, c, alpha);
    }
  }
}

void Canvas::line(Vec2 a, Vec2 b, double width_m, Rgb c, double alpha) {
  const Vec2 d = b - a;
  const double len = engine::norm(d);
  if (len == 0) return disc(a, 0.5 * width_m, c, alpha);
  const Vec2 n = (0.5 * width_m / len) * Vec2{-d.y, d.x};
  fill_polygon({a + n, b + n, b - n, a - n}, c, alpha);
}

void Canvas::polyline(const std::vector<Vec2>& pts, double width_m, Rgb c, double alpha) {
  for (size_t i = 1; i < pts.size(); ++i) line(pts[i - 1], pts[i], width_m, c, alpha);
  if (alpha >= 1)
    for (size_t i = 1; i + 1 < pts.size(); ++i) disc(pts[i], 0.5 * width_m, c, alpha);
}

void Canvas::disc(Vec2 centre, double radius_m, Rgb c, double alpha) {
  std::vector<Vec2> pts;
  const int n = 20;
  for (int i = 0; i < n; ++i)
    pts.push_back(centre + radius_m * Vec2{std::cos(2 * M_PI * i / n), std::sin(2 * M_PI * i / n)});
  fill_polygon(pts, c, alpha);
}

void Canvas::outline(const std::vector<Vec2>& pts, double width_m, Rgb c, double alpha) {
  for (size_t i = 0; i < pts.size(); ++i) line(pts[i], pts[(i + 1) % pts.size()], width_m, c, alpha);
}

Image downsample(const Image& big, int f) {
  Image out(big.width / f, big.height / f, {0, 0, 0});
  for (int y = 0; y < out.height; ++y)
    for (int x = 0; x < out.width; ++x) {
      int sum[3] = {0, 0, 0};
      for (int dy = 0; dy < f; ++dy)
        for (int dx = 0; dx < f; ++dx) {
          const Rgb c = big.at(x * f + dx, y * f + dy);
          for (int k = 0; k < 3; ++k) sum[k] += c[k];
        }
      out.set(x, y, {static_cast<uint8_t>(sum[0] / (f * f)), static_cast<uint8_t>(sum[1] / (f * f)),
                     static_cast<uint8_t>(sum[2] / (f * f))});
    }
  return out;
}

Image image_from_rgba(const uint8_t* rgba, int width, int height) {
  Image img;
  img.width = width;
  img.height = height;
  img.rgb.resize(static_cast<size_t>(width) * height * 3);
  for (size_t i = 0, n = static_cast<size_t>(width) * height; i < n; ++i)
    for (int c = 0; c < 3; ++c) img.rgb[3 * i + c] = rgba[4 * i + c];
  return img;
}

}  // namespace wire::render
