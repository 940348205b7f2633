# The grid world of the 2013 study (Hecker, Letendre, Stolleis, Washington, Moses):
# a 90 x 90 lattice of 10 m / 90 cells, a one-cell nest at the centre, 6 robots,
# 256 resources in the power-law layout, 6750 ticks (1800 s) per evaluation.
# Keys and units: `formica plugins` and worlds/README.md.
name: paper-grid
engine: grid
arena:
  cells: 90        # cells per side
  size_m: 10.0     # metres per side (one cell = 0.111 m)
nest:
  cell: [45, 45]
robots:
  count: 6
  controller: formica.cpfa
layout:
  type: power_law  # 64 singles, 16 piles of 4, 4 piles of 16, 1 pile of 64
evaluation:
  ticks: 6750      # 1 tick = 1800 s / 6750 = 0.267 s
errors:
  positional_sigma_cells: 0   # Gaussian sigma per axis, cells (or positional_sigma_m, metres)
  detection_miss_rate: 0      # chance to miss a resource per search step and per neighbour
