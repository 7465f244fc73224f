# Google Benchmark targets: each figure beside the bare library doing the same work.
find_package(benchmark REQUIRED)

add_executable(scenario_bench scenario_bench.cpp)
target_link_libraries(scenario_bench PRIVATE wire_options wire_layout benchmark::benchmark yaml-cpp)

add_executable(engine_bench engine_bench.cpp)
target_link_libraries(engine_bench PRIVATE wire_options wire_env benchmark::benchmark PkgConfig::BULLET)

add_executable(env_bench env_bench.cpp)
target_link_libraries(env_bench PRIVATE wire_options wire_env benchmark::benchmark PkgConfig::BULLET)

add_executable(render_bench render_bench.cpp)
target_link_libraries(render_bench PRIVATE wire_options wire_render benchmark::benchmark PkgConfig::OSMESA)
target_include_directories(render_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(render_bench PRIVATE WIRE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(learning_bench learning_bench.cpp)
target_link_libraries(learning_bench PRIVATE wire_options wire_learning benchmark::benchmark)
target_compile_definitions(learning_bench PRIVATE WIRE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

if(TARGET wire_python)
  add_executable(python_bench python_bench.cpp)
  target_link_libraries(python_bench PRIVATE wire_options wire_env benchmark::benchmark)
  target_compile_definitions(python_bench PRIVATE WIRE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    WIRE_PYTHON_DIR="${WIRE_PYTHON_DIR}" WIRE_BINARY="$<TARGET_FILE:wire>")
  add_dependencies(python_bench wire_python wire)
endif()
