# wire_engine: scenario layer, graphs, and (as they land) physics, operations,
# incidents, fire, metrics and the multi-agent environment.
add_library(wire_engine STATIC
  cargo.cpp
  env.cpp
  error.cpp
  fire.cpp
  footprint.cpp
  geometry.cpp
  graph_io.cpp
  hungarian.cpp
  incident_log.cpp
  incidents.cpp
  layout.cpp
  mesh.cpp
  metrics.cpp
  motion.cpp
  op_graph.cpp
  op_graph_build.cpp
  operations.cpp
  output_file.cpp
  physics_world.cpp
  policy.cpp
  raster.cpp
  responders.cpp
  scenario.cpp
  scenario_check.cpp
  scenario_parse.cpp
  sim_context.cpp
  simulation.cpp
  skeleton.cpp
  synthetic_layout.cpp
  vec_env.cpp
  yaml_guard.cpp
  yaml_reader.cpp
)
target_link_libraries(wire_engine
  PUBLIC wire_options Threads::Threads
  PRIVATE yaml-cpp assimp::assimp nlohmann_json::nlohmann_json PkgConfig::BULLET)
