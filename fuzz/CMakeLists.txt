# libFuzzer targets (clang only): tools/fuzz builds and runs them.
foreach(target scenario_fuzz mesh_fuzz log_fuzz)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE wire_options wire_env)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()

# Checkpoints: the container, metadata and replay readers (torch-free files of learning/).
add_executable(checkpoint_fuzz checkpoint_fuzz.cpp ${CMAKE_SOURCE_DIR}/learning/checkpoint.cpp ${CMAKE_SOURCE_DIR}/learning/replay.cpp)
target_link_libraries(checkpoint_fuzz PRIVATE wire_options wire_env nlohmann_json::nlohmann_json)
target_link_options(checkpoint_fuzz PRIVATE -fsanitize=fuzzer)
