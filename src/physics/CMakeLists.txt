# formica_physics: URDF loading and validation, the Bullet world, differential
# drive, tag bodies, carrying, odometry and compass (SPEC §6).
add_library(formica_physics robot_model.cc physics_spec.cc robot_builder.cc physics_sim.cc render_scene.cc register.cc)
target_link_libraries(formica_physics
  PUBLIC formica_core formica_bullet formica_render
  PRIVATE PkgConfig::URDFDOM PkgConfig::TINYXML2)
# Where package:// URIs of a URDF are looked for after its own parent folder.
target_compile_definitions(formica_physics PRIVATE FORMICA_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
