// G and G' written out: JSON (for programs) and GraphViz DOT (for people).
#pragma once

#include <string>

#include "engine/layout/layout.hpp"
#include "engine/scenario/scenario.hpp"

namespace wire::engine {

// The sizes `wire validate` prints.
struct LayoutSummary {
  int shelves = 0;
  int goods = 0;
  int g_nodes = 0, g_edges = 0;
  int gp_nodes = 0, gp_edges = 0;
};
LayoutSummary summarise(const Scenario& s, const Layout& L);

// Deterministic: the same scenario gives byte-identical text.
std::string graph_json(const Scenario& s, const Layout& L);
// Node positions in points at 36 pt/m: draw with `neato -n -Tsvg`.
std::string graph_dot(const Scenario& s, const Layout& L);

std::string roles_string(uint8_t roles);  // "junction+access"

}  // namespace wire::engine
