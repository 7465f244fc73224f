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
  // Operations: routes, dispatch, the fleet's planning rounds.
  std::vector<NodeId> path;
  std::vector<TaskId> ready;
  std::vector<AgvId> idle;
  NodeDistances dist;
  std::vector<TrafficAgent> traffic_agents;
  std::vector<Visit> held_next;
  std::vector<int> progress;
  IdVec<NodeId, uint8_t> on_way, seen;  // clearing the ways of parked AGVs
  IdVec<NodeId, uint8_t> idle_at;       // dispatch: where idle AGVs stand
  std::vector<int> station_work;        // dispatch: operations under way per station
  std::vector<NodeId> queue;
  // Lane places touching a responder now: kResponderStands where one stands
  // (closed while it does), kResponderPasses where one drives by (this round only).
  static constexpr uint8_t kResponderStands = 1, kResponderPasses = 2;
  IdVec<NodeId, uint8_t> responder_node;
  IdVec<EdgeId, uint8_t> responder_edge;
  std::vector<uint8_t> yield_node, yield_edge;  // lane places a moving responder's way needs
  std::vector<Vec2> responder_way;
  std::vector<NodeId> near_nodes;  // LaneIndex::query's answers
  std::vector<EdgeId> near_edges;
  // Fire: packages burning, clusters' HRR weights, cells ignited by the last update.
  std::vector<uint32_t> flames;
  std::vector<double> weight;
  std::vector<size_t> ignited;
  // Responders: what one may do now.
  ActionOptions options;
};

}  // namespace wire::engine
