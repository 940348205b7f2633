# The iAnt as a grid world, error-free (issue 17): the study's cellular model run at the
# iAnt's kinematics (docs/iant-robot.md), the lab's own later grid in form (125 x 125 cells
# of 8 cm; the lab's ran 7,200 ticks of 0.5 s). How each number was derived:
# worlds/README.md "The iAnt grid worlds". The same with the lab's measured errors:
# iant-grid-measured.yaml; calibrated from the physics iAnt (worlds/iant.yaml) by
# `formica calibrate --model distance`: docs/reality-gap.md.
name: iant-grid
engine: grid
arena:
  cells: 125                 # 8 cm cells, the lab's grid (docs/iant-robot.md: 10 x 10 m)
  size_m: 10.0
nest:
  cell: [62, 62]             # the arena's centre cell
robots:
  count: 6                   # docs/iant-robot.md
  controller: formica.cpfa
layout:
  type: power_law            # docs/iant-robot.md: 256 tags, power law (piles on the 8 cm lattice)
evaluation:
  duration_s: 3600           # one hour (docs/iant-robot.md): 7,335 ticks
grid:
  tick_s: 0.49079754601226994   # one 8 cm cell at 16.3 cm/s (docs/iant-robot.md): 0.08 / 0.163 s
  search_step_ticks: 1          # a search step is 8 cm = 0.49 s of driving (docs/iant-robot.md: 8.15 cm = 0.5 s)
  count_ticks: 29               # the neighbour sweep, 14.4 s a find in worlds/iant.yaml (29 x 0.49 s = 14.2 s)
errors:                      # none
  positional_sigma_cells: 0
  detection_miss_rate: 0
