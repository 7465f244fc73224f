# The AWS RoboMaker small warehouse (aws-robotics/aws-robomaker-small-warehouse-world,
# no_roof_small_warehouse.world) rebuilt from its own COLLADA meshes: the shelves,
# buckets, clutter and pallet jack the world file places, at its poses shifted by
# (+7.5, +10.5) m onto a 15 x 21 m floor. Its aisles are 0.92 m wide, so the
# fleet here is small AGVs (0.5 x 0.4 m) on a 0.1 m raster.
version: 1
name: aws-small-warehouse
description: "AWS RoboMaker small warehouse, from its third-party meshes"
seed: 7
floor: {size: [15, 21], raster: 0.1}
shelves:
  - {id: shelfe-0, pos: [12.232, 11.079], levels: 4, goods_per_level: 6, mesh: assets/third_party/aws-small-warehouse/ShelfE_01_collision.dae}
  - {id: shelfe-1, pos: [12.232, 5.673], levels: 4, goods_per_level: 6, mesh: assets/third_party/aws-small-warehouse/ShelfE_01_collision.dae}
  - {id: shelfe-2, pos: [12.232, 1.835], levels: 4, goods_per_level: 6, mesh: assets/third_party/aws-small-warehouse/ShelfE_01_collision.dae}
  - {id: shelfd-3, pos: [12.232, 9.257], levels: 4, goods_per_level: 6, mesh: assets/third_party/aws-small-warehouse/ShelfD_01_collision.dae}
  - {id: shelfd-4, pos: [12.232, 7.461], levels: 4, goods_per_level: 6, mesh: assets/third_party/aws-small-warehouse/ShelfD_01_collision.dae}
  - {id: shelfd-5, pos: [12.232, 3.749], levels: 4, goods_per_level: 6, mesh: assets/third_party/aws-small-warehouse/ShelfD_01_collision.dae}
obstacles:
  - {id: bucket-0, pos: [7.933, 20.132], yaw: -89.56, mesh: assets/third_party/aws-small-warehouse/Bucket_01_collision.dae}
  - {id: bucket-1, pos: [5.668, 4.125], yaw: -89.56, mesh: assets/third_party/aws-small-warehouse/Bucket_01_collision.dae}
  - {id: bucket-2, pos: [7.933, 19.090], yaw: -89.56, mesh: assets/third_party/aws-small-warehouse/Bucket_01_collision.dae}
  - {id: clutteringa-3, pos: [13.208, 19.117], yaw: 0.00, mesh: assets/third_party/aws-small-warehouse/ClutteringA_01_collision.dae}
  - {id: clutteringa-4, pos: [10.909, 19.117], yaw: 0.00, mesh: assets/third_party/aws-small-warehouse/ClutteringA_01_collision.dae}
  - {id: clutteringa-5, pos: [6.009, 15.722], yaw: -90.71, mesh: assets/third_party/aws-small-warehouse/ClutteringA_01_collision.dae}
  - {id: palletjackb-6, pos: [7.224, 1.018], yaw: 0.00, mesh: assets/third_party/aws-small-warehouse/PalletJackB_01_collision.dae}
stations:
  - {id: in-1, kind: inbound, pos: [1.0, 20.0]}
  - {id: out-1, kind: outbound, pos: [14.0, 1.0]}
  - {id: depot, kind: depot, pos: [1.0, 1.0]}
  - {id: drop, kind: drop_zone, pos: [1.0, 12.0]}
fleet: {count: 4, size: [0.5, 0.4, 0.3], max_speed: 1.0}
responders: {count: 2, size: [0.5, 0.5, 0.5], max_speed: 1.2, safe_distance: 0.6}
operations: {count: 12}
incidents: {count: 4}
