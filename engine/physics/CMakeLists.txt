# wire_physics: the Bullet world behind body ids. The only target that links Bullet.
add_library(wire_physics STATIC
  physics_world.cpp
)
target_link_libraries(wire_physics PUBLIC wire_scenario PRIVATE PkgConfig::BULLET)
