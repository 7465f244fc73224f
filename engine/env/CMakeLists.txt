# wire_env: the multi-agent environment (Env, VecEnv) and incident logs: what learners see.
add_library(wire_env STATIC
  env.cpp
  env_buffers.cpp
  incident_log.cpp
  vec_env.cpp
)
target_link_libraries(wire_env PUBLIC wire_policy PRIVATE nlohmann_json::nlohmann_json)
