# wire_scenario: the scenario format, its parser and checks, meshes, footprints.
add_library(wire_scenario STATIC
  footprint.cpp
  mesh.cpp
  scenario.cpp
  scenario_check.cpp
  scenario_parse.cpp
  synthetic_layout.cpp
  yaml_guard.cpp
  yaml_reader.cpp
)
target_link_libraries(wire_scenario PUBLIC wire_base PRIVATE yaml-cpp assimp::assimp)
