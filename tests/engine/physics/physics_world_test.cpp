// The Bullet world against analytic results: free fall, rest, no tunnelling.
#include "engine/physics/physics_world.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <vector>

namespace wire::engine {
namespace {

TEST(PhysicsWorld, FreeFallLandsOnTimeAndRestsOnTheFloor) {
  for (double h : {0.5, 1.2, 2.4, 6.0}) {
    PhysicsWorld w(PhysicsSettings{60, 10, 9.81});
    w.add_floor({10, 10});
    const Vec3 size{0.3, 0.3, 0.25};
    const BodyId b = w.add_dynamic_box(size, 8.0, {5, 5, h + 0.5 * size.z}, 0.0, false);
    const double expected = std::sqrt(2 * h / 9.81);
    double landed = -1;
    for (int i = 0; i < 60 * 6; ++i) {
      w.step();
      const BodyState s = w.state(b);
      if (landed < 0 && s.pos.z - 0.5 * size.z <= 0.005) landed = w.steps() * w.time_step();
    }
    ASSERT_GT(landed, 0) << "never reached the floor from " << h << " m";
    EXPECT_NEAR(landed, expected, 2 * w.time_step()) << "h = " << h;
    const BodyState s = w.state(b);
    EXPECT_NEAR(s.pos.z, 0.5 * size.z, 0.01) << "not resting on the floor (h = " << h << ")";
    EXPECT_LT(std::hypot(s.lin_vel.x, s.lin_vel.y, s.lin_vel.z), 0.01);
    EXPECT_TRUE(s.asleep) << "still moving 6 s after a drop from " << h << " m";
  }
}

TEST(PhysicsWorld, ManyBoxesDroppedAllSleepOnTopOfTheSlab) {
  PhysicsWorld w(PhysicsSettings{60, 10, 9.81});
  w.add_floor({20, 20});
  std::vector<BodyId> boxes;
  for (int i = 0; i < 100; ++i)
    boxes.push_back(w.add_dynamic_box({0.3, 0.25, 0.2}, 8.0, {1.0 + (i % 10) * 1.8, 1.0 + (i / 10) * 1.8, 0.5 + 0.02 * (i % 7)},
                                      0.3 * i, false));
  for (int i = 0; i < 60 * 8; ++i) w.step();
  for (BodyId b : boxes) {
    const BodyState s = w.state(b);
    EXPECT_GT(s.pos.z, 0.09) << "inside the floor";
    EXPECT_TRUE(s.asleep);
  }
}

TEST(PhysicsWorld, BoxFallingOnAShelfBoardStopsOnIt) {
  PhysicsWorld w(PhysicsSettings{60, 10, 9.81});
  w.add_floor({10, 10});
  // One board whose top is at 0.9 m.
  w.add_static_parts({{{0, 0, 0.88}, {1.2, 1.0, 0.04}}}, {5, 5}, 0);
  const BodyId b = w.add_dynamic_box({0.3, 0.3, 0.25}, 8.0, {5, 5, 2.0}, 0, false);
  for (int i = 0; i < 60 * 4; ++i) w.step();
  EXPECT_NEAR(w.state(b).pos.z, 0.9 + 0.125, 0.01);
}

// A block 1 x 1 x 0.9 m as a triangle mesh (its lowest point goes on the floor).
std::shared_ptr<const TriMesh> block_mesh() {
  auto m = std::make_shared<TriMesh>();
  for (int i = 0; i < 8; ++i) m->vertices.push_back({(i & 1) ? 0.5 : -0.5, (i & 2) ? 0.5 : -0.5, (i & 4) ? 0.9 : 0.0});
  m->triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                  {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  m->min = {-0.5, -0.5, 0};
  m->max = {0.5, 0.5, 0.9};
  return m;
}

TEST(PhysicsWorld, SceneryIsMergedYetEveryPieceStopsWhatFallsOnIt) {
  PhysicsWorld w(PhysicsSettings{60, 10, 9.81});
  w.add_floor({40, 40});
  // 400 boards and 400 mesh blocks over the floor: a few bodies in Bullet's
  // world, not 800, and each piece still where it was put.
  const auto mesh = block_mesh();
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 20; ++j) {
      w.add_static_parts({{{0, 0, 0.88}, {1.2, 1.0, 0.04}}}, {1.0 + 2 * i, 1.0 + 2 * j}, 0);
      w.add_static_mesh(mesh, {1.5 + 2 * i, 1.5 + 2 * j}, 30);
    }
  EXPECT_LE(w.stepped_count(), 1u + 25u);  // the floor and one body per 8 m tile
  std::vector<BodyId> on_board, on_block;
  for (int k = 0; k < 5; ++k) {
    on_board.push_back(w.add_dynamic_box({0.2, 0.2, 0.2}, 8.0, {0.8 + 8 * k, 1.0 + 8 * k, 2.0}, 0, false));
    on_block.push_back(w.add_dynamic_box({0.2, 0.2, 0.2}, 8.0, {1.5 + 8 * k, 1.7 + 8 * k, 2.0}, 0, false));
  }
  for (int i = 0; i < 60 * 4; ++i) w.step();
  for (BodyId b : on_board) EXPECT_NEAR(w.state(b).pos.z, 0.9 + 0.1, 0.01);
  for (BodyId b : on_block) EXPECT_NEAR(w.state(b).pos.z, 0.9 + 0.1, 0.01);
}

// Boards and mesh blocks over 6 x 6 tiles; boxes thrown across them.
void add_pieces(PhysicsWorld& w, const std::shared_ptr<const TriMesh>& mesh) {
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 20; ++j) {
      w.add_static_parts({{{0, 0, 0.88}, {1.2, 1.0, 0.04}}, {{0.5, 0, 0.3}, {0.1, 1.0, 0.6}}}, {1.0 + 2 * i, 1.0 + 2 * j}, 10.0 * i);
      if ((i + j) % 3 == 0) w.add_static_mesh(mesh, {1.9 + 2 * i, 1.5 + 2 * j}, 30);
    }
}
std::vector<double> thrown_boxes(PhysicsWorld& w) {
  std::vector<BodyId> boxes;
  for (int k = 0; k < 40; ++k) {
    const BodyId b = w.add_dynamic_box({0.3, 0.25, 0.2}, 8.0, {1.0 + 0.9 * k, 1.2 + 0.85 * k, 1.2 + 0.03 * (k % 5)}, 0.2 * k, false);
    w.set_velocity(b, {1.5 - 0.07 * k, 0.9, 0.5}, {0, 0, 0.3});
    boxes.push_back(b);
  }
  std::vector<double> out;
  for (int i = 0; i < 60 * 5; ++i) {
    w.step();
    for (BodyId b : boxes) {
      const BodyState s = w.state(b);
      out.insert(out.end(), {s.pos.x, s.pos.y, s.pos.z, s.rot[0], s.rot[1], s.rot[2], s.rot[3]});
    }
  }
  return out;
}

TEST(PhysicsWorld, SceneryGivenToAnotherWorldGivesTheSameResultsBitForBit) {
  const auto mesh = block_mesh();
  const PhysicsSettings settings{60, 10, 9.81};
  PhysicsWorld fresh(settings);
  fresh.add_floor({42, 42});
  add_pieces(fresh, mesh);
  const std::vector<double> expected = thrown_boxes(fresh);

  std::shared_ptr<const PhysicsWorld::Scenery> scenery;
  {
    PhysicsWorld builder(settings);
    add_pieces(builder, mesh);
    scenery = builder.scenery();
  }  // the builder is gone: the scenery keeps its shapes
  for (int episode = 0; episode < 2; ++episode) {
    PhysicsWorld w(settings);
    w.add_floor({42, 42});
    w.add_scenery(scenery);
    EXPECT_EQ(w.stepped_count(), fresh.stepped_count() - 40);
    const std::vector<double> got = thrown_boxes(w);
    ASSERT_EQ(got.size(), expected.size());
    size_t differ = 0;
    for (size_t i = 0; i < got.size(); ++i) differ += std::memcmp(&got[i], &expected[i], sizeof(double)) != 0;
    EXPECT_EQ(differ, 0u) << "episode " << episode;
  }
  // Something did happen: boxes came to rest on boards, blocks and the floor.
  double lowest = 1e9, highest = -1e9;
  for (size_t i = 2; i < expected.size(); i += 7) lowest = std::min(lowest, expected[i]), highest = std::max(highest, expected[i]);
  EXPECT_LT(lowest, 0.2);
  EXPECT_GT(highest, 0.9);
}

TEST(PhysicsWorld, BodiesAddedAsleepStayPutUntilWoken) {
  PhysicsWorld w(PhysicsSettings{60, 10, 9.81});
  w.add_floor({10, 10});
  const BodyId b = w.add_dynamic_box({0.3, 0.3, 0.25}, 8.0, {5, 5, 1.5}, 0, true);
  for (int i = 0; i < 60; ++i) w.step();
  EXPECT_NEAR(w.state(b).pos.z, 1.5, 1e-9);
  EXPECT_TRUE(w.state(b).asleep);
  EXPECT_EQ(w.active_count(), 0u);
  w.set_velocity(b, {1, 0, 0}, {0, 0, 0});
  for (int i = 0; i < 120; ++i) w.step();
  EXPECT_LT(w.state(b).pos.z, 0.2);
  EXPECT_GT(w.state(b).pos.x, 5.2);
}

TEST(PhysicsWorld, StoredBodiesCostNothingUntilMaterialised) {
  PhysicsWorld w(PhysicsSettings{60, 10, 9.81});
  w.add_floor({10, 10});
  // A thousand stored goods: bodies, but none in Bullet's world.
  BodyId under;
  for (int i = 0; i < 1000; ++i) under = w.add_dynamic_box({0.3, 0.3, 0.25}, 8.0, {1 + 0.008 * i, 5, 0.125}, 0, true);
  EXPECT_EQ(w.body_count(), 1001u);
  EXPECT_EQ(w.stepped_count(), 1u);
  // Nothing collides with a stored body: a box dropped on it lands on the floor.
  const BodyId a = w.add_dynamic_box({0.3, 0.3, 0.25}, 8.0, {w.state(under).pos.x, 5, 1.0}, 0, false);
  for (int i = 0; i < 120; ++i) w.step();
  EXPECT_NEAR(w.state(a).pos.z, 0.125, 0.01);
  // Materialised, it is static in the world: the next box stops on top of it.
  w.remove(a);
  w.materialise(under);
  EXPECT_EQ(w.stepped_count(), 2u);
  const BodyId b = w.add_dynamic_box({0.3, 0.3, 0.25}, 8.0, {w.state(under).pos.x, 5, 1.0}, 0, false);
  for (int i = 0; i < 120; ++i) w.step();
  EXPECT_NEAR(w.state(b).pos.z, 0.375, 0.01);
  EXPECT_NEAR(w.state(under).pos.z, 0.125, 1e-6);
  EXPECT_TRUE(w.state(under).asleep);
  // Woken, it moves; removed, it is gone.
  w.set_velocity(under, {0, 1, 0}, {0, 0, 0});
  for (int i = 0; i < 30; ++i) w.step();
  EXPECT_GT(w.state(under).pos.y, 5.02);  // friction under the box on top stops it soon
  w.remove(under);
  EXPECT_FALSE(w.exists(under));
  EXPECT_EQ(w.body_count(), 1001u);  // the floor, 999 stored, b
}

TEST(PhysicsWorld, KinematicBodiesGoWhereTheyAreSent) {
  PhysicsWorld w(PhysicsSettings{60, 10, 9.81});
  w.add_floor({10, 10});
  const BodyId k = w.add_kinematic_box({0.9, 0.7, 0.35}, {1, 1, 0.18}, 0);
  w.set_kinematic_pose(k, {3, 4, 0.18}, M_PI / 2);
  w.step();
  const BodyState s = w.state(k);
  EXPECT_NEAR(s.pos.x, 3, 1e-6);
  EXPECT_NEAR(s.pos.y, 4, 1e-6);
  EXPECT_NEAR(s.yaw(), M_PI / 2, 1e-6);
}

TEST(PhysicsWorld, NonFiniteBodiesAreFound) {
  PhysicsWorld w(PhysicsSettings{60, 10, 9.81});
  w.add_floor({10, 10});
  w.add_dynamic_box({0.3, 0.3, 0.3}, 1.0, {2, 2, 0.15}, 0, false);
  const BodyId bad = w.add_dynamic_box({0.3, 0.3, 0.3}, 1.0, {5, 5, 0.15}, 0, false);
  EXPECT_EQ(w.first_non_finite(), kNoBody);
  w.set_velocity(bad, {std::nan(""), 0, 0}, {0, 0, 0});
  w.step();
  EXPECT_EQ(w.first_non_finite(), bad);
}

TEST(PhysicsWorld, RebuiltWorldsStepIdentically) {
  const auto run = [] {
    PhysicsWorld w(PhysicsSettings{60, 10, 9.81});
    w.add_floor({10, 10});
    std::vector<BodyId> b;
    for (int i = 0; i < 20; ++i) b.push_back(w.add_dynamic_box({0.3, 0.2, 0.25}, 5.0, {2.0 + 0.1 * i, 5, 0.3 + 0.3 * i}, 0.1 * i, false));
    for (int i = 0; i < 200; ++i) w.step();
    std::vector<double> out;
    for (BodyId id : b) {
      const BodyState s = w.state(id);
      out.insert(out.end(), {s.pos.x, s.pos.y, s.pos.z, s.rot[0], s.rot[3]});
    }
    return out;
  };
  EXPECT_EQ(run(), run());
}

}  // namespace
}  // namespace wire::engine
