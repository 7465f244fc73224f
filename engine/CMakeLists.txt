# wire_engine: scenario layer, graphs, and (as they land) physics, operations,
# incidents, fire, metrics and the multi-agent environment.
add_library(wire_engine STATIC
  error.cpp
  footprint.cpp
  geometry.cpp
  graph_io.cpp
  layout.cpp
  mesh.cpp
  op_graph.cpp
  op_graph_build.cpp
  output_file.cpp
  raster.cpp
  scenario.cpp
  scenario_check.cpp
  scenario_parse.cpp
  skeleton.cpp
  synthetic_layout.cpp
  yaml_guard.cpp
  yaml_reader.cpp
)
target_link_libraries(wire_engine
  PUBLIC wire_options
  PRIVATE yaml-cpp assimp::assimp nlohmann_json::nlohmann_json)
