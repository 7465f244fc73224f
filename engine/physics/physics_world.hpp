// The Bullet world of one episode: the only place that includes Bullet. Bodies
// are named by ids; nothing Bullet leaks out of this interface.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "engine/base/geometry.hpp"
#include "engine/base/ids.hpp"
#include "engine/scenario/mesh.hpp"

namespace wire::engine {


struct PhysicsSettings {
  double rate = 60;            // Hz, fixed step
  int solver_iterations = 10;
  double gravity = 9.81;       // m/s^2
};

// A box in a body's own frame (for compound static shapes such as shelves).
struct BoxPart {
  Vec3 centre;  // relative to the body's origin (centre of footprint, z = 0 at the floor)
  Vec3 size;
};

struct BodyState {
  Vec3 pos;
  std::array<double, 4> rot{0, 0, 0, 1};  // quaternion x, y, z, w
  Vec3 lin_vel;
  Vec3 ang_vel;
  bool asleep = false;
  double yaw() const;
};

class PhysicsWorld {
 public:
  explicit PhysicsWorld(const PhysicsSettings& settings);
  ~PhysicsWorld();
  PhysicsWorld(const PhysicsWorld&) = delete;
  PhysicsWorld& operator=(const PhysicsWorld&) = delete;

  // A thin static slab whose top is the plane z = 0, covering [0, size].
  BodyId add_floor(Vec2 size);
  // Static scenery, never moved or removed (merged with what stands near it,
  // so it has no body id): boxes standing at pos, turned by yaw_deg ...
  void add_static_parts(const std::vector<BoxPart>& parts, Vec2 pos, double yaw_deg);
  // ... or a triangle mesh placed like a scenario mesh (footprint centre at
  // pos, lowest point on the floor).
  void add_static_mesh(std::shared_ptr<const TriMesh> mesh, Vec2 pos, double yaw_deg);
  // The static scenery added so far, to be given to later worlds of the same
  // scenario: its shapes are built once and shared, so that a world for the
  // next episode rebuilds none of them. Take it after the last static.
  struct Scenery;
  std::shared_ptr<const Scenery> scenery() const;
  // Adds a scenery before any static of this world's own: the same bodies,
  // in the same order, their bounds given to Bullet the same way, as if the
  // same add_static_* calls were made here, so results are the same.
  void add_scenery(const std::shared_ptr<const Scenery>& s);
  // A body moved by a controller (AGVs, responders): pushes, is never pushed.
  BodyId add_kinematic_box(Vec3 size, Vec3 centre, double yaw_rad);
  // A dynamic box; `asleep` ones cost nothing until something wakes them
  // (they stay out of Bullet's world, and nothing collides with them).
  BodyId add_dynamic_box(Vec3 size, double mass, Vec3 centre, double yaw_rad, bool asleep);
  void remove(BodyId id);
  bool exists(BodyId id) const;

  // Moves a kinematic body to its pose for the end of the next step.
  void set_kinematic_pose(BodyId id, Vec3 centre, double yaw_rad);
  // Makes a body added asleep a static one in Bullet's world (costing a
  // little per step), so that moving bodies collide with it: a disturbed
  // shelf's goods, beside those it throws.
  void materialise(BodyId id);
  // Turns a body added asleep (or settled) into a moving one.
  void wake(BodyId id);
  // A dynamic body Bullet has put to sleep is made static until woken again.
  void settle(BodyId id);
  void set_velocity(BodyId id, Vec3 lin, Vec3 ang);

  void step();
  double time_step() const { return dt_; }
  int64_t steps() const { return steps_; }

  BodyState state(BodyId id) const;
  // The first body whose pose or velocity is not finite, or kNoBody.
  BodyId first_non_finite() const;
  size_t body_count() const;     // every body, stored ones included
  size_t stepped_count() const;  // those in Bullet's world (what a step costs)
  size_t active_count() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  double dt_;
  int64_t steps_ = 0;
};

}  // namespace wire::engine
