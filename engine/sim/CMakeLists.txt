# wire_sim: one episode: operations, incidents, fire, responders, metrics over the episode state.
add_library(wire_sim STATIC
  avoidance.cpp
  cargo.cpp
  fire.cpp
  incidents.cpp
  lane_index.cpp
  metrics.cpp
  model.cpp
  motion.cpp
  operations.cpp
  responders.cpp
  sim_context.cpp
  simulation.cpp
  trace.cpp
  reservation_table.cpp
  traffic.cpp
)
target_link_libraries(wire_sim PUBLIC wire_layout wire_physics)
