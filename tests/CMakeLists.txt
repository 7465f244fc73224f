find_package(GTest REQUIRED)

include(GoogleTest)

# One test executable per source folder (each engine layer is a folder);
# tests/<folder>/<file>_test.cpp tests <folder>/<file>.cpp.
function(wire_test_suite name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE wire_options wire_test_support GTest::gtest GTest::gtest_main ${ARG_LIBS})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 600)
endfunction()

add_library(wire_test_support STATIC support/test_files.cpp)
target_link_libraries(wire_test_support PUBLIC wire_options wire_layout GTest::gtest)
target_include_directories(wire_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(wire_test_support PUBLIC WIRE_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}")

wire_test_suite(engine_base_tests
  SOURCES
    engine/base/error_test.cpp
    engine/base/geometry_test.cpp
    engine/base/ids_test.cpp
    engine/base/output_file_test.cpp
    engine/base/rng_test.cpp
  LIBS wire_base)

wire_test_suite(engine_scenario_tests
  SOURCES
    engine/scenario/mesh_test.cpp
    engine/scenario/scenario_check_test.cpp
    engine/scenario/scenario_parse_test.cpp
    engine/scenario/yaml_guard_test.cpp
  LIBS wire_scenario)

wire_test_suite(engine_layout_tests
  SOURCES
    engine/layout/graph_io_test.cpp
    engine/layout/lanes_test.cpp
    engine/layout/layout_test.cpp
    engine/layout/op_graph_test.cpp
    engine/layout/raster_test.cpp
    engine/layout/scenario_files_test.cpp
    engine/layout/skeleton_test.cpp
    engine/layout/sweep_test.cpp
  LIBS wire_layout nlohmann_json::nlohmann_json)

wire_test_suite(engine_physics_tests
  SOURCES
    engine/physics/physics_world_test.cpp
  LIBS wire_physics)

wire_test_suite(engine_sim_tests
  SOURCES
    engine/sim/avoidance_test.cpp
    engine/sim/fire_test.cpp
    engine/sim/incidents_test.cpp
    engine/sim/lane_index_test.cpp
    engine/sim/metrics_test.cpp
    engine/sim/reservation_table_test.cpp
    engine/sim/responders_test.cpp
    engine/sim/simulation_test.cpp
    engine/sim/traffic_test.cpp
  LIBS wire_policy)

wire_test_suite(engine_policy_tests
  SOURCES
    engine/policy/hungarian_test.cpp
  LIBS wire_policy)

wire_test_suite(engine_env_tests
  SOURCES
    engine/env/env_test.cpp
    engine/env/incident_log_test.cpp
    engine/env/vec_env_test.cpp
  LIBS wire_env nlohmann_json::nlohmann_json)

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
  SOURCES
    learning/checkpoint_test.cpp
    learning/constraint_model_test.cpp
    learning/maddpg_test.cpp
    learning/mpe_spread_test.cpp
    learning/qp_test.cpp
    learning/replay_test.cpp
    learning/safety_layer_test.cpp
    learning/shaping_test.cpp
    learning/torch_info_test.cpp
    learning/train_config_test.cpp
    learning/trainer_test.cpp
  LIBS wire_learning)
target_include_directories(learning_tests SYSTEM PRIVATE ${TORCH_INCLUDE_DIRS})
# NLopt's SLSQP: the independent solver the QP solver is checked against.
find_package(NLopt REQUIRED)
target_link_libraries(learning_tests PRIVATE ${TORCH_LIBRARIES} Eigen3::Eigen NLopt::nlopt)

wire_test_suite(tools_tests
  SOURCES tools/cli_test.cpp
  LIBS wire_env nlohmann_json::nlohmann_json)
target_compile_definitions(tools_tests PRIVATE WIRE_BINARY="$<TARGET_FILE:wire>")
add_dependencies(tools_tests wire)

# The Python API (python/): pytest from Debian's python3-pytest, one CTest
# test per file, on the module in build/python.
if(TARGET wire_python)
  foreach(suite errors example parallel_env spaces vec_env)
    add_test(NAME python.${suite}
      COMMAND ${WIRE_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python/${suite}_test.py
      WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/python)
    set_tests_properties(python.${suite} PROPERTIES TIMEOUT 600
      ENVIRONMENT "PYTHONPATH=${WIRE_PYTHON_DIR};WIRE_BIN=$<TARGET_FILE:wire>;PYTHONDONTWRITEBYTECODE=1")
  endforeach()
endif()
