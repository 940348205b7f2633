# The paper physics world with the camera detector: each robot's rendered down-camera
# image (160 x 120 at 10 Hz) goes through the tag36h11 detector, and only a decoded tag
# counts as found (its measured position is where the robot drives to pick it up).
# Everything else is worlds/paper-physics.yaml:
#
# The physics world with the grid's kinematics: a robot covers the same distance
# per simulated second as in worlds/paper-grid.yaml (one cell, 10 m / 90, per
# 1800/6750 s on trips: 0.417 m/s; one cell per 4 ticks when searching: 0.104 m/s).
# Same arena, nest cell, team, layout and length as the grid world, so the two
# share layouts (cell -> metres). Keys and units: `formica plugins`, worlds/README.md.
name: paper-physics-camera
engine: physics
arena:
  cells: 90
  size_m: 10.0
nest:
  cell: [45, 45]
robots:
  count: 6
  controller: formica.cpfa
layout:
  type: power_law
evaluation:
  duration_s: 1800
errors:                          # injected errors (docs/model.md §3), on top of the emergent ones
  positional_sigma_cells: 0
  detection_miss_rate: 0
physics:
  profile: fast                  # surface wheels on the plane at 30 Hz, 4-5x the reference's speed; its paired
                                 # fidelity: docs/physics-world.md "Speed" (--set physics.profile=reference: the reference)
  nest_radius_m: 0.25
  floor_friction: 1.0
  tag: {size_m: 0.05, thickness_m: 0.005, mass_kg: 0.01}
robot:
  model: ../models/iant/iant.urdf
  travel_speed_m_s: 0.4166666666666667   # one cell per tick
  search_speed_m_s: 0.10416666666666667  # one cell per 4 ticks
  turn_speed_rad_s: 2.0
  gripper_reach_m: 0.05
  control_rate_hz: 10
sensing:
  detector: camera               # rendered image -> AprilTag detector; only decoded tags are found
  localisation: odometry         # wheel encoders + compass, fixed at the nest
  # 0.20 m up: the tag's 4 cm black square is 27 px across, enough at decimate 2
  # (bench/camera_bench: 1 of 98 tags seen whole missed, at search and at travel speed).
  camera: {width: 160, height: 120, hfov_deg: 62, rate_hz: 10, decimate: 2, noise_sigma: 0, gating: true}
  footprint: {miss_rate: 0}
  encoder: {ticks_per_rev: 1024, slip_sigma: 0.02}
  compass: {sigma_deg: 2.0, bias_sigma_deg: 1.0}
  range: {max_m: 0.4, sigma_m: 0.01, fov_deg: 60, avoid_distance_m: 0.25}
