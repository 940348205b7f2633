# formica_physics: URDF loading and validation, the Bullet world, differential
# drive, tag bodies, carrying, odometry and compass (docs/model.md §6).
add_library(formica_physics robot_model.cc physics_spec.cc robot_builder.cc physics_sim.cc render_scene.cc register.cc)
target_link_libraries(formica_physics
  PUBLIC formica_core formica_bullet formica_render
  PRIVATE PkgConfig::URDFDOM PkgConfig::TINYXML2)
