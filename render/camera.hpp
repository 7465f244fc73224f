// The three cameras of `wire render`: top-down orthographic, isometric
// perspective over the whole floor, and one that follows a responder.
#pragma once

#include <string>

#include "engine/sim/sim_state.hpp"
#include "render/mat4.hpp"

namespace wire::render {

enum class CameraKind { top, iso, follow };

struct CameraSpec {
  CameraKind kind = CameraKind::iso;
  int responder = 0;  // for follow
};

// "top", "iso" or "follow:N"; throws std::invalid_argument saying what is accepted.
CameraSpec parse_camera(const std::string& text);
std::string to_string(const CameraSpec& c);

class Camera {
 public:
  Camera(const CameraSpec& spec, engine::Vec2 floor_size, double aspect);

  // Follows the state (the follow camera eases toward its responder over
  // `dt` seconds; the others stand still). The first update jumps.
  void update(const engine::SimState& st, double dt);

  const Mat4& view() const { return view_; }
  const Mat4& projection() const { return proj_; }
  engine::Vec3 eye() const { return eye_; }
  bool orthographic() const { return spec_.kind == CameraKind::top; }
  // Where a floor point lands in a width x height frame (pixels, y down);
  // false when it is behind the camera.
  bool project(engine::Vec3 p, int width, int height, double& px, double& py) const;

 private:
  void aim(engine::Vec3 target);
  engine::Vec2 follow_direction(engine::Vec2 at) const;

  CameraSpec spec_;
  engine::Vec2 floor_;
  double aspect_;
  Mat4 view_, proj_;
  engine::Vec3 eye_, target_;
  engine::Vec2 dir_{0, 1};  // follow: the horizontal view direction
  bool placed_ = false;
};

}  // namespace wire::render
