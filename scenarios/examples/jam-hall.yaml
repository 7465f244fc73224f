# A generated hall where the AGVs' traffic jammed: 60 x 40 m, two blocks of 12 x 6
# double rows (the benchmarks' generator, engine/scenario/synthetic_layout.cpp), 20 AGVs,
# 133 operations released over 480 s of a 600 s episode, no incidents. As ghosts
# (`wire simulate --ghost-agvs`) the AGVs finish 133 of 133. Before the traffic planner's
# rescue they finished 40-80 and stood 3-9 minutes at a time (`agv_longest_stand`) in its
# one-lane pieces and round its stations; now 63-82, standing at most 65-91 s, waiting
# for its stations' one-lane spurs (docs/model.md, "Traffic").
version: 1
name: jam-hall
floor: {size: [60, 40], raster: 0.25}
racks:
  - {id: B0S, origin: [17.000, 8.500], rows: 6, cols: 12, spacing: [1.0, 4.4], shelf: {size: [1.0, 1.0, 2.0], levels: 2, goods_per_level: 0}}
  - {id: B0N, origin: [17.000, 9.500], rows: 6, cols: 12, spacing: [1.0, 4.4], shelf: {size: [1.0, 1.0, 2.0], levels: 2, goods_per_level: 0}}
  - {id: B1S, origin: [32.000, 8.500], rows: 6, cols: 12, spacing: [1.0, 4.4], shelf: {size: [1.0, 1.0, 2.0], levels: 2, goods_per_level: 0}}
  - {id: B1N, origin: [32.000, 9.500], rows: 6, cols: 12, spacing: [1.0, 4.4], shelf: {size: [1.0, 1.0, 2.0], levels: 2, goods_per_level: 0}}
stations:
  - {id: in-1, kind: inbound, pos: [1.5, 30.00]}
  - {id: in-2, kind: inbound, pos: [1.5, 10.00]}
  - {id: out-1, kind: outbound, pos: [58.50, 30.00]}
  - {id: out-2, kind: outbound, pos: [58.50, 10.00]}
  - {id: depot, kind: depot, pos: [1.5, 1.5]}
  - {id: drop, kind: drop_zone, pos: [58.50, 38.50]}
fleet: {count: 20}
responders: {count: 1}
incidents: {count: 0}
operations: {count: 133, release: [0, 480]}
episode: {duration: 600}
