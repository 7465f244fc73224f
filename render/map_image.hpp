// A top-down map of a layout: floor, the floor AGVs can use, solids, stations,
// and G' drawn over them, with the AGVs' lanes and crosses where responders
// cannot go. For `wire graph` and the docs.
#pragma once

#include "engine/layout/layout.hpp"
#include "engine/scenario/scenario.hpp"
#include "render/image.hpp"

namespace wire::render {

struct MapOptions {
  bool draw_graph = true;
  int max_side_px = 1600;  // the longer image side
  bool draw_lanes = true;  // the AGVs' one-way lanes, with arrows
};

// Colours, so tests can look for them.
namespace map_colours {
inline constexpr Rgb background{250, 250, 250};
inline constexpr Rgb floor{222, 222, 218};
inline constexpr Rgb agv_floor{242, 242, 236};
inline constexpr Rgb shelf{196, 132, 62};
inline constexpr Rgb obstacle{90, 90, 96};
inline constexpr Rgb edge{40, 96, 200};
inline constexpr Rgb junction{20, 50, 130};
inline constexpr Rgb access{20, 150, 150};
inline constexpr Rgb lane{225, 105, 25};
inline constexpr Rgb unreachable{200, 20, 30};  // a cross: G' nodes responders cannot reach
Rgb station(engine::StationKind kind);
}  // namespace map_colours

Image draw_layout_map(const engine::Scenario& s, const engine::Layout& L, const MapOptions& opt = {});

// Pixels per metre that draw_layout_map uses (max_side_px over the floor's
// longer side, kept within [kMinPxPerM, kMaxPxPerM]: legible lines on a
// hall, no giant images of a room), and the margin in pixels.
inline constexpr double kMinPxPerM = 2, kMaxPxPerM = 60;
double map_scale(const engine::Scenario& s, const MapOptions& opt, bool* clamped = nullptr);
inline constexpr int kMapMargin = 12;

}  // namespace wire::render
