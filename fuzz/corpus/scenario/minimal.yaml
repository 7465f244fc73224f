version: 1
name: test
floor:
  size: [20, 12]
racks:
  - id: R
    origin: [5, 4]
    rows: 2
    cols: 5
    spacing: [1.3, 3.5]
    shelf: {size: [1.2, 1.0, 2.4]}
obstacles:
  - {id: p, pos: [15, 8], size: [0.6, 0.6, 3], yaw: 30}
stations:
  - {id: in-1, kind: inbound, pos: [1.5, 10.5]}
  - {id: out-1, kind: outbound, pos: [18.5, 1.5], size: [1, 1]}
  - {id: depot, kind: depot, pos: [1.5, 1.5]}
incidents: {types: {fire: 1}, severity: {fire: {alpha: [0, 1, 2]}}}
fire: {growth: 0.02}
episode: {duration: 100}
