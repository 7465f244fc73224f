# The engine in layers, one library each, linked only downward (docs/architecture.md):
#   base <- scenario <- layout <- physics <- sim <- policy <- env
# A layer sees the ones below it and nothing above; Bullet, assimp, yaml-cpp and
# nlohmann-json are private to the layer that uses them.
set(WIRE_ENGINE_LAYERS base scenario layout physics sim policy env)
foreach(layer IN LISTS WIRE_ENGINE_LAYERS)
  add_subdirectory(${layer})
endforeach()

# Linking alone would let a lower layer include a higher one's header (inline
# code links fine), so configure refuses any include that points upward.
function(wire_check_layering)
  set(below "")
  foreach(layer IN LISTS WIRE_ENGINE_LAYERS)
    list(APPEND below ${layer})
    file(GLOB sources ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/*.hpp)
    foreach(src IN LISTS sources)
      file(STRINGS ${src} includes REGEX "^#include \"engine/")
      foreach(line IN LISTS includes)
        string(REGEX REPLACE "^#include \"engine/([a-z_]+)/.*" "\\1" target_layer "${line}")
        if(NOT target_layer IN_LIST below)
          message(FATAL_ERROR "${src}: ${line}: the ${layer} layer may include only ${below}")
        endif()
      endforeach()
    endforeach()
  endforeach()
endfunction()
wire_check_layering()
