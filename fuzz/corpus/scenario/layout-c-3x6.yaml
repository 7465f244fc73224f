# Layout C — mixed zones with obstacles. West: double rows running east-west.
# East: double rows running north-south. Between them a wide corridor with
# pillars; north: bulk storage (large single racks, some turned 45 degrees),
# a machine and clutter (a third-party COLLADA mesh) as obstacles.
# Configuration (3, 6): 3 responders, 6 incidents.
version: 1
name: layout-c-3x6
description: "Layout C (mixed zones with obstacles), 3 responders, 6 incidents"
seed: 42

floor:
  size: [50, 36]
  raster: 0.25

racks:
  - id: WA             # west zone, rows east-west
    origin: [5.0, 4.0]
    rows: 3
    cols: 14
    spacing: [1.3, 5.4]
    shelf: &shelf
      size: [1.2, 1.0, 2.4]
      levels: 3
      goods_per_level: 4
      good_mass: 8
      good_value: 100
      mesh: assets/shelf.obj
  - id: WB
    origin: [5.0, 5.0]
    rows: 3
    cols: 14
    spacing: [1.3, 5.4]
    shelf: *shelf
  - id: EA             # east zone, rows north-south
    origin: [44.0, 4.0]
    rows: 4
    cols: 10
    spacing: [1.3, 4.4]
    yaw: 90
    shelf: *shelf
  - id: EB
    origin: [43.0, 4.0]
    rows: 4
    cols: 10
    spacing: [1.3, 4.4]
    yaw: 90
    shelf: *shelf

shelves:               # bulk storage in the north zone
  - {id: bulk-1, pos: [6.0, 24.5], size: [2.4, 1.2, 3.0], levels: 4, goods_per_level: 6, good_mass: 20, good_value: 250}
  - {id: bulk-2, pos: [6.0, 29.0], size: [2.4, 1.2, 3.0], levels: 4, goods_per_level: 6, good_mass: 20, good_value: 250}
  - {id: bulk-3, pos: [11.0, 24.5], size: [2.4, 1.2, 3.0], levels: 4, goods_per_level: 6, good_mass: 20, good_value: 250}
  - {id: bulk-4, pos: [11.0, 29.0], size: [2.4, 1.2, 3.0], levels: 4, goods_per_level: 6, good_mass: 20, good_value: 250}
  - {id: diag-1, pos: [18.0, 27.0], yaw: 45, size: [2.4, 1.2, 3.0], levels: 4, goods_per_level: 6, good_mass: 20, good_value: 250}
  - {id: diag-2, pos: [22.5, 27.0], yaw: 45, size: [2.4, 1.2, 3.0], levels: 4, goods_per_level: 6, good_mass: 20, good_value: 250}
  - {id: cold-1, pos: [34.0, 30.5], size: [1.2, 1.0, 2.4], mesh: assets/shelf.obj}
  - {id: cold-2, pos: [35.3, 30.5], size: [1.2, 1.0, 2.4], mesh: assets/shelf.obj}

obstacles:
  - {id: pillar-1, pos: [25.8, 6.0], size: [0.6, 0.6, 6.0]}
  - {id: pillar-2, pos: [25.8, 12.0], size: [0.6, 0.6, 6.0]}
  - {id: pillar-3, pos: [25.8, 18.0], size: [0.6, 0.6, 6.0]}
  - {id: pillar-4, pos: [15.0, 20.8], size: [0.6, 0.6, 6.0]}
  - {id: pillar-5, pos: [36.0, 20.8], size: [0.6, 0.6, 6.0]}
  - {id: machine-1, pos: [42.0, 27.0], size: [4.0, 3.0, 2.0]}
  - {id: clutter-1, pos: [28.5, 30.5], mesh: assets/third_party/aws-small-warehouse/ClutteringA_01_collision.dae}

stations:
  - {id: in-1,  kind: inbound,   pos: [2.0, 33.0]}
  - {id: in-2,  kind: inbound,   pos: [2.0, 20.0]}
  - {id: out-1, kind: outbound,  pos: [48.0, 2.0]}
  - {id: out-2, kind: outbound,  pos: [48.0, 10.0]}
  - {id: depot, kind: depot,     pos: [2.0, 2.0]}
  - {id: chg-1, kind: charger,   pos: [25.0, 34.0]}
  - {id: drop,  kind: drop_zone, pos: [48.0, 34.0]}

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
