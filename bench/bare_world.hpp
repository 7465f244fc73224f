// The bare Bullet baseline shared by the benchmarks: a btDiscreteDynamicsWorld
// holding the same bodies wire builds for a scenario, stepped the same way.
#pragma once

#include <btBulletDynamicsCommon.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "engine/sim/cargo.hpp"
#include "engine/layout/layout.hpp"
#include "engine/scenario/scenario.hpp"
#include "engine/sim/model.hpp"
#include "engine/sim/sim_context.hpp"

namespace wire::bench {

using namespace wire::engine;

struct Fixture {
  ModelPtr model = Model::load(WIRE_SOURCE_DIR "/scenarios/layout-a-3x6.yaml");
  const Scenario& s = model->scenario;
  const Layout& L = model->layout;
};
// Layout A 3x6, loaded once.
inline Fixture& fx() {
  static Fixture f;
  return f;
}

// The same bodies wire builds, made with Bullet directly: slab floor, each
// shelf's mesh and level boards, goods as static boxes, kinematic AGVs and
// responders; same gravity, step and solver iterations.
class BareWorld {
 public:
  BareWorld() : BareWorld(fx().model, true, true) {}
  // `stored_goods`: each shelf's goods as static boxes (wire keeps them as
  // data until disturbed); `movers`: the fleet and responders as kinematic
  // boxes driving a loop.
  BareWorld(const ModelPtr& model, bool stored_goods, bool movers) {
    const Scenario& s = model->scenario;
    const SimContext& c = model->context;
    world_.setGravity(btVector3(0, 0, -9.81f));
    world_.getSolverInfo().m_numIterations = 10;
    world_.setForceUpdateAllAabbs(false);
    add(box({s.floor.size.x + 4, s.floor.size.y + 4, 0.2}), 0, at(0.5 * s.floor.size.x, 0.5 * s.floor.size.y, -0.1, 0));
    for (size_t i = 0; i < s.shelves.size(); ++i) {
      const Shelf& sh = s.shelves[i];
      const ShelfType& t = s.type_of(sh);
      const btTransform tr = at(sh.pos.x, sh.pos.y, 0, deg_to_rad(sh.yaw));
      if (t.mesh) add(mesh_shape(*t.mesh->mesh), 0, tr);
      auto compound = std::make_unique<btCompoundShape>();
      for (const BoxPart& p : shelf_parts(c, sh.shelf_type, !t.mesh))
        compound->addChildShape(at(p.centre.x, p.centre.y, p.centre.z, 0), box(p.size));
      add(compound.get(), 0, tr);
      shapes_.push_back(std::move(compound));
      for (size_t k = 0; stored_goods && k < c.cargo_slots[sh.shelf_type].size(); ++k) {
        const Vec3 p = cargo_slot_position(c, static_cast<int>(i), static_cast<int>(k));
        add(box(c.cargo_size[sh.shelf_type]), 0, at(p.x, p.y, p.z, deg_to_rad(sh.yaw)));
      }
    }
    for (int i = 0; movers && i < s.fleet.count + s.responders.count; ++i) {
      btRigidBody* b = add(box(s.fleet.size), 0, at(2.0 + i, 2.0, 0.2, 0));
      b->setCollisionFlags(b->getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT);
      b->setActivationState(DISABLE_DEACTIVATION);
      movers_.push_back(b);
    }
  }
  ~BareWorld() {
    for (auto& b : bodies_) world_.removeRigidBody(b.get());
  }
  void step(long i) {
    // Movers drive a loop round the hall, as AGVs do.
    for (size_t k = 0; k < movers_.size(); ++k) {
      const double a = 0.002 * i + 0.5 * k;
      movers_[k]->getMotionState()->setWorldTransform(at(20 + 15 * std::cos(a), 12 + 10 * std::sin(a), 0.2, a));
    }
    world_.stepSimulation(1.0f / 60, 1, 1.0f / 60);
  }
  size_t bodies() const { return bodies_.size(); }
  // A box of `mass` kg at p (turned by yaw), moving at v: thrown cargo.
  void add_thrown_box(Vec3 size, double mass, Vec3 p, double yaw, Vec3 v) {
    add(box(size), float(mass), at(p.x, p.y, p.z, yaw))->setLinearVelocity(btVector3(float(v.x), float(v.y), float(v.z)));
  }

 private:
  static btTransform at(double x, double y, double z, double yaw) {
    btTransform t;
    t.setIdentity();
    t.setOrigin(btVector3(float(x), float(y), float(z)));
    t.setRotation(btQuaternion(btVector3(0, 0, 1), float(yaw)));
    return t;
  }
  btBoxShape* box(Vec3 size) {
    shapes_.push_back(std::make_unique<btBoxShape>(btVector3(float(size.x / 2), float(size.y / 2), float(size.z / 2))));
    return static_cast<btBoxShape*>(shapes_.back().get());
  }
  btCollisionShape* mesh_shape(const TriMesh& m) {
    if (mesh_) return mesh_.get();
    const double cx = 0.5 * (m.min.x + m.max.x), cy = 0.5 * (m.min.y + m.max.y);
    for (const Vec3& v : m.vertices) verts_.insert(verts_.end(), {float(v.x - cx), float(v.y - cy), float(v.z - m.min.z)});
    for (const auto& t : m.triangles) idx_.insert(idx_.end(), {int(t[0]), int(t[1]), int(t[2])});
    array_ = std::make_unique<btTriangleIndexVertexArray>(int(m.triangles.size()), idx_.data(), 12, int(m.vertices.size()),
                                                          verts_.data(), 12);
    mesh_ = std::make_unique<btBvhTriangleMeshShape>(array_.get(), true);
    return mesh_.get();
  }
  btRigidBody* add(btCollisionShape* shape, float mass, const btTransform& tr) {
    motions_.push_back(std::make_unique<btDefaultMotionState>(tr));
    btVector3 inertia(0, 0, 0);  // static and kinematic bodies: none
    if (mass > 0) shape->calculateLocalInertia(mass, inertia);
    btRigidBody::btRigidBodyConstructionInfo info(mass, motions_.back().get(), shape, inertia);
    bodies_.push_back(std::make_unique<btRigidBody>(info));
    world_.addRigidBody(bodies_.back().get());
    return bodies_.back().get();
  }

  btDefaultCollisionConfiguration config_;
  btCollisionDispatcher dispatcher_{&config_};
  btDbvtBroadphase broadphase_;
  btSequentialImpulseConstraintSolver solver_;
  btDiscreteDynamicsWorld world_{&dispatcher_, &broadphase_, &solver_, &config_};
  std::vector<std::unique_ptr<btCollisionShape>> shapes_;
  std::vector<std::unique_ptr<btMotionState>> motions_;
  std::vector<std::unique_ptr<btRigidBody>> bodies_;
  std::vector<btRigidBody*> movers_;
  std::vector<float> verts_;
  std::vector<int> idx_;
  std::unique_ptr<btTriangleIndexVertexArray> array_;
  std::unique_ptr<btBvhTriangleMeshShape> mesh_;
};

}  // namespace wire::bench
