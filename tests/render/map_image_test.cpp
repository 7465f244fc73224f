// The layout map: things are drawn where they are, in their colours.
#include "render/map_image.hpp"

#include <gtest/gtest.h>

#include "support/test_files.hpp"

namespace wire::render {
namespace {

int colour_distance(Rgb a, Rgb b) {
  return std::abs(a[0] - b[0]) + std::abs(a[1] - b[1]) + std::abs(a[2] - b[2]);
}

TEST(MapImage, ShelvesStationsAndGraphLandOnTheirPixels) {
  const engine::Scenario s = test::parse(test::minimal_scenario());
  const engine::Layout L = engine::derive_layout(s);
  MapOptions opt;
  opt.max_side_px = 824;  // 40 px per metre on a 20 m floor
  const Image img = draw_layout_map(s, L, opt);
  const double ppm = map_scale(s, opt);
  ASSERT_DOUBLE_EQ(ppm, 40.0);
  EXPECT_EQ(img.width, 20 * 40 + 2 * kMapMargin);
  EXPECT_EQ(img.height, 12 * 40 + 2 * kMapMargin);
  const auto px = [&](engine::Vec2 p) {
    return img.at(static_cast<int>(kMapMargin + p.x * ppm), static_cast<int>(kMapMargin + (s.floor.size.y - p.y) * ppm));
  };
  // Inside a shelf (clear of the outline), on free floor, at a station's corner.
  EXPECT_LT(colour_distance(px({5.2, 4.1}), map_colours::shelf), 12);
  EXPECT_LT(colour_distance(px({15, 9}), map_colours::agv_floor), 12);
  // An edge's middle point is drawn in the edge colour.
  const engine::OpEdge& e = L.gp.edges[0];
  const engine::Vec2 mid = 0.5 * (e.path[0] + e.path[1]);
  EXPECT_LT(colour_distance(px(mid), map_colours::edge), 120);
  const Image plain = draw_layout_map(s, L, {false, 824});
  EXPECT_LT(colour_distance(plain.at(static_cast<int>(kMapMargin + mid.x * ppm),
                                     static_cast<int>(kMapMargin + (12 - mid.y) * ppm)),
                            map_colours::agv_floor),
            12);
}

}  // namespace
}  // namespace wire::render

namespace wire::render {
namespace {

// The AGVs' one-way lanes are drawn in their colour, and only with the graph.
TEST(MapImage, LanesAreDrawnWithTheGraph) {
  const engine::Scenario s = engine::load_scenario(test::repo_path("scenarios/layout-a-3x6.yaml"));
  const engine::Layout L = engine::derive_layout(s);
  MapOptions opt;
  opt.max_side_px = 1624;  // 40 px per metre on the 40 m floor
  const double ppm = map_scale(s, opt);
  const auto px = [&](const Image& img, engine::Vec2 p) {
    return img.at(static_cast<int>(kMapMargin + p.x * ppm), static_cast<int>(kMapMargin + (s.floor.size.y - p.y) * ppm));
  };
  const Image with = draw_layout_map(s, L, opt);
  opt.draw_graph = false;
  const Image without = draw_layout_map(s, L, opt);
  int drawn = 0, lanes = 0;
  for (size_t e = 0; e < L.lanes.g.edges.size(); ++e) {
    if (!L.lanes.one_way[e]) continue;
    const engine::OpEdge& ed = L.lanes.g.edges[e];
    // A quarter of the way along: on the line, clear of the arrowhead and nodes.
    const engine::Vec2 q = ed.path.front() + 0.25 * (ed.path.back() - ed.path.front());
    ++lanes;
    drawn += colour_distance(px(with, q), map_colours::lane) < 120;
    EXPECT_GT(colour_distance(px(without, q), map_colours::lane), 120);
  }
  ASSERT_GT(lanes, 100);
  EXPECT_GT(drawn, lanes * 9 / 10);
}

}  // namespace
}  // namespace wire::render
