# wire_render: pictures of engine state (PNG maps now; OSMesa frames and video next).
add_library(wire_render STATIC
  image.cpp
  map_image.cpp
  png_io.cpp
)
target_link_libraries(wire_render
  PUBLIC wire_options wire_engine
  PRIVATE PNG::PNG)
