# wire_render: pictures of engine state. PNG maps; OSMesa frames, stills and
# H.264 episode videos. Reads the engine; the engine never includes render.
add_library(wire_render STATIC
  camera.cpp
  episode_render.cpp
  hud_font.cpp
  image.cpp
  map_image.cpp
  mesh_cache.cpp
  osmesa_context.cpp
  png_io.cpp
  scene.cpp
  triangle_batch.cpp
  video_writer.cpp
)
target_link_libraries(wire_render
  PUBLIC wire_options wire_policy
  PRIVATE PNG::PNG PkgConfig::OSMESA PkgConfig::STB PkgConfig::FFMPEG Threads::Threads)
