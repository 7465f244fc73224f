# wire_layout: occupancy raster, skeleton, the graphs G and G', graph files.
add_library(wire_layout STATIC
  graph_io.cpp
  lanes.cpp
  layout.cpp
  op_graph.cpp
  op_graph_build.cpp
  raster.cpp
  skeleton.cpp
  sweep.cpp
)
target_link_libraries(wire_layout PUBLIC wire_scenario PRIVATE nlohmann_json::nlohmann_json)
