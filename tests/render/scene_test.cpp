// The rendered picture: a stored golden frame, and the colour found where a
// shelf, a responder and a fire are.
#include "render/scene.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "engine/sim/fire.hpp"
#include "engine/policy/policy.hpp"
#include "render/gl_context.hpp"
#include "render/png_io.hpp"
#include "render/frame_check.hpp"
#include "render/image.hpp"
#include "support/test_files.hpp"

namespace wire::render {
namespace {

namespace col = scene_colours;

// The small scene the golden frame shows: the test scenario a few decisions
// into a greedy episode, with a fire started on open floor.
struct SmallScene {
  engine::ModelPtr model = engine::Model::make(test::parse(test::minimal_scenario("seed: 7\n")));
  const engine::Scenario& s = model->scenario;
  engine::Simulation sim{model};

  explicit SmallScene(bool fire = true, int decisions = 3) {
    sim.reset(s.seed);
    if (fire) {
      engine::SimState& st = sim.state_for_testing();
      ignite(sim.context(), st, cell_at({15.5, 9.0}), 5e6);
      engine::SimScratch scratch;
      for (int i = 0; i < 40; ++i) step_fire(sim.context(), st, sim.physics_for_testing(), 0.25, scratch);
    }
    engine::HeuristicPolicy policy(engine::PolicyKind::greedy);
    policy.reset();
    for (int i = 0; i < decisions && !sim.done(); ++i) sim.step(policy.act(sim));
  }
  size_t cell_at(engine::Vec2 p) const {
    int x, y;
    model->layout.raster.grid.cell_of(p, x, y);
    return model->layout.raster.grid.index(x, y);
  }
};

TEST(Scene, MatchesTheStoredGoldenFrame) {
  SmallScene scene;
  const Image img = render_frame(scene.sim, {CameraKind::iso, 0}, 320, 192, no_hud());
  const std::string golden = test::repo_path("tests/render/data/golden-small-iso.png");
  if (std::getenv("WIRE_UPDATE_GOLDEN")) {
    write_png(golden, img);
    GTEST_SKIP() << "golden frame rewritten: " << golden;
  }
  const Image want = read_png(golden);
  const FrameDiff d = compare(img, want);
  // Mesa versions may round a few edge pixels differently; a real change in
  // the picture moves far more.
  EXPECT_GE(d.psnr, 38.0) << "the picture changed; if on purpose, rerun with WIRE_UPDATE_GOLDEN=1";
  EXPECT_LE(d.far_fraction, 0.003);

  // The bound catches a small real change: the same frame with G' drawn over it.
  SceneOptions with_graph = no_hud();
  with_graph.graph_overlay = true;
  const FrameDiff changed = compare(render_frame(scene.sim, {CameraKind::iso, 0}, 320, 192, with_graph), want);
  EXPECT_TRUE(changed.psnr < 38.0 || changed.far_fraction > 0.003) << "psnr " << changed.psnr;
}

TEST(Scene, ShelfResponderAndFireHaveTheirColoursWhereTheyAre) {
  SmallScene scene(true, 0);
  const engine::Vec2 fire{15.5, 9.0};
  const Image img = render_frame(scene.sim, {CameraKind::top, 0}, 640, 384, no_hud());
  const Camera cam({CameraKind::top, 0}, scene.s.floor.size, 640.0 / 384);
  auto pixel = [&](engine::Vec3 p) {
    double x, y;
    EXPECT_TRUE(cam.project(p, img.width, img.height, x, y));
    return img.at(static_cast<int>(x), static_cast<int>(y));
  };
  const engine::Vec3 up{0, 0, 1};
  const engine::SimState& st = scene.sim.state();
  const engine::Vec2 shelf = scene.s.shelves[0].pos;
  const engine::Vec2 responder = st.responders[0].pos;

  const Rgb at_shelf = pixel({shelf.x, shelf.y, 3});
  EXPECT_EQ(colour_class(at_shelf), ColourClass::shelf) << describe(at_shelf);
  EXPECT_LT(distance(at_shelf, lit_colour(col::shelf, up, false)), 12) << describe(at_shelf);
  const Rgb at_responder = pixel({responder.x, responder.y, 1});
  EXPECT_EQ(colour_class(at_responder), ColourClass::responder) << describe(at_responder);
  const Rgb at_fire = pixel({fire.x, fire.y, 0});
  EXPECT_EQ(colour_class(at_fire), ColourClass::fire) << describe(at_fire);
  const Rgb open_floor = pixel({15.5, 2.5, 0});
  EXPECT_EQ(colour_class(open_floor), ColourClass::floor) << describe(open_floor);

  // Without the fire the same pixel is floor.
  SmallScene calm(false, 0);
  const Image no_fire = render_frame(calm.sim, {CameraKind::top, 0}, 640, 384, no_hud());
  double x, y;
  ASSERT_TRUE(cam.project({fire.x, fire.y, 0}, 640, 384, x, y));
  const Rgb calm_pixel = no_fire.at(static_cast<int>(x), static_cast<int>(y));
  EXPECT_EQ(colour_class(calm_pixel), ColourClass::floor) << describe(calm_pixel);
}

TEST(Scene, HudWritesTextInItsPanel) {
  SmallScene scene(false, 0);
  SceneOptions hud;
  hud.title = "hud test";
  const Image with = render_frame(scene.sim, {CameraKind::iso, 0}, 640, 360, hud);
  const Image without = render_frame(scene.sim, {CameraKind::iso, 0}, 640, 360, no_hud());
  // A dark panel with light glyphs in the top-left corner; the rest untouched.
  int glyph = 0, changed_elsewhere = 0;
  for (int y = 0; y < with.height; ++y)
    for (int x = 0; x < with.width; ++x) {
      const Rgb a = with.at(x, y), b = without.at(x, y);
      const bool differs = std::abs(a[0] - b[0]) + std::abs(a[1] - b[1]) + std::abs(a[2] - b[2]) > 60;
      if (x < 200 && y < 90) glyph += differs && a[0] > 150 && a[1] > 150 && a[2] > 150;
      else if (x > 320 || y > 180) changed_elsewhere += differs;
    }
  EXPECT_GT(glyph, 150);
  EXPECT_EQ(changed_elsewhere, 0);
}

TEST(Scene, MissingFontLeavesTheHudOutWithAWarning) {
  SmallScene scene(false, 0);
  ::setenv("WIRE_FONT", "/no/such/font.ttf", 1);
  auto ctx = make_gl_context({160, 96, 1});
  SceneRenderer r(scene.model);
  const Camera cam({CameraKind::iso, 0}, scene.s.floor.size, 160.0 / 96);
  r.draw(scene.sim, cam, 160, 96);
  r.draw(scene.sim, cam, 160, 96);
  ::unsetenv("WIRE_FONT");
  ASSERT_EQ(r.warnings().size(), 1u);
  EXPECT_NE(r.warnings()[0].find("/no/such/font.ttf"), std::string::npos) << r.warnings()[0];
  EXPECT_NE(r.warnings()[0].find("no HUD"), std::string::npos) << r.warnings()[0];
}

TEST(Scene, EveryCameraSeesTheFloor) {
  SmallScene scene(false, 0);
  for (const char* spec : {"top", "iso", "follow:0", "follow:2"}) {
    const Image img = render_frame(scene.sim, parse_camera(spec), 320, 180, no_hud());
    int floor_pixels = 0;
    for (int y = 0; y < img.height; ++y)
      for (int x = 0; x < img.width; ++x) floor_pixels += colour_class(img.at(x, y)) == ColourClass::floor;
    EXPECT_GT(floor_pixels, img.width * img.height / 10) << spec;
  }
}

TEST(Scene, MalformedMeshIsDrawnAsABoxWithAWarning) {
  test::ScratchDir dir;
  const engine::Scenario s = test::parse(test::minimal_scenario());
  const engine::Layout L = engine::derive_layout(s);
  engine::Simulation sim(engine::Model::make(s, L));
  sim.reset(1);
  // The renderer is handed shelves whose mesh file is spoiled and was never
  // read (it reads what the scenario loader has not kept).
  engine::Scenario drawn = s;
  for (engine::ShelfType& t : drawn.shelf_types)
    t.mesh = engine::MeshRef{"shelf.obj", dir.write("shelf.obj", "v 1 2\nf 1 2 9\n\x01\x02garbage"), {}, nullptr};
  auto ctx = make_gl_context({320, 192, 1});
  SceneRenderer r(engine::Model::make(drawn, L), no_hud());
  const Camera cam({CameraKind::top, 0}, s.floor.size, 320.0 / 192);
  r.draw(sim, cam, 320, 192);
  const Image img = image_from_rgba(ctx->finish_frame(), 320, 192);
  ASSERT_EQ(r.warnings().size(), 1u);
  EXPECT_NE(r.warnings()[0].find("shelf.obj"), std::string::npos) << r.warnings()[0];
  EXPECT_NE(r.warnings()[0].find("drawn as a box"), std::string::npos) << r.warnings()[0];
  double x, y;
  ASSERT_TRUE(cam.project({s.shelves[0].pos.x, s.shelves[0].pos.y, 3}, 320, 192, x, y));
  EXPECT_EQ(colour_class(img.at(static_cast<int>(x), static_cast<int>(y))), ColourClass::shelf);
}

}  // namespace
}  // namespace wire::render
