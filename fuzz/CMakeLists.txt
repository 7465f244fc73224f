# libFuzzer targets (clang only): tools/fuzz builds and runs them.
foreach(target scenario_fuzz mesh_fuzz log_fuzz)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE wire_options wire_env)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
