#include "render/camera.hpp"

#include <algorithm>
#include <stdexcept>

namespace wire::render {
namespace {
constexpr double kIsoFov = 38;     // degrees, vertical
constexpr double kFollowFov = 50;
constexpr double kIsoHeadroom = 3;  // m above the floor kept in the iso frame
// Isometric view direction (from the target toward the eye): from the south
// west, 40 degrees above the floor, so aisles along x and y both read.
const engine::Vec3 kIsoDir{-0.542, -0.587, 0.643};
// The follow camera stands this far behind and above its responder, looking
// across it toward the middle of the floor (from the south west near the middle).
constexpr double kFollowBack = 8.2, kFollowUp = 6.0, kFollowLead = 4.0;  // m
const engine::Vec2 kFollowDefaultDir{0.61, 0.79};
constexpr double kFollowEase = 0.6;                 // s: time constant of the follow camera
}  // namespace

CameraSpec parse_camera(const std::string& text) {
  if (text == "top") return {CameraKind::top, 0};
  if (text == "iso") return {CameraKind::iso, 0};
  if (text.rfind("follow:", 0) == 0) {
    const std::string n = text.substr(7);
    if (!n.empty() && n.size() <= 3 && std::all_of(n.begin(), n.end(), [](char c) { return c >= '0' && c <= '9'; }))
      return {CameraKind::follow, std::stoi(n)};
  }
  throw std::invalid_argument("camera '" + text + "' is not one of: top, iso, follow:N (N = responder index)");
}

std::string to_string(const CameraSpec& c) {
  switch (c.kind) {
    case CameraKind::top: return "top";
    case CameraKind::iso: return "iso";
    case CameraKind::follow: return "follow:" + std::to_string(c.responder);
  }
  return "?";
}

Camera::Camera(const CameraSpec& spec, engine::Vec2 floor_size, double aspect)
    : spec_(spec), floor_(floor_size), aspect_(aspect) {
  const engine::Vec3 centre{0.5 * floor_.x, 0.5 * floor_.y, 0};
  if (spec_.kind == CameraKind::top) {
    // The whole floor with a 3 % margin, square pixels.
    const double m = 0.03 * std::max(floor_.x, floor_.y);
    double w = floor_.x + 2 * m, h = floor_.y + 2 * m;
    if (w / h < aspect_) w = h * aspect_;
    else h = w / aspect_;
    eye_ = {centre.x, centre.y, 100};
    target_ = centre;
    view_ = look_at(eye_, centre, {0, 1, 0});
    proj_ = ortho(-0.5 * w, 0.5 * w, -0.5 * h, 0.5 * h, 1, 200);
  } else if (spec_.kind == CameraKind::iso) {
    // As close as it can stand with the floor's corners (and goods up to
    // kIsoHeadroom) inside 94 % of the frame, the target moved so they sit
    // in its middle: bisection on the distance, then recentre, three times.
    const double r = 0.5 * std::hypot(floor_.x, floor_.y);
    const double tan_v = std::tan(kIsoFov * M_PI / 360.0);
    engine::Vec3 aim_at = centre;
    double dist = 0;
    auto place = [&](double d) {
      eye_ = {aim_at.x + kIsoDir.x * d, aim_at.y + kIsoDir.y * d, aim_at.z + kIsoDir.z * d};
      target_ = aim_at;
      view_ = look_at(eye_, aim_at, {0, 0, 1});
      proj_ = perspective(kIsoFov, aspect_, std::max(0.5, d - 1.5 * r), d + 1.5 * r);
    };
    // The corners' extent in normalised device coordinates; false when one is behind.
    auto extent = [&](double& x0, double& x1, double& y0, double& y1) {
      x0 = y0 = 1e9, x1 = y1 = -1e9;
      for (double x : {0.0, floor_.x})
        for (double y : {0.0, floor_.y})
          for (double z : {0.0, kIsoHeadroom}) {
            const auto c = transform(proj_ * view_, {x, y, z});
            if (c[3] <= 0) return false;
            x0 = std::min(x0, c[0]), x1 = std::max(x1, c[0]), y0 = std::min(y0, c[1]), y1 = std::max(y1, c[1]);
          }
      return true;
    };
    for (int pass = 0; pass < 3; ++pass) {
      double lo = 0.2 * r, hi = 20 * r + 10, x0, x1, y0, y1;
      for (int i = 0; i < 40; ++i) {
        const double mid = 0.5 * (lo + hi);
        place(mid);
        const bool fits = extent(x0, x1, y0, y1) && x0 >= -0.94 && x1 <= 0.94 && y0 >= -0.94 && y1 <= 0.94;
        (fits ? hi : lo) = mid;
      }
      dist = hi;
      place(dist);
      if (pass == 2 || !extent(x0, x1, y0, y1)) break;
      // Move the target in the view plane by the extent's offset from the middle.
      const double half_h = dist * tan_v, half_w = half_h * aspect_;
      const double cx = 0.5 * (x0 + x1) * half_w, cy = 0.5 * (y0 + y1) * half_h;
      const engine::Vec3 right{view_.at(0, 0), view_.at(0, 1), view_.at(0, 2)}, up{view_.at(1, 0), view_.at(1, 1), view_.at(1, 2)};
      aim_at = {aim_at.x + cx * right.x + cy * up.x, aim_at.y + cx * right.y + cy * up.y, aim_at.z + cx * right.z + cy * up.z};
    }
  } else {
    proj_ = perspective(kFollowFov, aspect_, 0.3, 400);
    dir_ = kFollowDefaultDir;
    aim(centre);
  }
}

void Camera::aim(engine::Vec3 target) {
  target_ = target;
  eye_ = {target.x - kFollowBack * dir_.x, target.y - kFollowBack * dir_.y, target.z + kFollowUp};
  // Looking a little ahead puts the responder in the lower part of the frame,
  // with more of where it is heading in view.
  view_ = look_at(eye_, {target.x + kFollowLead * dir_.x, target.y + kFollowLead * dir_.y, target.z}, {0, 0, 1});
}

engine::Vec2 Camera::follow_direction(engine::Vec2 at) const {
  // Toward the floor's middle; near the middle, where that direction swings
  // fast, the default one takes over.
  const engine::Vec2 d{0.5 * floor_.x - at.x, 0.5 * floor_.y - at.y};
  const double len = engine::norm(d), w = std::clamp(len / 10.0, 0.0, 1.0);
  engine::Vec2 v = (1 - w) * kFollowDefaultDir;
  if (len > 1e-9) v = v + (w / len) * d;
  const double n = engine::norm(v);
  return n > 1e-9 ? (1 / n) * v : kFollowDefaultDir;
}

void Camera::update(const engine::SimState& st, double dt) {
  if (spec_.kind != CameraKind::follow || st.responders.empty()) return;
  const int r = std::clamp(spec_.responder, 0, static_cast<int>(st.responders.size()) - 1);
  const engine::Vec3 want{st.responders[r].pos.x, st.responders[r].pos.y, 0.4};
  const engine::Vec2 want_dir = follow_direction({want.x, want.y});
  if (!placed_ || dt <= 0) {
    placed_ = true;
    dir_ = want_dir;
    aim(want);
    return;
  }
  const double k = 1.0 - std::exp(-dt / kFollowEase);
  const engine::Vec2 d = dir_ + k * (want_dir - dir_);
  dir_ = engine::norm(d) > 1e-9 ? (1 / engine::norm(d)) * d : want_dir;
  aim({target_.x + k * (want.x - target_.x), target_.y + k * (want.y - target_.y), want.z});
}

bool Camera::project(engine::Vec3 p, int width, int height, double& px, double& py) const {
  const auto c = transform(proj_ * view_, p);
  if (c[3] <= 0) return false;
  px = (c[0] * 0.5 + 0.5) * width;
  py = (0.5 - c[1] * 0.5) * height;
  return true;
}

}  // namespace wire::render
