# The `wire` command line: one subcommand per user job.
add_executable(wire
  bench_figures.cpp
  cli_bench.cpp
  cli_constraints.cpp
  cli_eval.cpp
  cli_graph.cpp
  cli_logs.cpp
  cli_render.cpp
  cli_simulate.cpp
  cli_train.cpp
  cli_validate.cpp
  guarded.cpp
  main.cpp
  progress.cpp
  seed_option.cpp
  train_target.cpp
  trained_policy.cpp
  version.cpp
  warnings.cpp
)
target_link_libraries(wire PRIVATE wire_options wire_env wire_learning wire_render CLI11::CLI11 nlohmann_json::nlohmann_json Threads::Threads)
# build/wire, so the README's commands stay short.
set_target_properties(wire PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
# The learning-curve plotter beside the binary (wire train runs it).
configure_file(plot_curve.py ${CMAKE_BINARY_DIR}/plot_curve.py COPYONLY)
