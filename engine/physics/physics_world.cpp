#include "engine/physics/physics_world.hpp"

#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <tuple>

namespace wire::engine {

double BodyState::yaw() const {
  const double x = rot[0], y = rot[1], z = rot[2], w = rot[3];
  return std::atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z));
}

// Bullet's default pools hold 4,096 contact manifolds and 4,096 collision
// algorithms, allocated and touched up front: 5 MiB per world whether or not
// anything touches, most of what an environment cost. An episode's falling
// cargo needs a few hundred at most; past the pools Bullet takes more from
// the heap, with the same results.
btDefaultCollisionConstructionInfo pool_sizes() {
  btDefaultCollisionConstructionInfo info;
  info.m_defaultMaxPersistentManifoldPoolSize = 512;
  info.m_defaultMaxCollisionAlgorithmPoolSize = 512;
  return info;
}

struct PhysicsWorld::Impl {
  btDefaultCollisionConfiguration config{pool_sizes()};
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world{&dispatcher, &broadphase, &solver, &config};

  struct Body {
    std::unique_ptr<btRigidBody> body;
    std::unique_ptr<btMotionState> motion;
    double dormant_mass = 0;  // > 0: a dynamic body held static until woken
    // A stored body (added asleep) is only data until woken: no Bullet object.
    bool stored = false;
    btBoxShape* stored_shape = nullptr;
    btTransform stored_pose = btTransform::getIdentity();
  };
  IdVec<BodyId, Body> bodies;  // removed ones are empty
  // Shapes are shared: a Scenery keeps those of its tiles for later worlds.
  std::map<std::array<float, 3>, std::shared_ptr<btBoxShape>> boxes;
  struct MeshData {
    std::vector<btScalar> vertices;
    std::vector<int> indices;
    std::unique_ptr<btTriangleIndexVertexArray> array;
    std::unique_ptr<btBvhTriangleMeshShape> shape;
  };
  std::map<const TriMesh*, std::shared_ptr<MeshData>> meshes;
  std::vector<std::shared_ptr<const TriMesh>> mesh_owners;
  std::vector<std::shared_ptr<const Scenery>> sceneries;  // given by add_scenery: their shapes are in use

  // Static scenery (shelves, obstacles) as children of one compound body per
  // tile of the floor. Bullet walks every object in its world at every step
  // (activation, islands, kinematic state, bounds): 3,200 shelves as bodies
  // of their own were 40 % of a busy hall's episode, for bodies that never
  // move. A tile's compound finds its children under a falling box through
  // its own bounding-volume tree.
  static constexpr double kTile = 8.0;  // m
  struct Tile {
    std::shared_ptr<btCompoundShape> shape;
    btRigidBody* body = nullptr;
    bool grown = false;  // children added since its bounds were last given to the broadphase
  };
  std::vector<Tile> tiles;  // in the order they were made
  std::map<std::pair<int64_t, int64_t>, size_t> tile_at;
  bool tiles_grown = false;
  void add_static(btCollisionShape* shape, const btTransform& where, Vec2 pos) {
    const std::pair<int64_t, int64_t> key{static_cast<int64_t>(std::floor(pos.x / kTile)),
                                          static_cast<int64_t>(std::floor(pos.y / kTile))};
    const auto [it, made] = tile_at.try_emplace(key, tiles.size());
    if (made) {
      Tile t;
      t.shape = std::make_shared<btCompoundShape>(true);
      t.shape->addChildShape(where, shape);
      t.body = &get(add(t.shape.get(), 0, btTransform::getIdentity()));
      tiles.push_back(t);
      return;
    }
    Tile& t = tiles[it->second];
    t.shape->addChildShape(where, shape);
    t.grown = tiles_grown = true;  // bounds updated once, before the next step
  }
  void update_grown_tiles() {
    for (Tile& t : tiles)
      if (t.grown) world.updateSingleAabb(t.body), t.grown = false;
    tiles_grown = false;
  }

  btBoxShape* box(Vec3 size) {
    const std::array<float, 3> key{static_cast<float>(size.x), static_cast<float>(size.y), static_cast<float>(size.z)};
    auto& s = boxes[key];
    if (!s) s = std::make_shared<btBoxShape>(btVector3(key[0] * 0.5f, key[1] * 0.5f, key[2] * 0.5f));
    return s.get();
  }

  BodyId add(btCollisionShape* shape, double mass, const btTransform& tr, int flags = 0) {
    Body b;
    std::tie(b.body, b.motion) = make_body(shape, mass, tr, flags);
    b.body->setUserIndex(static_cast<int>(bodies.size()));
    bodies.push_back(std::move(b));
    return BodyId(bodies.size() - 1);
  }

  // A rigid body in the world (its motion state beside it).
  std::pair<std::unique_ptr<btRigidBody>, std::unique_ptr<btMotionState>> make_body(btCollisionShape* shape, double mass,
                                                                                       const btTransform& tr, int flags) {
    btVector3 inertia(0, 0, 0);
    if (mass > 0) shape->calculateLocalInertia(static_cast<btScalar>(mass), inertia);
    auto motion = std::make_unique<btDefaultMotionState>(tr);
    btRigidBody::btRigidBodyConstructionInfo info(static_cast<btScalar>(mass), motion.get(), shape, inertia);
    info.m_friction = 0.6f;
    info.m_restitution = 0.1f;
    auto body = std::make_unique<btRigidBody>(info);
    body->setCollisionFlags(body->getCollisionFlags() | flags);
    world.addRigidBody(body.get());
    return {std::move(body), std::move(motion)};
  }

  Body& at(BodyId id) {
    if (!id.valid() || id.index() >= bodies.size() || (!bodies[id].body && !bodies[id].stored))
      throw std::logic_error("PhysicsWorld: no body " + std::to_string(id.value()));
    return bodies[id];
  }
  const Body& at(BodyId id) const { return const_cast<Impl*>(this)->at(id); }
  // A body in Bullet's world (a stored one is woken by wake() first).
  btRigidBody& get(BodyId id) const {
    const Body& b = at(id);
    if (!b.body) throw std::logic_error("PhysicsWorld: body " + std::to_string(id.value()) + " is stored, not woken");
    return *b.body;
  }
};

// A world's static tiles, for later worlds of the same scenario. Each tile
// keeps, beside its compound, a compound of its first child alone: the bounds
// the broadphase first saw it with, as it was made.
struct PhysicsWorld::Scenery {
  struct Tile {
    std::shared_ptr<btCompoundShape> first, shape;
  };
  std::vector<Tile> tiles;
  // What the compounds' children are: kept while any world uses them.
  std::vector<std::shared_ptr<btBoxShape>> boxes;
  std::vector<std::shared_ptr<Impl::MeshData>> meshes;
  std::vector<std::shared_ptr<const TriMesh>> mesh_owners;
  std::vector<std::shared_ptr<const Scenery>> sceneries;
};

namespace {

// Continuous collision for small fast boxes (falling cargo).
void set_ccd(btRigidBody& b) {
  btVector3 lo, hi;
  b.getCollisionShape()->getAabb(btTransform::getIdentity(), lo, hi);
  const btVector3 e = hi - lo;
  const double m = std::min({e.x(), e.y(), e.z()});
  b.setCcdMotionThreshold(static_cast<btScalar>(0.25 * m));
  b.setCcdSweptSphereRadius(static_cast<btScalar>(0.2 * m));
}

btTransform pose(Vec3 c, double yaw_rad) {
  btTransform t;
  t.setIdentity();
  t.setOrigin(btVector3(static_cast<btScalar>(c.x), static_cast<btScalar>(c.y), static_cast<btScalar>(c.z)));
  t.setRotation(btQuaternion(btVector3(0, 0, 1), static_cast<btScalar>(yaw_rad)));
  return t;
}

}  // namespace

PhysicsWorld::PhysicsWorld(const PhysicsSettings& settings) : impl_(std::make_unique<Impl>()), dt_(1.0 / settings.rate) {
  impl_->world.setGravity(btVector3(0, 0, static_cast<btScalar>(-settings.gravity)));
  impl_->world.getSolverInfo().m_numIterations = settings.solver_iterations;
  // Static bodies never move: recomputing their bounds every step is wasted work.
  impl_->world.setForceUpdateAllAabbs(false);
}

PhysicsWorld::~PhysicsWorld() {
  for (auto& b : impl_->bodies)
    if (b.body) impl_->world.removeRigidBody(b.body.get());
}

BodyId PhysicsWorld::add_floor(Vec2 size) {
  // A slab, not btStaticPlaneShape: boxes dropped on the plane sometimes end
  // up inside it and never sleep.
  const double t = 0.2, margin = 2.0;
  btBoxShape* shape = impl_->box({size.x + 2 * margin, size.y + 2 * margin, t});
  return impl_->add(shape, 0, pose({0.5 * size.x, 0.5 * size.y, -0.5 * t}, 0));
}

void PhysicsWorld::add_static_parts(const std::vector<BoxPart>& parts, Vec2 pos, double yaw_deg) {
  const btTransform at = pose({pos.x, pos.y, 0}, deg_to_rad(yaw_deg));
  for (const BoxPart& p : parts) impl_->add_static(impl_->box(p.size), at * pose(p.centre, 0), pos);
}

std::shared_ptr<const PhysicsWorld::Scenery> PhysicsWorld::scenery() const {
  auto s = std::make_shared<Scenery>();
  for (const Impl::Tile& t : impl_->tiles) {
    auto first = std::make_shared<btCompoundShape>(true);
    first->addChildShape(t.shape->getChildTransform(0), t.shape->getChildShape(0));
    s->tiles.push_back({std::move(first), t.shape});
  }
  for (const auto& b : impl_->boxes) s->boxes.push_back(b.second);
  for (const auto& m : impl_->meshes) s->meshes.push_back(m.second);
  s->mesh_owners = impl_->mesh_owners;
  s->sceneries = impl_->sceneries;
  return s;
}

void PhysicsWorld::add_scenery(const std::shared_ptr<const Scenery>& s) {
  if (!impl_->tiles.empty()) throw std::logic_error("PhysicsWorld: scenery added after other statics");
  // Each tile as add_static made it: into the broadphase with its first
  // child's bounds, then grown to the whole (its bounds updated before the
  // next step), so that the broadphase's tree, and every result, is the same.
  for (const Scenery::Tile& st : s->tiles) {
    Impl::Tile t;
    t.shape = st.shape;
    t.body = &impl_->get(impl_->add(st.first.get(), 0, btTransform::getIdentity()));
    t.body->setCollisionShape(st.shape.get());
    t.grown = st.shape->getNumChildShapes() > 1;
    impl_->tiles_grown |= t.grown;
    impl_->tiles.push_back(std::move(t));
  }
  impl_->sceneries.push_back(s);
}

void PhysicsWorld::add_static_mesh(std::shared_ptr<const TriMesh> mesh, Vec2 pos, double yaw_deg) {
  std::shared_ptr<Impl::MeshData>& data = impl_->meshes[mesh.get()];
  if (!data) data = std::make_shared<Impl::MeshData>();
  Impl::MeshData& md = *data;
  if (!md.shape) {
    impl_->mesh_owners.push_back(mesh);
    const double cx = 0.5 * (mesh->min.x + mesh->max.x), cy = 0.5 * (mesh->min.y + mesh->max.y);
    for (const Vec3& v : mesh->vertices) {
      md.vertices.push_back(static_cast<btScalar>(v.x - cx));
      md.vertices.push_back(static_cast<btScalar>(v.y - cy));
      md.vertices.push_back(static_cast<btScalar>(v.z - mesh->min.z));
    }
    for (const auto& t : mesh->triangles)
      for (uint32_t i : t) md.indices.push_back(static_cast<int>(i));
    md.array = std::make_unique<btTriangleIndexVertexArray>(
        static_cast<int>(mesh->triangles.size()), md.indices.data(), 3 * static_cast<int>(sizeof(int)),
        static_cast<int>(mesh->vertices.size()), md.vertices.data(), 3 * static_cast<int>(sizeof(btScalar)));
    md.shape = std::make_unique<btBvhTriangleMeshShape>(md.array.get(), true);
  }
  impl_->add_static(md.shape.get(), pose({pos.x, pos.y, 0}, deg_to_rad(yaw_deg)), pos);
}

BodyId PhysicsWorld::add_kinematic_box(Vec3 size, Vec3 centre, double yaw_rad) {
  const BodyId id = impl_->add(impl_->box(size), 0, pose(centre, yaw_rad), btCollisionObject::CF_KINEMATIC_OBJECT);
  impl_->get(id).setActivationState(DISABLE_DEACTIVATION);
  return id;
}

BodyId PhysicsWorld::add_dynamic_box(Vec3 size, double mass, Vec3 centre, double yaw_rad, bool asleep) {
  // Bullet walks every body in its world each step, even static ones (island
  // and activation bookkeeping, kinematic state, bounds): 51,200 stored goods
  // made a hall 40x slower than the same hall empty (even as static bodies,
  // and, kept out of the world, still 4x through the cache misses of bodies
  // interleaved in memory). A body added asleep is therefore only data until
  // woken. Nothing touches it meanwhile: stored goods sit inside their shelves.
  if (asleep) {
    Impl::Body b;
    b.stored = true;
    b.dormant_mass = mass;
    b.stored_shape = impl_->box(size);
    b.stored_pose = pose(centre, yaw_rad);
    impl_->bodies.push_back(std::move(b));
    return BodyId(impl_->bodies.size() - 1);
  }
  const BodyId id = impl_->add(impl_->box(size), mass, pose(centre, yaw_rad));
  set_ccd(impl_->get(id));
  return id;
}

void PhysicsWorld::materialise(BodyId id) {
  Impl::Body& body = impl_->at(id);
  if (!body.stored) return;
  // Static until woken, as settled cargo is: something may now hit it.
  auto [rb, motion] = impl_->make_body(body.stored_shape, 0, body.stored_pose, 0);
  body.body = std::move(rb);
  body.motion = std::move(motion);
  body.stored = false;
  body.body->setUserIndex(id.value());
  set_ccd(*body.body);
}

void PhysicsWorld::wake(BodyId id) {
  materialise(id);
  Impl::Body& body = impl_->at(id);
  btRigidBody& b = *body.body;
  double& m = body.dormant_mass;
  if (m > 0) {
    impl_->world.removeRigidBody(&b);
    btVector3 inertia(0, 0, 0);
    b.getCollisionShape()->calculateLocalInertia(static_cast<btScalar>(m), inertia);
    b.setMassProps(static_cast<btScalar>(m), inertia);
    b.updateInertiaTensor();
    m = 0;
    impl_->world.addRigidBody(&b);
  }
  b.activate(true);
}

void PhysicsWorld::settle(BodyId id) {
  btRigidBody& b = impl_->get(id);
  if (b.isStaticOrKinematicObject() || b.getActivationState() != ISLAND_SLEEPING) return;
  impl_->world.removeRigidBody(&b);
  impl_->bodies[id].dormant_mass = 1.0 / b.getInvMass();
  b.setMassProps(0, btVector3(0, 0, 0));
  b.setLinearVelocity(btVector3(0, 0, 0));
  b.setAngularVelocity(btVector3(0, 0, 0));
  impl_->world.addRigidBody(&b);
}

void PhysicsWorld::remove(BodyId id) {
  Impl::Body& body = impl_->at(id);
  if (body.body) impl_->world.removeRigidBody(body.body.get());
  body = {};
}

bool PhysicsWorld::exists(BodyId id) const {
  return id.valid() && id.index() < impl_->bodies.size() && (impl_->bodies[id].body != nullptr || impl_->bodies[id].stored);
}

void PhysicsWorld::set_kinematic_pose(BodyId id, Vec3 centre, double yaw_rad) {
  btRigidBody& b = impl_->get(id);
  const btTransform t = pose(centre, yaw_rad);
  b.getMotionState()->setWorldTransform(t);
}

void PhysicsWorld::set_velocity(BodyId id, Vec3 lin, Vec3 ang) {
  wake(id);
  btRigidBody& b = impl_->get(id);
  b.setLinearVelocity(btVector3(static_cast<btScalar>(lin.x), static_cast<btScalar>(lin.y), static_cast<btScalar>(lin.z)));
  b.setAngularVelocity(btVector3(static_cast<btScalar>(ang.x), static_cast<btScalar>(ang.y), static_cast<btScalar>(ang.z)));
}

void PhysicsWorld::step() {
  if (impl_->tiles_grown) impl_->update_grown_tiles();
  impl_->world.stepSimulation(static_cast<btScalar>(dt_), 1, static_cast<btScalar>(dt_));
  ++steps_;
}

BodyState PhysicsWorld::state(BodyId id) const {
  const Impl::Body& body = impl_->at(id);
  if (body.stored) {
    BodyState s;
    const btVector3& o = body.stored_pose.getOrigin();
    const btQuaternion q = body.stored_pose.getRotation();
    s.pos = {o.x(), o.y(), o.z()};
    s.rot = {q.x(), q.y(), q.z(), q.w()};
    s.asleep = true;
    return s;
  }
  const btRigidBody& b = *body.body;
  btTransform t;
  if (b.isKinematicObject()) b.getMotionState()->getWorldTransform(t);
  else t = b.getWorldTransform();
  BodyState s;
  const btVector3& o = t.getOrigin();
  const btQuaternion q = t.getRotation();
  s.pos = {o.x(), o.y(), o.z()};
  s.rot = {q.x(), q.y(), q.z(), q.w()};
  const btVector3& v = b.getLinearVelocity();
  const btVector3& w = b.getAngularVelocity();
  s.lin_vel = {v.x(), v.y(), v.z()};
  s.ang_vel = {w.x(), w.y(), w.z()};
  s.asleep = b.getActivationState() == ISLAND_SLEEPING || impl_->bodies[id].dormant_mass > 0;
  return s;
}

BodyId PhysicsWorld::first_non_finite() const {
  // Only what moves can blow up: Bullet's own list of non-static bodies, not
  // every stored good. The lowest id first, whatever Bullet's order.
  BodyId worst = kNoBody;
  const auto& moving = impl_->world.getNonStaticRigidBodies();
  for (int i = 0; i < moving.size(); ++i) {
    const btRigidBody* b = moving[i];
    if (b->isKinematicObject()) continue;
    const btVector3& o = b->getWorldTransform().getOrigin();
    const btVector3& v = b->getLinearVelocity();
    if (!std::isfinite(o.x()) || !std::isfinite(o.y()) || !std::isfinite(o.z()) || !std::isfinite(v.x()) ||
        !std::isfinite(v.y()) || !std::isfinite(v.z()) || std::abs(o.z()) > 1e4) {
      const BodyId id(b->getUserIndex());
      if (!worst.valid() || id < worst) worst = id;
    }
  }
  return worst;
}

size_t PhysicsWorld::body_count() const {
  size_t n = 0;
  for (const auto& b : impl_->bodies) n += b.body != nullptr || b.stored;
  return n;
}

size_t PhysicsWorld::stepped_count() const { return static_cast<size_t>(impl_->world.getNumCollisionObjects()); }

size_t PhysicsWorld::active_count() const {
  size_t n = 0;
  for (const auto& b : impl_->bodies)
    if (b.body && !b.body->isStaticOrKinematicObject() && b.body->isActive()) ++n;
  return n;
}

}  // namespace wire::engine
