// wire graph FILE --out DIR: G' as JSON and DOT, and a map of the layout.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "engine/layout/graph_io.hpp"
#include "engine/layout/layout.hpp"
#include "engine/base/output_file.hpp"
#include "engine/scenario/scenario.hpp"
#include "render/map_image.hpp"
#include "render/png_io.hpp"
#include "tools/commands.hpp"

namespace wire::tools {

namespace {
struct GraphArgs {
  std::string file;
  std::string out = ".";
  int size = 1600;
  bool no_graph = false;
};
}  // namespace

void add_graph(CLI::App& app, Action& action) {
  auto a = std::make_shared<GraphArgs>();
  CLI::App* cmd = app.add_subcommand("graph", "Write a scenario's operation graph G' (JSON, DOT) and a map (PNG)");
  cmd->footer(
      "Writes to DIR: graph.json (G' nodes, edges with their paths, shelf access points, and G; see\n"
      "docs/operation-graph.md), graph.dot (GraphViz: neato -n -Tsvg graph.dot) and map.png (a top-down\n"
      "map of the layout with G' and the AGVs' one-way lanes drawn over it). Files are written whole or not at all.");
  cmd->add_option("FILE", a->file, "Scenario YAML file")->required();
  cmd->add_option("-o,--out", a->out, "Output folder (created if missing)")->capture_default_str();
  cmd->add_option("--size", a->size,
                  "Longer side of map.png in pixels; the map keeps to 2..60 px per metre of floor, so a size outside "
                  "that for the floor is changed, with a warning")
      ->check(CLI::Range(200, 8000))
      ->capture_default_str();
  cmd->add_flag("--no-graph", a->no_graph, "Draw the layout without G' on map.png");
  cmd->callback([&action, a] {
    action = [a] {
      const engine::Scenario s = engine::load_scenario(a->file);
      const engine::Layout L = engine::derive_layout(s);
      print_input_warnings(s, L);
      render::MapOptions opt;
      opt.max_side_px = a->size;
      opt.draw_graph = !a->no_graph;
      const render::Image map = render::draw_layout_map(s, L, opt);
      bool clamped = false;
      const double ppm = render::map_scale(s, opt, &clamped);
      if (clamped)
        std::fprintf(stderr, "warning: --size %d: map.png is %dx%d instead, drawn at %g px/m (the map keeps to %g..%g px/m)\n",
                     a->size, map.width, map.height, ppm, render::kMinPxPerM, render::kMaxPxPerM);
      engine::OutputDir out(a->out);
      const std::filesystem::path dir(a->out);
      engine::write_file_atomic((dir / "graph.json").string(), engine::graph_json(s, L));
      engine::write_file_atomic((dir / "graph.dot").string(), engine::graph_dot(s, L));
      render::write_png((dir / "map.png").string(), map);
      out.keep();
      const engine::LayoutSummary m = engine::summarise(s, L);
      std::printf("%s: G' |V'|=%d |E'|=%d; AGV lanes: %d corridors with a lane each way, %d with one -> "
                  "%s/{graph.json, graph.dot, map.png}\n",
                  s.name.c_str(), m.gp_nodes, m.gp_edges, L.lanes.two_lane_corridors, L.lanes.one_lane_corridors,
                  a->out.c_str());
      return int(kOk);
    };
  });
}

}  // namespace wire::tools
