#include "render/camera.hpp"

#include <algorithm>
#include <stdexcept>

namespace wire::render {
namespace {
constexpr double kIsoFov = 38;     // degrees, vertical
constexpr double kFollowFov = 50;
// Isometric view direction (from the target toward the eye): from the south
// west, 40 degrees above the floor, so aisles along x and y both read.
const engine::Vec3 kIsoDir{-0.542, -0.587, 0.643};
const engine::Vec3 kFollowOffset{-5.0, -6.5, 6.0};  // m from the responder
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
    // The floor's bounding sphere, a little inside the narrower field of view
    // (its corners stay in; the sphere's top and bottom are empty sky).
    const double r = 0.5 * std::hypot(floor_.x, floor_.y);
    const double half_v = kIsoFov * M_PI / 360.0, half_h = std::atan(std::tan(half_v) * aspect_);
    const double dist = 0.76 * r / std::sin(std::min(half_v, half_h));
    eye_ = {centre.x + kIsoDir.x * dist, centre.y + kIsoDir.y * dist, kIsoDir.z * dist};
    target_ = centre;
    view_ = look_at(eye_, centre, {0, 0, 1});
    proj_ = perspective(kIsoFov, aspect_, std::max(0.5, dist - 1.5 * r), dist + 1.5 * r);
  } else {
    proj_ = perspective(kFollowFov, aspect_, 0.3, 400);
    aim(centre);
  }
}

void Camera::aim(engine::Vec3 target) {
  target_ = target;
  eye_ = {target.x + kFollowOffset.x, target.y + kFollowOffset.y, target.z + kFollowOffset.z};
  view_ = look_at(eye_, target_, {0, 0, 1});
}

void Camera::update(const engine::SimState& st, double dt) {
  if (spec_.kind != CameraKind::follow || st.responders.empty()) return;
  const int r = std::clamp(spec_.responder, 0, static_cast<int>(st.responders.size()) - 1);
  const engine::Vec3 want{st.responders[r].pos.x, st.responders[r].pos.y, 0.4};
  if (!placed_ || dt <= 0) {
    placed_ = true;
    aim(want);
    return;
  }
  const double k = 1.0 - std::exp(-dt / kFollowEase);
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
