// AGV traffic: lifelong multi-agent path finding over a graph of lanes
// (docs/model.md, "Traffic"). A rolling-horizon planner (RHCR, Li et al. 2021) plans every
// AGV in priority order with space-time A* over a reservation table
// (cooperative A*, Silver 2005) in a window of W steps; the plan is executed
// through its action dependency graph (Hönig et al. 2019): an AGV starts a
// visit only once every earlier planned visit to that place by another AGV is
// over, so executed motion keeps the plan's order whatever the delays of
// acceleration, and no two AGVs wait on each other. What the window cannot
// see out of (head on in a long one-lane piece, a cycle of AGVs) a rescue
// ends: the most senior AGV that has stood kRescueAfter is seen to its goal,
// those on its way sent off it (push and swap, Luna & Bekris 2011); one that
// has not moved kRescueFor into its rescue passes the rescue on to the next.
#pragma once

#include <cstdint>
#include <vector>

#include "engine/base/fn_ref.hpp"
#include "engine/base/ids.hpp"
#include "engine/layout/op_graph.hpp"
#include "engine/sim/reservation_table.hpp"

namespace wire::engine {

// What the search's open states can name (traffic.cpp, TrafficPlanner::Open).
constexpr int kStepBits = 8, kNodeBits = 24;

// The graph as the planner sees it: time steps per edge at the fleet's speed.
struct TrafficMap {
  const OperationGraph* g = nullptr;
  const ReservationConflicts* conflicts = nullptr;
  const std::vector<uint8_t>* one_way = nullptr;  // per edge: driven from a to b only (none: all both ways)
  bool drivable(EdgeId e, NodeId from) const { return !one_way || !(*one_way)[e.index()] || g->edges[e].a == from; }
  double step = 0.5;        // s per time step
  int window = 24;          // steps planned ahead (W)
  IdVec<EdgeId, int> steps; // time steps to drive each edge
  int max_steps = 1;        // the most of them
  std::vector<uint8_t> clear;  // per node: a junction or touching one (keep clear)
  bool keep_clear(NodeId n) const { return clear[n.index()] != 0; }
};
// `junctions` marks where ways meet, to be kept clear (none: nowhere).
TrafficMap make_traffic_map(const OperationGraph& g, const ReservationConflicts& rc, const std::vector<uint8_t>* one_way,
                            const std::vector<uint8_t>* junctions, double speed, double step = 0.5, int window = 24);

// One AGV as the planner sees it.
struct TrafficAgent {
  NodeId at = kNoNode;      // the node it stands on, or the node its edge leads to
  NodeId left = kNoNode;    // on an edge: the node it left (still near it)
  EdgeId edge;              // on an edge: that edge
  int arrive = 0;           // steps until it is at `at`
  int busy = 0;             // steps it must stay at `at` once there (handling)
  NodeId goal = kNoNode;    // where it is bound (none: stay)
  bool fixed = false;       // stopped for good: an obstacle where it stands
  bool idle = false;        // no work: it gives way (never planned ahead of those it is in the way of)
  bool make_way = false;    // a responder is held up by it: off where it stands, if it can
  double rank = 0;          // lower plans first
  double stood = 0;         // s it has stood with work (past TrafficPlanner::kRescueAfter: rescued)
};

// One planned visit: the AGV occupies `node` over steps [start, end]; it
// drives in from the previous visit's node (over `via`) from `start` and is
// there from `arrive`. The last visit lasts to the window's end.
struct Visit {
  NodeId node = kNoNode;
  EdgeId via;
  int start = 0, arrive = 0, end = 0;
};

struct TrafficStats {
  int64_t plans = 0;        // planning rounds
  int64_t searches = 0;     // single-agent searches
  int64_t expansions = 0;   // A* states expanded
  int64_t failed = 0;       // searches that found no plan
  int64_t failed_expansions = 0;  // the states those expanded
  int64_t repairs = 0;      // conflicts solved by a group search
  int64_t fallbacks = 0;    // AGVs left standing with no conflict-free plan
  int64_t rescues = 0;      // rescues begun (an AGV that stood too long seen to its goal)
  int64_t escapes = 0;      // AGVs sent off a rescued one's way (once a rescue each)
  int64_t abandoned = 0;    // rescues passed on: the rescued AGV stood kRescueFor without moving
  int64_t agents = 0;       // agents planned, over every round
  double seconds = 0;       // wall time in plan() (for benchmarks; results never read it)
};

class TrafficPlanner {
 public:
  // Plans every agent from where it is. `open_node` / `open_edge` say what
  // an AGV may use (fallen cargo, fire); stopped agents are obstacles.
  // `yield_node` / `yield_edge` (per node / edge, none: nowhere) are ways
  // that must be left clear from kYieldFrom steps on: a responder is coming
  // through, and AGVs give way to it. `passing_node` / `passing_edge` are
  // closed this round only (a responder driving by): the searches keep off
  // them, the distance fields do not see them, so that one moving body does
  // not make every field stale each round.
  void plan(const TrafficMap& m, const std::vector<TrafficAgent>& agents, OperationGraph::NodeFilter open_node = nullptr,
            OperationGraph::EdgeFilter open_edge = nullptr, const std::vector<uint8_t>* yield_node = nullptr,
            const std::vector<uint8_t>* yield_edge = nullptr, const std::vector<uint8_t>* passing_node = nullptr,
            const std::vector<uint8_t>* passing_edge = nullptr);
  static constexpr int kYieldFrom = 6;  // steps (3 s): time to drive off
  static constexpr int kMakeWayBy = 4;  // steps (2 s): an AGV asked to make way is off its node by then
  static constexpr double kRescueAfter = 20;  // s an AGV with work stands before it is rescued
  static constexpr double kRescueFor = 20;    // s it may stand still rescued before the rescue passes on
  static constexpr int kKeepClear = 20;       // steps: the cost of a plan ending where ways meet (not the rescued AGV's)

  const std::vector<Visit>& visits(size_t agent) const { return plans_[agent]; }
  // The action dependency graph: may `agent` start its visit k, given how
  // far every agent has come (progress[j]: the last visit j has reached)?
  bool may_start(const TrafficMap& m, size_t agent, size_t k, const std::vector<int>& progress) const;
  const TrafficStats& stats() const { return stats_; }
  // Ghosts: every AGV plans as if it were alone (the bound traffic is measured against).
  bool ghosts = false;

 private:
  // Steps to `goal` from every node (Dijkstra with a bucket per distance,
  // Dial 1969), found only as far out as was asked: a node's entry is final
  // once the buckets up to it are done (`next` past it, or none waiting).
  struct Field {
    NodeId goal;
    uint64_t version = 0;
    std::vector<int> steps;
    std::vector<std::vector<int32_t>> ring;  // the nodes waiting, by distance modulo its size
    int next = 0;                            // the distance whose bucket is done next
    size_t waiting = 0;                      // entries in the ring
  };
  static constexpr size_t kRepairGroup = 4;   // AGVs in one group search
  static constexpr size_t kRepairNodes = 128; // its constraint-tree nodes at most

  // A constraint on one search: it may not hold `node` (or drive `edge`) over steps [t0, t1].
  struct Forbid {
    NodeId node;
    EdgeId edge;
    int t0, t1;
  };
  // Where and when a plan holds a node or drives an edge.
  struct Span {
    NodeId node;
    EdgeId edge;
    int t0, t1;
  };
  // A step of an AGV's shortest way, as if it were alone.
  struct WayStep {
    EdgeId edge;
    NodeId node;
    int step;  // when it would get there
  };

  bool search(const TrafficMap& m, size_t me, const TrafficAgent& a);
  bool free_at(const TrafficMap& m, NodeId n, int t, int me) const;
  bool edge_free(const TrafficMap& m, NodeId from, NodeId to, EdgeId e, int t0, int t1, int me) const;
  Field& field(const TrafficMap& m, NodeId goal);
  // Steps from n to f's goal (kFar: no way), the field grown as far as that needs.
  int dist(const TrafficMap& m, Field& f, NodeId n) {
    const int d = f.steps[n.index()];
    return f.waiting == 0 || d < f.next ? d : grow(m, f, n);
  }
  int grow(const TrafficMap& m, Field& f, NodeId n);
  void way_of(const TrafficMap& m, const TrafficAgent& a, std::vector<WayStep>& way, int limit);
  void rescue(const TrafficMap& m, std::vector<TrafficAgent>& agents);
  NodeId escape_from(const TrafficMap& m, const std::vector<TrafficAgent>& agents, size_t who, size_t pusher);
  void plan_alone(const TrafficMap& m, const std::vector<TrafficAgent>& agents, size_t i, std::vector<uint8_t>& planned,
                  const std::vector<Forbid>* keep_off);
  bool first_conflict(const TrafficMap& m, size_t x, size_t y, int& t, int& t_end, Span& px, Span& py);
  bool repair(const TrafficMap& m, const std::vector<TrafficAgent>& agents, const std::vector<size_t>& group);
  void reserve(const TrafficMap& m, size_t me);
  void reserve_all(const TrafficMap& m, const std::vector<uint8_t>& planned);
  void reserve_committed(const TrafficMap& m);

  const std::vector<TrafficAgent>* agents_ = nullptr;  // the round's agents
  const std::vector<Forbid>* forbid_ = nullptr;        // the searching agent's constraints
  const std::vector<uint8_t>* yield_node_ = nullptr;   // the round's ways to give way on
  const std::vector<uint8_t>* yield_edge_ = nullptr;
  bool ignore_reservations_ = false;
  int last_cost_ = 0;  // the last search's cost, in quarter steps (with the heuristic past the window)
  std::vector<Span> spans_a_, spans_b_;

  std::vector<std::vector<Visit>> plans_;
  ReservationTable table_;         // who holds each node and edge at each step (agent + 1)
  std::vector<uint8_t> closed_node_;  // lasting: cargo, fire, stopped AGVs (and what touches them)
  std::vector<uint8_t> closed_edge_;
  std::vector<uint8_t> blocked_node_, blocked_edge_;  // closed this round: the lasting and the passing
  // Per edge, this round: an end or a node near it closed (kClosed), or to
  // be left to a responder (kYield); edge_free's static part, gathered once.
  static constexpr uint8_t kClosed = 1, kYield = 2;
  std::vector<uint8_t> edge_static_;
  uint64_t version_ = 0;           // of the lasting closures
  static constexpr size_t kFields = 256;
  std::vector<Field> fields_;      // distance fields per goal, reused while closures last
  std::vector<int32_t> field_of_;  // per node: the slot of the last field made for it as a goal (-1: none)
  size_t next_field_ = 0;
  // Per round, reused: the next closures, who plans first, who is planned,
  // the inheritance's stack, and each of its levels' way and constraints.
  std::vector<uint8_t> next_closed_node_, next_closed_edge_, promoted_, planned_, on_stack_;
  std::vector<size_t> stack_;  // the inheritance's chain being planned, first pusher first
  std::vector<std::vector<WayStep>> ways_;
  std::vector<std::vector<Forbid>> keep_offs_;
  // A* memory, reused.
  std::vector<int32_t> g_, parent_;
  std::vector<uint32_t> stamp_;
  uint32_t generation_ = 0;
  // An open state, ordered by one key: cost f, then the later step first,
  // then the lower node (kStepBits and kNodeBits of it; make_traffic_map
  // refuses graphs and windows past them).
  struct Open {
    uint64_t key;
    int32_t g, state;
  };
  std::vector<Open> heap_;
  std::vector<int32_t> trail_;
  std::vector<size_t> order_;
  std::vector<int> rank_pos_;
  std::vector<uint8_t> stood_;       // per agent: found no way last round (plans first in the next)
  std::vector<size_t> sequence_;     // the order agents were planned in
  // The rescue: whom it sees to which goal, and where each AGV sent off its
  // way waits (none: not sent); the round's agents with those goals; the
  // rescued one's way (places touching it marked) and the escapes' search.
  int32_t rescued_ = -1;
  NodeId rescued_goal_;
  double rescued_stood_ = 0;          // s it had stood when its rescue began (or when it last moved since)
  std::vector<uint8_t> passed_over_;  // per agent: its rescue was given up; not again until it has moved
  std::vector<NodeId> escape_;
  std::vector<TrafficAgent> round_;
  std::vector<WayStep> rescue_way_;
  std::vector<uint8_t> on_way_, near_rescued_, taken_, sent_, queued_;
  static constexpr size_t kEscapesAtMost = 32;  // AGVs sent off in one round
  std::vector<int32_t> esc_dist_, esc_parent_;
  std::vector<NodeId> esc_path_, esc_touched_;  // its way out; the entries the last search wrote
  std::vector<std::pair<size_t, size_t>> esc_queue_;  // (who, for whom)
  std::vector<std::pair<int32_t, int32_t>> esc_heap_;
  std::vector<int32_t> stander_;     // per node: the unplanned agent standing there
  // Per node, the visits planned there: (agent, visit index); per edge, the
  // visits driving in over it.
  std::vector<std::vector<std::pair<int32_t, int32_t>>> at_node_, at_edge_;
  std::vector<int32_t> at_node_used_, at_edge_used_;  // the entries filled (the next round empties only those)
  TrafficStats stats_;
};

}  // namespace wire::engine
