# formica_physics: URDF loading and validation, the Bullet world, differential
# drive, tag bodies, carrying, the sensors (sensors/), the executive and the metrics (docs/model.md §6).
add_library(formica_physics
  robot_model.cc physics_spec.cc physics_spec_rules.cc robot_builder.cc render_scene.cc register.cc
  physics_engine.cc physics_world.cc metrics.cc executive.cc executive_keys.cc physics_sim.cc
  sensors/localiser.cc sensors/perfect_localiser.cc sensors/odometry_localiser.cc sensors/wheel_encoders.cc
  sensors/compass.cc sensors/range_sensor.cc sensors/footprint.cc sensors/footprint_detector.cc
  sensors/camera_detector.cc sensors/tag_sensing.cc sensors/nest_fix.cc motors.cc)
target_link_libraries(formica_physics
  PUBLIC formica_core formica_bullet formica_render
  PRIVATE PkgConfig::URDFDOM PkgConfig::TINYXML2)
# Where package:// URIs of a URDF are looked for after its own parent folder.
