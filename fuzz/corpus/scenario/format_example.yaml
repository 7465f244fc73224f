version: 1                      # required
name: layout-a-3x6              # required, [a-z0-9-]+
description: free text          # optional
seed: 42                        # optional, default 0; every run with the same seed is identical

floor:
  size: [40, 24]                # required, x and y extent
  raster: 0.25                  # optional, cell size of the occupancy raster and fire grid

racks:                          # blocks of identical shelves
  - id: A                       # unique among racks and shelves
    origin: [6, 4]              # centre of the first shelf (row 0, col 0)
    rows: 4                     # along the block's local y
    cols: 10                    # along the block's local x
    spacing: [1.3, 3.4]         # centre-to-centre, local x then local y
    yaw: 0                      # optional: turns the whole block, and each shelf in it, about origin
    shelf:
      size: [1.2, 1.0, 2.4]     # footprint x, y and height
      levels: 3                 # storage levels
      goods_per_level: 4
      good_mass: 8              # kg per unit of goods (cargo body mass)
      good_value: 100           # loss when one unit burns or is destroyed
      mesh: assets/shelf.obj # optional; a box of `size` when absent (see Meshes below)

shelves:                        # optional single shelves: same keys as rack.shelf plus id, pos, yaw

obstacles:                      # optional: pillars, walls, machines
  - {id: pillar-1, pos: [20, 12], size: [0.6, 0.6, 6], yaw: 0, mesh: optional}

stations:                       # at least one inbound, one outbound, one depot
  - {id: in-1,  kind: inbound,   pos: [2, 20]}
  - {id: out-1, kind: outbound,  pos: [38, 2]}
  - {id: depot, kind: depot,     pos: [2, 2]}     # responders start here
  - {id: chg-1, kind: charger,   pos: [2, 12]}    # optional
  - {id: drop,  kind: drop_zone, pos: [38, 22]}   # optional: where cleared cargo goes

fleet:                          # AGVs that run operations
  count: 10
  size: [0.9, 0.7, 0.35]
  max_speed: 1.5
  mesh: optional

responders:                     # the learning agents (n in the paper)
  count: 3
  size: [0.8, 0.8, 0.6]
  max_speed: 2.0
  safe_distance: 1.0            # d in eq. 3.3
  carry_capacity: 2             # cargo units per trip (resource constraint)
  extinguishant: 60             # seconds of suppression before refilling at the depot
  mesh: optional

operations:
  count: 40                     # inbound + outbound tasks per episode
  inbound_share: 0.5
  goods: [1, 4]                 # num_i drawn uniformly in this range
  release: [0, 240]             # release times drawn uniformly in this window
  deadline_slack: [1.5, 3.0]    # t_d = release + slack * t_e, t_e from path length and speed

incidents:
  count: 6                      # incidents per episode (the paper's 4, 6, 8)
  types: {device_failure: 1, shelf_anomaly: 1, fire: 1}   # relative weights
  onset: [10, 180]              # start times drawn uniformly in this window
  response_time: 20             # CT in eq. 3.4: seconds one responder needs
  severity:                     # multinomial logit per type (eq. 3.1); X = [speed, load, environment]
    device_failure: {alpha: [0.0, -0.4, -1.2], beta: [[0,0,0],[0.3,0.1,0.2],[0.5,0.2,0.4]]}
    shelf_anomaly:  {alpha: [0.0, -0.2, -1.0], beta: [[0,0,0],[0.1,0.4,0.2],[0.2,0.6,0.3]]}
    fire:           {alpha: [0.0,  0.2, -0.5], beta: [[0,0,0],[0.2,0.2,0.5],[0.4,0.3,0.8]]}

fire:
  growth: fast                  # slow | medium | fast | ultrafast, or a number: alpha in kW/s^2
  peak_hrr: 3000                # kW per burning cell cluster before fuel runs out
  ignition_temperature: 300     # C at which a neighbouring cell ignites
  spread_scale: 1.0             # multiplies heat transfer between cells
  suppression_tau: 20           # s: e-folding time of HRR under suppression

episode:
  duration: 300                 # s of simulated time
  decision_interval: 1.0        # s between agent decisions
  physics_rate: 60              # Hz, fixed Bullet step

reward:                          # eq. 3.12 weights and magnitudes
  alpha: 1.0                     # R_succ weight
  beta: 0.5                      # R_work weight
  gamma: 0.8                     # R_loss weight
  r_s: 10                        # reward for handling an incident (−r_s when it fails)
  r_w: 2                         # reward for an operation done in time (−r_w when late)
