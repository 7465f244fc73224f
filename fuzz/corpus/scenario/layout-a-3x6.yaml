# Layout A — parallel aisles. Four double rows of back-to-back shelves run the
# length of the hall; AGVs enter each aisle from either end. Inbound docks on the
# west wall, outbound on the east, the responders' depot in the south-west corner.
# Configuration (3, 6): 3 responders, 6 incidents (the paper's headline setting).
version: 1
name: layout-a-3x6
description: "Layout A (parallel aisles), 3 responders, 6 incidents"
seed: 42

floor:
  size: [40, 24]
  raster: 0.25

racks:
  - id: A          # south row of each double row
    origin: [5.6, 4.0]
    rows: 4
    cols: 22
    spacing: [1.3, 4.4]
    shelf: &shelf
      size: [1.2, 1.0, 2.4]
      levels: 3
      goods_per_level: 4
      good_mass: 8
      good_value: 100
      mesh: assets/shelf.obj
  - id: B          # north row, back to back with A
    origin: [5.6, 5.0]
    rows: 4
    cols: 22
    spacing: [1.3, 4.4]
    shelf: *shelf

stations:
  - {id: in-1,  kind: inbound,   pos: [1.5, 20.5]}
  - {id: in-2,  kind: inbound,   pos: [1.5, 14.0]}
  - {id: out-1, kind: outbound,  pos: [38.5, 3.5]}
  - {id: out-2, kind: outbound,  pos: [38.5, 10.0]}
  - {id: depot, kind: depot,     pos: [1.5, 1.5]}
  - {id: chg-1, kind: charger,   pos: [1.5, 8.0]}
  - {id: drop,  kind: drop_zone, pos: [38.5, 21.5]}

fleet:
  count: 10
  size: [0.9, 0.7, 0.35]
  max_speed: 1.5
  mesh: assets/agv.obj

responders:
  count: 3
  size: [0.8, 0.8, 0.6]
  max_speed: 2.0
  safe_distance: 1.0
  carry_capacity: 2
  extinguishant: 60
  mesh: assets/responder.obj

operations:
  count: 40
  inbound_share: 0.5
  goods: [1, 4]
  release: [0, 240]
  deadline_slack: [1.5, 3.0]

incidents:
  count: 6
  types: {device_failure: 1, shelf_anomaly: 1, fire: 1}
  onset: [10, 180]
  response_time: 20

fire:
  growth: fast
  peak_hrr: 3000
  ignition_temperature: 300
  spread_scale: 1.0
  suppression_tau: 20

episode:
  duration: 300
  decision_interval: 1.0
  physics_rate: 60

reward:
  alpha: 1.0
  beta: 0.5
  gamma: 0.8
  r_s: 10
  r_w: 2
