# wire_learning: LibTorch learners over the env (MADDPG family, baselines),
# and the MPE tasks that prove them. LibTorch is included only by maddpg.cpp,
# torch_ops.cpp and torch_info.cpp (each such file compiles in ~20 s).
add_library(wire_learning STATIC
  checkpoint.cpp
  constraint_data.cpp
  constraint_model.cpp
  evaluate.cpp
  maddpg.cpp
  mpe_spread.cpp
  qp.cpp
  replay.cpp
  safety_layer.cpp
  shaping.cpp
  torch_info.cpp
  torch_ops.cpp
  train_config.cpp
  trainer.cpp
  warehouse_env.cpp
)
target_link_libraries(wire_learning
  PUBLIC wire_options wire_env
  PRIVATE ${TORCH_LIBRARIES} ${CMAKE_DL_LIBS} yaml-cpp nlohmann_json::nlohmann_json Eigen3::Eigen)
target_include_directories(wire_learning SYSTEM PRIVATE ${TORCH_INCLUDE_DIRS})
# The constraint model's recurrences at inference call BLAS's sgemm (CBLAS)
# directly: the generic libblas.so.3, which LibTorch loads too (Debian's
# alternatives make it OpenBLAS: tools/setup.sh).
set(BLA_VENDOR Generic)
find_package(BLAS REQUIRED)
target_link_libraries(wire_learning PRIVATE BLAS::BLAS)
