# worlds/paper-grid.yaml (the 2013 study's grid world) with the DDSA controller,
# loaded from this folder's build: build the example first (README.md):
#   cmake -S examples/ddsa -B examples/ddsa/build -DCMAKE_PREFIX_PATH=<formica prefix>
#   cmake --build examples/ddsa/build
#   formica evaluate --world examples/ddsa/ddsa-grid.yaml --params examples/ddsa/ddsa-params.yaml
# `plugins:` paths are relative to this file. Keys and units: `formica plugins
# --plugin examples/ddsa/build/libformica_ddsa.so`, worlds/README.md, examples/ddsa/README.md.
name: ddsa-grid
engine: grid
plugins: [build/libformica_ddsa.so]
arena:
  cells: 90        # cells per side
  size_m: 10.0     # metres per side (one cell = 0.111 m)
nest:
  cell: [45, 45]
robots:
  count: 6
  controller: ddsa
  settings:
    clockwise: false         # walk the rings counter-clockwise
    turn_in_place: false     # turn corners with the step (the grid sees nothing on a turn alone)
    return_when_done: true   # once its spiral has left the arena: home, and stay
    edge_clearance_m: 0      # m beyond the grid's margin (0: every lattice cell is walked)
layout:
  type: power_law  # 64 singles, 16 piles of 4, 4 piles of 16, 1 pile of 64
evaluation:
  ticks: 6750      # 1 tick = 1800 s / 6750 = 0.267 s
errors:
  positional_sigma_cells: 0   # Gaussian sigma per axis, cells (or positional_sigma_m, metres)
  detection_miss_rate: 0      # chance to miss a resource per search step and per neighbour
