# Layout B — aisles with a central cross-aisle. Double rows of shelves run
# north-south (racks turned by yaw 90), cut in two by an east-west cross-aisle
# through the middle, so AGVs can change aisle half-way. Inbound on the west
# wall, outbound on the east, depot in the south-west corner.
# Configuration (3, 6): 3 responders, 6 incidents.
version: 1
name: layout-b-3x6
description: "Layout B (aisles with a central cross-aisle), 3 responders, 6 incidents"
seed: 42

floor:
  size: [48, 32]
  raster: 0.25

racks:                 # yaw 90: columns run north (+y), rows step west (-x)
  - id: SA
    origin: [42.0, 4.0]
    rows: 7
    cols: 9
    spacing: [1.3, 5.4]
    yaw: 90
    shelf: &shelf
      size: [1.2, 1.0, 2.4]
      levels: 3
      goods_per_level: 4
      good_mass: 8
      good_value: 100
      mesh: ../assets/shelf.obj
  - id: SB             # back to back with SA
    origin: [41.0, 4.0]
    rows: 7
    cols: 9
    spacing: [1.3, 5.4]
    yaw: 90
    shelf: *shelf
  - id: NA             # north of the cross-aisle
    origin: [42.0, 19.2]
    rows: 7
    cols: 9
    spacing: [1.3, 5.4]
    yaw: 90
    shelf: *shelf
  - id: NB
    origin: [41.0, 19.2]
    rows: 7
    cols: 9
    spacing: [1.3, 5.4]
    yaw: 90
    shelf: *shelf

stations:
  - {id: in-1,  kind: inbound,   pos: [2.0, 28.0]}
  - {id: in-2,  kind: inbound,   pos: [2.0, 20.0]}
  - {id: out-1, kind: outbound,  pos: [46.0, 4.0]}
  - {id: out-2, kind: outbound,  pos: [46.0, 12.0]}
  - {id: depot, kind: depot,     pos: [2.0, 2.0]}
  - {id: chg-1, kind: charger,   pos: [2.0, 10.0]}
  - {id: drop,  kind: drop_zone, pos: [46.0, 28.0]}

fleet:
  count: 10
  size: [0.9, 0.7, 0.35]
  max_speed: 1.5
  mesh: ../assets/agv.obj

responders:
  count: 3
  size: [0.8, 0.8, 0.6]
  max_speed: 2.0
  safe_distance: 1.0
  carry_capacity: 2
  extinguishant: 60
  mesh: ../assets/responder.obj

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
  severity:                     # eq. 3.1: the format's defaults, but a device failing at cruising
                                # speed has impact (docs/model.md, "Severity")
    device_failure: {alpha: [0.0, -0.25, -1.2]}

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
