# worlds/paper-physics.yaml (the physics world with the grid's kinematics) with the
# DDSA controller, loaded from this folder's build (see ddsa-grid.yaml and README.md):
#   formica evaluate --world examples/ddsa/ddsa-physics.yaml --params examples/ddsa/ddsa-params.yaml \
#       --replicates 2 --threads 2
# Paths (plugins:, robot.model) are relative to this file.
name: ddsa-physics
engine: physics
plugins: [build/libformica_ddsa.so]
arena:
  cells: 90
  size_m: 10.0
nest:
  cell: [45, 45]
robots:
  count: 6
  controller: ddsa
  settings:
    clockwise: false
    turn_in_place: false     # the executive turns in place before a step anyway
    return_when_done: true
    edge_clearance_m: 0.05   # m beyond the physics margin (robot radius + 0.05 m): odometry slack
layout:
  type: power_law
evaluation:
  duration_s: 1800
errors:                          # injected errors (docs/model.md §3), on top of the emergent ones
  positional_sigma_cells: 0
  detection_miss_rate: 0
physics:
  time_step_s: 0.016666666666666666   # 60 Hz
  solver_iterations: 10
  nest_radius_m: 0.25
  floor_friction: 1.0
  tag: {size_m: 0.05, thickness_m: 0.005, mass_kg: 0.01}
robot:
  model: ../../models/iant/iant.urdf
  travel_speed_m_s: 0.4166666666666667   # one cell per tick
  search_speed_m_s: 0.10416666666666667  # one cell per 4 ticks
  turn_speed_rad_s: 2.0
  gripper_reach_m: 0.05
  control_rate_hz: 10
sensing:
  detector: footprint            # a tag whose centre lies in the camera's ground footprint is seen
  localisation: odometry         # wheel encoders + compass, fixed at the nest
  camera: {width: 160, height: 120, hfov_deg: 62}
  footprint: {miss_rate: 0}
  encoder: {ticks_per_rev: 1024, slip_sigma: 0.02}
  compass: {sigma_deg: 2.0, bias_sigma_deg: 1.0}
  range: {max_m: 0.4, sigma_m: 0.01, fov_deg: 60, avoid_distance_m: 0.25}
