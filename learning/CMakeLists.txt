# wire_learning: LibTorch learners over the env (MADDPG family, baselines).
add_library(wire_learning STATIC
  torch_info.cpp
)
target_link_libraries(wire_learning
  PUBLIC wire_options wire_env
  PRIVATE ${TORCH_LIBRARIES} ${CMAKE_DL_LIBS})
target_include_directories(wire_learning SYSTEM PRIVATE ${TORCH_INCLUDE_DIRS})
