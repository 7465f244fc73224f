// The one scratch arena of a Simulation (Box2D's stack allocator, as named
// buffers): memory the systems reuse every step so that a warm episode
// allocates nothing. Never part of the episode's state: its contents mean
// nothing between calls.
#pragma once

#include <cstdint>
#include <vector>

#include "engine/base/geometry.hpp"
#include "engine/layout/op_graph.hpp"
#include "engine/sim/responders.hpp"
#include "engine/sim/sim_state.hpp"

namespace wire::engine {

struct SimScratch {
  SearchScratch search;
  // Operations: routes, dispatch, deadlock cycles.
  std::vector<NodeId> path;
  std::vector<TaskId> ready;
  std::vector<AgvId> idle;
  NodeDistances dist;
  IdVec<AgvId, AgvId> waits_for;
  std::vector<AgvId> chain;
  IdVec<AgvId, uint8_t> done;
  IdVec<AgvId, int> pos;
  IdVec<NodeId, uint8_t> in_way, seen;  // retreat's search
  IdVec<NodeId, NodeId> prev;
  std::vector<NodeId> queue;
  // Fire: packages burning, clusters' HRR weights, cells ignited by the last update.
  std::vector<uint32_t> flames;
  std::vector<double> weight;
  std::vector<size_t> ignited;
  // Responders: what one may do now.
  ActionOptions options;
};

}  // namespace wire::engine
