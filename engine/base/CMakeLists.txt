# wire_base: geometry, random numbers, ids, errors, output files. Depends on nothing of wire.
add_library(wire_base STATIC
  error.cpp
  geometry.cpp
  output_file.cpp
)
target_link_libraries(wire_base PUBLIC wire_options Threads::Threads)
