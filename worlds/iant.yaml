# The iAnt as it moved and sensed (issue 15; docs/iant-robot.md is the lab's record,
# docs/iant-world.md the mechanisms and what they give). Nothing is injected: every
# errors.* key is 0 and positional error emerges from dead reckoning by time, the motor
# model, the compass's deviation and the nest fix. Each mechanism's key says where its
# value comes from: "docs/iant-robot.md" (the lab's code or papers), "choice" (not recorded: a
# plausible value) or "fitted" (set to match a measured figure). The camera is the
# iAnt's back camera at 352 x 288 on a moving robot (motion blur over the exposure, a
# brightness field over the floor, shot and read noise); only what the tag detector
# decodes is found. Collection is the iAnt's: a tag is read where it lies
# and counted once, the neighbours are counted in a sweep, and the robot reports at its
# drop point.
name: iant
engine: physics
arena:
  cells: 90
  size_m: 10.0                   # 10 x 10 m (docs/iant-robot.md)
nest:
  cell: [45, 45]
robots:
  count: 6                       # docs/iant-robot.md
  controller: formica.cpfa
layout:
  type: power_law                # 256 tags, as the paper worlds (docs/iant-robot.md: 256 tags, power law)
evaluation:
  duration_s: 3600               # one hour (docs/iant-robot.md)
errors:                          # nothing injected
  positional_sigma_cells: 0
  detection_miss_rate: 0
physics:
  profile: fast                  # surface wheels on the plane at 30 Hz (docs/physics-world.md "Speed"); the camera's
                                 # defocus and the turn's efficiency refitted on it (docs/iant-world.md "The fast
                                 # profile"). The world as first fitted, on the reference: --set physics.profile=reference
                                 # --set sensing.camera.defocus_px=4.53 --set sensing.camera.whole_tags=false
                                 # --set robot.motor.turn_efficiency=0.8
  nest_radius_m: 0.25
  floor_friction: 1.0
  tag: {size_m: 0.05, thickness_m: 0.005, mass_kg: 0.01}   # choice: tag size not recorded (black square 4 cm)
robot:
  model: ../models/iant/iant.urdf
  travel_speed_m_s: 0.163        # docs/iant-robot.md: 16.3 cm/s at full duty, the speed the firmware assumes
  search_speed_m_s: 0.163        # docs/iant-robot.md
  search_step_m: 0.0815          # docs/iant-robot.md: 8.15 cm = 0.5 s of driving
  turn_speed_rad_s: 2.0          # choice (docs/iant-robot.md: the turn rate was not found)
  turn_tolerance_deg: 1.0        # docs/iant-robot.md: turns until the compass reads within 1 degree
  beacon_range_m: 15.0           # choice: the nest light is seen from anywhere in the arena, so a returning
                                 # robot homes on its bearing (docs/iant-robot.md: the front camera centres on it)
  gripper_reach_m: 0.05            # unused with read collection (no gripper)
  control_rate_hz: 10
  collection: read               # docs/iant-robot.md: no gripper; the server counts a tag at its first read
  old_tags: decode               # a search decodes tags read before (the server answers "old"); a GA may
                                 # set pass_over: the same fitness for a quarter less work, only the
                                 # search's detection counts then count unread tags
  sweep: {steps: 36, step_deg: 10}   # docs/iant-robot.md: the neighbour count as 36 turns of 10 degrees
  drop_radius_m: 0.68            # docs/iant-robot.md: the drop point, 68 cm from the nest centre
  search_after_avoid: adopt      # choice: once an avoidance turn clears the way, search on along the new heading
  obstacles_past_goal: ignore    # choice: an echo farther than the goal (or the step's end) is not in the way
  motor:
    speed_sd: 0.16               # fitted (to the lab's localisation slope): robot-to-robot spread of true over assumed speed
    imbalance_sd: 0.03           # choice: 3% left/right difference per robot
    sag_per_h: 0.1               # choice: 10% of the speed lost over the hour's battery discharge
    turn_efficiency: 0.72        # choice: treads scrub in a turn in place and achieve 80% of what the reference's
                                 # hinged wheels turn (90% of the kinematic rate; surface wheels turn at 100%)
    turn_sd: 0.1                 # choice: 10% per-side variation from one turn to the next
sensing:
  detector: camera               # docs/iant-robot.md: tags read from the back camera's image
  localisation: dead_reckoning   # docs/iant-robot.md: elapsed drive time x assumed speed along the compass, no encoders
  camera:
    width: 352                   # docs/iant-robot.md: the back camera read tags at 352 x 288
    height: 288
    hfov_deg: 62                 # choice (not recorded); the URDF mounts it 0.20 m up, 0.24 m ahead, looking down
    rate_hz: 10                  # choice (frame rate not recorded)
    decimate: 2
    exposure_s: 0.002            # fitted with defocus_px to the lab's detection probabilities (docs/iant-world.md)
    defocus_px: 4.34             # fitted: a fixed-focus phone camera 0.2 m above the floor (Gaussian spread, px;
                                 # 4.53 on the reference, whose hinged chassis rides 1.5-3 mm lower)
    noise_sigma: 2               # choice: read noise, grey levels
    shot_sigma: 6                # choice: shot noise at white, grey levels
    light_amplitude: 0.2         # choice: 20% brightness variation across the floor (overhead lights)
    light_scale_m: 2             # choice: its length scale
    light_seed: 1
    gating: true                 # skips frames with no tag in view (changes no result)
    whole_tags: true             # choice: a tag is read only while its black square lies wholly in the image
                                 # (frames with none are skipped: half the camera's cost)
  compass:
    sigma_deg: 0.5               # choice: HMC6352 noise after its 4 internal readings (docs/iant-robot.md: error not found)
    bias_sigma_deg: 0            # a constant offset is in the deviation's calibration residual below
    deviation1_sd_deg: 5.0       # fitted with speed_sd: one-cycle residual of a one/two-rotation calibration (hard iron)
    deviation2_sd_deg: 2.5       # fitted with speed_sd: two-cycle residual (soft iron)
    resolution_deg: 0.1          # docs/iant-robot.md: HMC6352, 0.1 degree
  nest_fix:
    method: light_range          # docs/iant-robot.md: nest light's bearing by the compass + ultrasonic range
    range_sigma_m: 0.02          # choice: SRF05 echo timing and the light post's width
    range_max_m: 3.0             # docs/iant-robot.md: SRF05 used to 3 m (beyond: the estimate is kept)
    bearing_sigma_deg: 2.0       # choice: centring the light in the 192 x 144 front camera
  range: {max_m: 3.0, sigma_m: 0.01, fov_deg: 60, avoid_distance_m: 0.45}   # docs/iant-robot.md: ultrasound, turns away within about 45 cm; sigma choice
