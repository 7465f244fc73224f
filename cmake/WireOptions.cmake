# Compiler settings shared by every wire target.

find_program(WIRE_CCACHE ccache)
if(WIRE_CCACHE)
  set(CMAKE_C_COMPILER_LAUNCHER "${WIRE_CCACHE}")
  set(CMAKE_CXX_COMPILER_LAUNCHER "${WIRE_CCACHE}")
endif()

add_library(wire_options INTERFACE)
# -ffp-contract=off: no fused multiply-add, so results do not depend on how the
# compiler schedules arithmetic (determinism across builds and thread counts).
target_compile_options(wire_options INTERFACE -Wall -Wextra -ffp-contract=off)
# GCC 12 warns -Wrestrict on std::string concatenation at -O2 and above, a
# false positive (GCC bug 105329, fixed in GCC 13).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(wire_options INTERFACE -Wno-restrict)
endif()
target_compile_definitions(wire_options INTERFACE
  WIRE_VERSION="${PROJECT_VERSION}"
  WIRE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(wire_options INTERFACE ${PROJECT_SOURCE_DIR})

if(WIRE_BUILD_FUZZ)
  target_compile_options(wire_options INTERFACE -fsanitize=fuzzer-no-link,${WIRE_FUZZ_SANITIZE} -fno-omit-frame-pointer)
  target_link_options(wire_options INTERFACE -fsanitize=${WIRE_FUZZ_SANITIZE})
endif()
if(WIRE_SANITIZE)
  target_compile_options(wire_options INTERFACE -fsanitize=${WIRE_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  target_link_options(wire_options INTERFACE -fsanitize=${WIRE_SANITIZE})
endif()
