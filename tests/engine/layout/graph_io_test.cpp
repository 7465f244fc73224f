#include "engine/layout/graph_io.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/test_files.hpp"

namespace wire::engine {
namespace {

TEST(GraphIo, JsonHoldsWhatTheGraphHolds) {
  const Scenario s = test::parse(test::minimal_scenario());
  const Layout L = derive_layout(s);
  const auto j = nlohmann::json::parse(graph_json(s, L));
  EXPECT_EQ(j["format"], "wire-graph");
  EXPECT_EQ(j["scenario"], "test");
  const auto& gp = j["operation_graph"];
  ASSERT_EQ(gp["nodes"].size(), L.gp.nodes.size());
  ASSERT_EQ(gp["edges"].size(), L.gp.edges.size());
  EXPECT_EQ(gp["access"].size(), L.gp.access.size());
  for (size_t i = 0; i < L.gp.edges.size(); ++i) {
    EXPECT_EQ(gp["edges"][i]["a"], L.gp.edges[i].a.value());
    EXPECT_NEAR(gp["edges"][i]["length"].get<double>(), L.gp.edges[i].length, 1e-6);
  }
  int stations = 0;
  for (const auto& n : gp["nodes"]) {
    EXPECT_EQ(n["f"], 0.0);
    stations += n.contains("station");
  }
  EXPECT_EQ(stations, 3);
  EXPECT_EQ(j["physical_graph"]["nodes"].size(), 13u);
  const auto summary = summarise(s, L);
  EXPECT_EQ(summary.shelves, 10);
  EXPECT_EQ(summary.goods, 120);
  EXPECT_EQ(summary.gp_edges, static_cast<int>(L.gp.edges.size()));
}

TEST(GraphIo, DotNamesEveryNodeAndEdge) {
  const Scenario s = test::parse(test::minimal_scenario());
  const Layout L = derive_layout(s);
  const std::string dot = graph_dot(s, L);
  EXPECT_EQ(dot.find("graph operation_graph {"), dot.find('\n') + 1);
  size_t edges = 0;
  for (size_t p = dot.find(" -- "); p != std::string::npos; p = dot.find(" -- ", p + 1)) ++edges;
  EXPECT_EQ(edges, L.gp.edges.size());
  EXPECT_NE(dot.find("n" + std::to_string(L.gp.nodes.size() - 1) + " [pos="), std::string::npos);
}

TEST(GraphIo, RoleNames) {
  EXPECT_EQ(roles_string(kJunction | kAccess), "access+junction");
  EXPECT_EQ(roles_string(0), "corridor");
  EXPECT_STREQ(face_name(Face::neg_y), "-y");
}

}  // namespace
}  // namespace wire::engine
