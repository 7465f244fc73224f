# wire_policy: the heuristic responder policies (idle, greedy, assign) and the Hungarian method.
add_library(wire_policy STATIC
  hungarian.cpp
  policy.cpp
)
target_link_libraries(wire_policy PUBLIC wire_sim)
