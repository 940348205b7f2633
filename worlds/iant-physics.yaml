# The physics world at the real iAnt's speed (16.3 cm/s, Hecker & Moses 2015) on trips
# and when searching; otherwise as worlds/paper-physics.yaml. Robots here cover
# less ground per second than in the grid, so the same genome collects less. One hour,
# as the lab's experiments and worlds/iant.yaml (today's sensors against the iAnt's).
# Same arena, nest cell, team and layout as the grid world (not its length), so the two
# share layouts (cell -> metres). Keys and units: `formica plugins`, worlds/README.md.
name: iant-physics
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
  duration_s: 3600               # one hour, as worlds/iant.yaml (docs/iant-robot.md), for `formica compare` against it
errors:                          # injected errors (docs/model.md §3), on top of the emergent ones
  positional_sigma_cells: 0
  detection_miss_rate: 0
physics:
  profile: reference             # hinged wheels on the box at 60 Hz: on the fast profile the wheel odometry errs 60% more
                                 # at the iAnt's speed and the team collects 12% less (docs/physics-world.md "Speed")
  nest_radius_m: 0.25
  floor_friction: 1.0
  tag: {size_m: 0.05, thickness_m: 0.005, mass_kg: 0.01}
robot:
  model: ../models/iant/iant.urdf
  travel_speed_m_s: 0.163               # the real iAnt
  search_speed_m_s: 0.163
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
