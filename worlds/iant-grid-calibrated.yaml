# The iAnt grid calibrated from the physics iAnt (issue 17, stand-in (c)): iant-grid.yaml
# with the lab's lines and detection probabilities fitted to what worlds/iant.yaml measured
# in the 30-evaluation check of docs/iant-world.md. To make it again:
#   formica compare --params worlds/params/paper-evolved.yaml --worlds worlds/iant-physics.yaml,worlds/iant.yaml \
#     --replicates 30 --seed 1 --threads 2 --out runs/iant-compare        # about an hour on 2 cores
#   formica calibrate --model distance --emergent 'runs/iant-compare/emergent.json#paper-evolved/iant' \
#     --grid worlds/iant-grid.yaml --out worlds/iant-grid-calibrated.yaml
# Calibrated by formica calibrate --model distance from the measurement runs/iant-compare/emergent.json#paper-evolved/iant.
# The lab's lines (sd per axis = slope * d + intercept, d the distance from the nest in m), fitted by
# weighted least squares to the 1 m bins with 30 events or more, an sd of a cell or more and the fence
# more than two sd beyond them:
# localisation x: sd = 0.0865556 d + 0.129326 m, from bins 0-1, 1-2, 2-3, 3-4 m (3361 events)
# localisation y: sd = 0.0808388 d + 0.144903 m, from bins 0-1, 1-2, 2-3, 3-4 m (3361 events)
# travel x: sd = 0.0629804 d + 0.13094 m, from bins 0-1, 1-2, 2-3, 3-4 m (3752 events)
# travel y: sd = 0.0615519 d + 0.144837 m, from bins 0-1, 1-2, 2-3, 3-4 m (3752 events)
# Detection: tag detection probability 0.510754984538108 -> detection_miss_rate 0.489245; neighbour detection probability 0.46630929174788827 -> neighbour_miss_rate 0.533691.
name: iant-grid-calibrated
engine: grid
arena:
  cells: 125
  size_m: 10.0
nest:
  cell: [62, 62]
robots:
  count: 6
  controller: formica.cpfa
layout:
  type: power_law
evaluation:
  duration_s: 3600
grid:
  tick_s: 0.49079754601226994
  search_step_ticks: 1
  count_ticks: 29
errors:
  positional_sigma_cells: 0
  detection_miss_rate: 0.489245
  neighbour_miss_rate: 0.533691
  localisation: {slope: [0.0865556, 0.0808388], intercept_m: [0.129326, 0.144903]}
  travel: {slope: [0.0629804, 0.0615519], intercept_m: [0.13094, 0.144837]}
