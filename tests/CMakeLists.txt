find_package(GTest REQUIRED)

include(GoogleTest)

# One test executable per source folder; tests/<folder>/<file>_test.cpp tests
# <folder>/<file>.cpp.
function(wire_test_suite name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE wire_options wire_test_support GTest::gtest GTest::gtest_main ${ARG_LIBS})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 600)
endfunction()

add_library(wire_test_support STATIC support/test_files.cpp)
target_link_libraries(wire_test_support PUBLIC wire_options wire_engine GTest::gtest)
target_include_directories(wire_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(wire_test_support PUBLIC WIRE_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}")

wire_test_suite(engine_tests
  SOURCES
    engine/env_test.cpp
    engine/fire_test.cpp
    engine/geometry_test.cpp
    engine/graph_io_test.cpp
    engine/hungarian_test.cpp
    engine/incident_log_test.cpp
    engine/incidents_test.cpp
    engine/layout_test.cpp
    engine/mesh_test.cpp
    engine/op_graph_test.cpp
    engine/output_file_test.cpp
    engine/physics_world_test.cpp
    engine/raster_test.cpp
    engine/rng_test.cpp
    engine/scenario_check_test.cpp
    engine/scenario_files_test.cpp
    engine/scenario_parse_test.cpp
    engine/simulation_test.cpp
    engine/skeleton_test.cpp
    engine/vec_env_test.cpp
    engine/yaml_guard_test.cpp
  LIBS wire_engine nlohmann_json::nlohmann_json)

wire_test_suite(render_tests
  SOURCES
    render/camera_test.cpp
    render/episode_render_test.cpp
    render/frame_check.cpp
    render/map_image_test.cpp
    render/mesh_cache_test.cpp
    render/png_io_test.cpp
    render/scene_test.cpp
    render/triangle_batch_test.cpp
    render/video_writer_test.cpp
  LIBS wire_render)

wire_test_suite(learning_tests
  SOURCES learning/torch_info_test.cpp
  LIBS wire_learning)

wire_test_suite(tools_tests
  SOURCES tools/cli_test.cpp
  LIBS wire_engine nlohmann_json::nlohmann_json)
target_compile_definitions(tools_tests PRIVATE WIRE_BINARY="$<TARGET_FILE:wire>")
add_dependencies(tools_tests wire)
