# wire_python: the `wire` Python package in build/python/wire: the compiled
# `_wire` extension (pybind11, env layer and render only) and the pure-Python
# API over it (spaces, ParallelEnv, VecEnv). Import with PYTHONPATH=build/python.
# Debian's interpreter, for which setup.sh installs python3-dev, -numpy and -pytest.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)

set(WIRE_PYTHON_DIR ${CMAKE_BINARY_DIR}/python CACHE INTERNAL "Where the wire Python package is built")
set(WIRE_PYTHON ${Python3_EXECUTABLE} CACHE INTERNAL "The interpreter the module is built for")

pybind11_add_module(wire_python MODULE NO_EXTRAS
  env_binding.cpp
  errors.cpp
  frames.cpp
  module.cpp
  vec_env_binding.cpp
)
target_link_libraries(wire_python PRIVATE wire_options wire_env wire_render)
set_target_properties(wire_python PROPERTIES
  OUTPUT_NAME _wire
  LIBRARY_OUTPUT_DIRECTORY ${WIRE_PYTHON_DIR}/wire)

# The pure-Python part, copied beside the extension at build time.
set(py_sources __init__.py errors.py parallel_env.py spaces.py vec_env.py)
set(py_outputs)
foreach(f IN LISTS py_sources)
  add_custom_command(OUTPUT ${WIRE_PYTHON_DIR}/wire/${f}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/wire/${f} ${WIRE_PYTHON_DIR}/wire/${f}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/wire/${f})
  list(APPEND py_outputs ${WIRE_PYTHON_DIR}/wire/${f})
endforeach()
add_custom_target(wire_python_sources ALL DEPENDS ${py_outputs})
add_dependencies(wire_python wire_python_sources)
