// Responders and AGVs keep their bodies apart (docs/model.md, "Responders
// among AGVs"). Both are kinematic, so neither may be left to the contact
// solver: each keeps out of the room the other has claimed.
//  - An AGV's room is its footprint now and, while it drives, every
//    footprint along what it holds ahead (the rest of its edge, and the next
//    one when driving through): it does not stop short of its edge's end.
//    Standing (at a node, or stopped on an edge by a failure) it claims only
//    its footprint, and sets off only onto a way clear of responders, as a
//    real AGV's safety field keeps it.
//  - A responder's room is its footprint now.
// A responder does not move into an AGV's room: it stops, or overtakes by
// the other lane (responders.cpp). The fleet plans round responders standing
// still, gives way to those on the move (traffic.hpp, yields) and makes way
// for one held up (TrafficAgent::make_way).
#pragma once

#include "engine/sim/sim_context.hpp"
#include "engine/sim/sim_state.hpp"

namespace wire::engine {

// m: the gap bodies keep beyond touching (covers sampling the path every 5 cm).
inline constexpr double kBodyMargin = 0.05;

// The gap between a responder footprint at (p, yaw) and AGV i's room
// (negative: they overlap by that much); the smallest over every AGV.
double gap_to_agv(const SimContext& c, const SimState& st, size_t i, Vec2 p, double yaw);
double gap_to_agvs(const SimContext& c, const SimState& st, Vec2 p, double yaw);

// Whether AGV i, stopped on its edge, may drive on: its way to the edge's
// end (and on, driving through) clears every responder.
bool way_on_clear_of_responders(const SimContext& c, const SimState& st, size_t i);

// Whether an AGV at lane node `from` may drive lane edge e: every footprint
// along it clears every responder by kBodyMargin.
bool lane_edge_clear_of_responders(const SimContext& c, const SimState& st, EdgeId e, NodeId from);

// Whether an AGV footprint at (p, yaw) clears every responder by kBodyMargin.
bool footprint_clear_of_responders(const SimContext& c, const SimState& st, Vec2 p, double yaw);

// Whether an AGV anywhere on lane node n (any heading) would come within
// kBodyMargin of responder r: what the fleet plans round while r stands.
bool lane_node_near_responder(const SimContext& c, const Responder& r, NodeId n);
bool lane_edge_near_responder(const SimContext& c, const Responder& r, EdgeId e);

// Whether a responder on G' node n would touch an AGV standing still (never
// inside a two-lane corridor: it keeps to its lane there).
bool agv_stands_at(const SimContext& c, const SimState& st, NodeId n);

// Where a moving responder will be until the end of the G' edge it drives
// (or is about to): points every 5 cm, from where it is.
void responder_way(const SimContext& c, const Responder& r, std::vector<Vec2>& out);
// Marks the lane nodes and edges an AGV on them could touch a responder
// anywhere along `way` (any heading of either); near_nodes / near_edges are
// scratch for the lane index's candidates.
void mark_near_way(const SimContext& c, const std::vector<Vec2>& way, std::vector<uint8_t>& nodes, std::vector<uint8_t>& edges,
                   std::vector<NodeId>& near_nodes, std::vector<EdgeId>& near_edges);

}  // namespace wire::engine
