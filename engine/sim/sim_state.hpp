// The changing state of one episode, as plain data. The scenario and layout
// are constant; systems are functions over this state (operations.cpp,
// incidents.cpp, fire.cpp, responders.cpp, metrics.cpp).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "engine/base/geometry.hpp"
#include "engine/base/ids.hpp"
#include "engine/layout/op_graph.hpp"
#include "engine/physics/physics_world.hpp"
#include "engine/scenario/scenario.hpp"
#include "engine/sim/traffic.hpp"

namespace wire::engine {


// Where a body driven along a graph is (G' for responders, the lane graph for
// AGVs): at a node, or on an edge from `from` to `to`.
struct GraphPlace {
  NodeId from = kNoNode;
  NodeId to = kNoNode;     // == from when standing at a node
  EdgeId edge;             // the edge being driven, none at a node
  double along = 0;        // m driven along the edge from `from`
  bool at_node() const { return !edge.valid(); }
};

// --- operations (paper Def. 3) ------------------------------------------------

// ω(t) per task.
enum class TaskStatus : uint8_t { pending, in_progress, done, late_done, missed };
const char* to_string(TaskStatus s);

struct Task {
  bool inbound = true;
  int shelf = 0;               // the storage location; v'_i is its access node
  NodeId node = kNoNode;       // v'_i
  int station = 0;             // inbound: source station; outbound: ga_i
  NodeId station_node = kNoNode;
  NodeId lane_node = kNoNode;  // where AGVs load or unload at the shelf (lane graph)
  NodeId lane_station = kNoNode;  // and at the station
  int goods = 1;               // num_i
  double release = 0;          // s
  double expected = 0;         // t_e: s, from path lengths, speed and handling
  double deadline = 0;         // t_d
  double started = -1;         // when an AGV took it (t_n counts from here)
  double finished = -1;
  AgvId agv;
  TaskStatus status = TaskStatus::pending;
  bool deadline_counted = false;  // its deadline has been judged (reward, violations)
  double spent(double now) const { return started < 0 ? 0 : (finished >= 0 ? finished : now) - started; }
};

enum class AgvMode : uint8_t { idle, to_pickup, loading, to_dropoff, unloading, parking, stopped };
const char* to_string(AgvMode m);

struct Agv {
  BodyId body = kNoBody;
  Vec2 pos;
  double yaw = 0;
  double speed = 0;          // m/s along its path
  GraphPlace place;           // on the lane graph (Layout::lanes)
  std::vector<NodeId> route;  // a shortest way to its goal, nodes still to reach (front = next)
  // What `route` was found for: from where, to where, and what blocked the
  // lanes then (SimState::blocking_version, 0: changed since); the same
  // again is not searched.
  NodeId route_from, route_goal;
  uint64_t route_version = 0;
  bool route_clear = false;   // `route` keeps off everything that blocks (not the way through it)
  NodeId goal = kNoNode;
  AgvMode mode = AgvMode::idle;
  TaskId task;
  int carrying = 0;           // goods on board
  double dwell = 0;           // s left loading/unloading
  double stood = 0;           // s standing with work (for the way, or its turn at a station), since it last set off
  int visit = 0;              // its traffic plan's visit it is at or driving to
  bool reached = true;        // it is at that visit's node
  bool failed = false;        // a device failure or fire stopped it (incident type a/c)
  bool held_from = false;     // still holds the node it left
  // Every node and edge it has taken and may still hold (some let go since):
  // what tidy_holds looks at, instead of every place of the lane graph.
  std::vector<NodeId> taken_nodes;
  std::vector<EdgeId> taken_edges;
  bool moving = false;        // on its way (holds the edge it drives)
  bool next_ready = false;    // holds its next visit past this edge: drive through
  bool route_blocked = false; // fallen cargo lies on its way on (traced)
  TaskId blocked_task;        // the operation it was on when that began (traced)
  NodeId home = kNoNode;      // where it parks when idle
};

// --- fire field -----------------------------------------------------------------

// A fire (one incident's flames): the burning fuel packages it has reached.
struct FireCluster {
  double ignited = 0;       // s
  double hrr = 0;           // kW now: the sum of its packages'
  double spray_seconds = 0; // responder-seconds of spraying since the last fire update
  bool alive = true;
  Vec2 centre;              // HRR-weighted centre of its burning packages
  int cells = 0;            // raster cells burning
  int packages = 0;         // packages burning
  std::vector<int> shelves; // the shelves it has set burning (ever), in order
  int origin_shelf = -1;    // the shelf it started on (-1: a device)
  bool put_out = false;     // its last package to go out was put out (not burnt out)
};

// One fuel package (a shelf level, or a burning device): its own t-squared
// growth to its own peak, a fuel-limited decay, a surface temperature while it
// is not burning, and the goods it has lost.
struct FuelPackage {
  int shelf = -1;           // -1: a device (an AGV on fire) at `cell`
  int level = 0;
  uint32_t cell = 0;
  Vec2 centre, half;        // footprint centre and half extents (shelf frame)
  double yaw = 0;           // rad
  double z0 = 0, height = 0;// m: its level's board and clear height
  double extra_fuel = 0;    // kJ beyond its goods (a device's battery and plastics)
  // Burning:
  int cluster = -1;         // its fire; -1 when not burning
  double ignited_at = 0;    // s
  double hrr = 0;           // kW
  double flame = 0;         // m: max(flame height, its own height) at this Q
  double growth_time = 0;   // s along Q = alpha t^2
  double fuel = 0;          // kJ when it ignited
  double released = 0;      // kJ released since it ignited
  double decay_hrr = 0;     // kW when its decay began (0: still growing)
  double peak_share = 0;    // largest Q / Q_peak so far: the share of it the flame has covered
  // Not burning:
  float temperature = 20;   // C, its goods' surface
  int lost_present = 0;     // goods on it already counted lost (damaged, not yet burnt)
  int burnt = 0;            // goods it has burnt since it ignited
};

struct FireField {
  std::vector<FuelPackage> packages;  // shelf levels first (shelf-major), then devices
  std::vector<int> shelf_package;     // first package of each shelf
  // Per raster cell, derived from the packages for views (observations,
  // pictures): fuel left, temperature, burning cluster.
  std::vector<float> fuel;          // kJ
  std::vector<float> fuel_initial;  // kJ, for burnt fractions
  std::vector<float> temperature;   // C
  std::vector<int32_t> cluster;     // burning cluster, -1 when not burning
  std::vector<int32_t> shelf;       // shelf index whose goods the cell holds, -1 for floor
  std::vector<uint32_t> fuel_cells; // cells that can burn (shelf cells and device cells)
  std::vector<uint32_t> burning;    // cells burning now
  std::vector<uint32_t> flames;     // packages burning now
  int burning_packages = 0;         // kept as packages light and go out: a quiet hall's check costs nothing
  IdVec<NodeId, uint8_t> node_hot;  // per G' node: at or above impassable_temperature (each update)
  std::vector<FireCluster> clusters;
  double next_update = 0;           // s
  double total_hrr = 0;             // kW
  bool warm = false;                // some package is above ambient
  int64_t updates = 0;              // field updates so far
};

// --- incidents (paper Defs. 4, 5, 8) ---------------------------------------------

enum class IncidentState : uint8_t { scheduled, no_impact, open, resolved, failed };
const char* to_string(IncidentState s);

// Why an incident failed (docs/model.md): decided when it happens.
enum class FailCause : uint8_t { none, spread, deadline, time_limit, episode_end };
const char* to_string(FailCause c);

struct Incident {
  IncidentType type = IncidentType::device_failure;
  double onset = 0;               // St
  NodeId node = kNoNode;          // Loc
  IncidentState state = IncidentState::scheduled;
  bool chain = false;             // a fire that reached a new node
  AgvId agv;                      // device failures and equipment fires
  int shelf = -1;                 // shelf anomalies (and shelf fires)
  int cluster = -1;               // fires
  size_t shelves_burning = 0;     // fires: shelves its cluster had reached when it took it on
  int cell = -1;                  // fires: where it started (an equipment fire's cell)
  double onset_speed = 0;         // device failures: X's speed until repaired
  std::array<double, 3> x{};      // X = [speed, load, environment] (docs/model.md)
  std::array<double, 3> p{};      // P_Type(I), P_Type(II), P_Type(III)
  double work = 0;                // device failures: responder-seconds done
  bool responded = false;         // a responder has worked on it (handled needs a response)
  int responders_present = 0;
  double resolved_at = -1;
  double failed_at = -1;
  FailCause cause = FailCause::none;
  bool cleared = false;           // failed, and its hazard since removed (no reward)
  bool put_out = false;           // fires: its flames were put out (not burnt out)
  std::vector<BodyId> cargo;      // shelf anomalies: the bodies that fell
};

// Something to respond to: open, or failed with its hazard (a fire, fallen
// cargo, a stopped device) still there.
inline bool active(const Incident& inc) {
  return inc.state == IncidentState::open || (inc.state == IncidentState::failed && !inc.cleared);
}

// --- responders ---------------------------------------------------------------------

// The primitive actions of eq. 3.11: stay; move toward a G' neighbour; respond
// (U_s: repair a stopped device, suppress a fire); pick up / drop cargo (U_c).
enum class ActionKind : uint8_t { stay, move, respond, pickup, drop };
struct ResponderAction {
  ActionKind kind = ActionKind::stay;
  NodeId target = kNoNode;  // for move: a neighbour of the current node (or an end of the current edge)
};

struct Responder {
  BodyId body = kNoBody;
  Vec2 pos;
  double yaw = 0;
  double speed = 0;
  GraphPlace place;
  Vec2 shift;                   // m from G' (keeping right where AGVs drive lanes)
  bool overtaking = false;      // in the other lane, past an AGV standing in its own
  int lane_changes = 0;         // sideways on this edge: there and back at most
  AgvId held_by;                // the AGV it stopped for this step (none: it moved)
  AgvId asked;                  // the AGV it last asked to make way
  ResponderAction action;
  double extinguishant = 0;     // s of spraying left
  int carrying = 0;             // cargo units on board
  std::vector<int> carried_types;    // shelf type of each unit carried
  std::vector<IncidentId> carried_from;  // the shelf anomaly each unit fell in (none: no incident's)
  IncidentId working_on;
  bool spraying = false;
  int exhaustions = 0;          // times its tank ran dry or it was asked to carry too much
};

// --- metrics ------------------------------------------------------------------------

struct EpisodeCounters {
  double reward = 0;           // team reward so far (every responder gets it)
  double loss_value = 0;       // value of goods destroyed
  int ops_done = 0, ops_on_time = 0, ops_late = 0, ops_missed = 0;
  int ops_open = 0;  // of the missed, those not yet due at the end (t_d past the episode)
  int incidents_drawn = 0, incidents_no_impact = 0, incidents_open = 0, incidents_resolved = 0, incidents_failed = 0;
  int chain_fires = 0;
  double safe_distance_seconds = 0;  // responder-device pairs closer than d, integrated
  int safe_distance_breaches = 0;    // times a pair went inside d
  int deadline_violations = 0;       // eq. 3.2 judged at each deadline
  int resource_exhaustions = 0;      // extinguishant ran out, or a pickup found the responder full
  int agv_contacts = 0;              // AGV pairs closer than their footprints (should stay 0)
  int responder_contacts = 0;        // responder-AGV pairs overlapping, per physics step (should stay 0)
  int agv_static_contacts = 0;       // AGV-solid pairs overlapping (a shelf, an obstacle), per physics step
  double responder_held_seconds = 0; // responders stopped short of an AGV's room
  double agv_held_seconds = 0;       // AGVs waiting for a responder to clear their way
  double min_agv_gap = 1e9;          // m between AGV footprints, smallest seen
  double agv_task_seconds = 0;       // AGV-seconds on an operation
  double agv_wait_seconds = 0;       // of those, standing and waiting for the way
  double agv_longest_stand = 0;      // s: the longest an AGV with work stood waiting at one time
  double agv_metres = 0;             // driven by the fleet
};

// Reward terms earned since the last decision (eq. 3.12 before weighting).
// --- trace (engine/sim/trace.hpp) ---------------------------------------------------

enum class TraceKind : uint8_t { onset, responders, goods_lost, failed, resolved, cleared, op_blocked, op_released };
struct TraceEvent {
  double time = 0;
  TraceKind kind = TraceKind::onset;
  int incident = -1;
  int count = 0;      // responders present; goods lost; the task of an operation
  double value = 0;   // severity 1 - P(I) at onset; value of goods lost
  int cluster = -1;   // goods lost: the fire
  int where = -1;     // goods lost: the shelf; operations: the AGV
  FailCause cause = FailCause::none;
  std::array<double, 3> p{};  // onset: P(I), P(II), P(III) then
};
struct TraceLog {
  bool on = false;
  std::vector<TraceEvent> events;  // since the caller last drained them
};

struct PendingReward {
  double succ = 0;  // +r_s per incident handled, -r_s per incident failed
  double work = 0;  // +r_w per operation done in time, -r_w per deadline missed
};

struct SimState {
  double time = 0;
  PendingReward pending;
  int64_t step = 0;
  IdVec<TaskId, Task> tasks;
  IdVec<AgvId, Agv> agvs;
  IdVec<ResponderId, Responder> responders;
  IdVec<IncidentId, Incident> incidents;
  std::vector<int> shelf_goods;        // w_i now
  IdVec<NodeId, double> node_loss;     // f(t) per G' node, value destroyed in its area
  IdVec<NodeId, uint8_t> node_blocked; // fallen cargo covers the G' node
  IdVec<EdgeId, uint8_t> edge_blocked;
  IdVec<NodeId, uint8_t> lane_node_blocked;  // the same on the lane graph
  IdVec<EdgeId, uint8_t> lane_edge_blocked;
  IdVec<NodeId, AgvId> node_holder;    // AGV reservation per lane-graph node (none: free)
  IdVec<EdgeId, AgvId> edge_holder;    // and per lane-graph edge
  TrafficPlanner traffic;              // the fleet's plans (engine/sim/traffic.hpp)
  double next_replan = 0;              // s
  uint64_t blocking_version = 1;       // changes with fallen cargo on the lanes and with failed AGVs
  bool replan = false;                 // plan again at the next step (a new goal, a new obstacle)
  struct SlotBody {
    int slot;
    BodyId body;  // none until the shelf is disturbed (cargo.hpp)
  };
  std::vector<std::vector<SlotBody>> shelf_cargo;  // goods still in each shelf's slots
  struct FloorCargo {
    BodyId body;
    int type;  // shelf type it came from (size, mass)
  };
  std::vector<FloorCargo> floor_cargo;  // cargo bodies off their shelves
  FireField fire;
  EpisodeCounters counters;
  TraceLog trace;
  IdVec<NodeId, uint8_t> vf_ever;      // node ever in V^f (n_vf)
  bool blew_up = false;                // physics went non-finite; the episode ended
  std::string blow_up_message;
};

}  // namespace wire::engine
