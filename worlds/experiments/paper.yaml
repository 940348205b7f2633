# The experiments of the 2013 study (docs/model.md §5): GA replicates evolved in each
# error world, re-evaluated on fresh layouts, and parameter swapping.
#   formica experiment worlds/experiments/paper.yaml --out runs/paper          # study size
#   formica experiment worlds/experiments/paper.yaml --quick --out runs/quick  # minutes
#
# Positional sigma in the CELLS reading, the study code's: the quoted number
# used directly as cells (errors.positional_sigma_cells 15 ... 100). The other
# readings: paper-metres.yaml (sigma in metres, 0.45 for "45 cm") and
# paper-8cm.yaml (the lab's later 8 cm cells, 5.625 cells for "45 cm"); see
# worlds/README.md. This reading's full run is in docs/results.md; the physical
# readings match the published study better (3 of 12 claims reproduced here,
# 5 in metres, 6 in 8 cm cells).
name: paper
world: ../paper-grid.yaml
seed: 1
replicates: 10              # GA runs per condition (the study used 10)
ga:
  optimizer: ga
  population: 100
  generations: 100
  evaluations: 8
validation_layouts: 100     # fresh layouts each replicate's final mean genome is re-evaluated on
swap_layouts: 100           # layouts of the parameter-swap test
baseline: no-error          # the genome swapped into every error world
curves: [no-error, positional_sigma_cells=45, positional_sigma_cells=100, detection_miss_rate=0.4, detection_miss_rate=0.8]
conditions:
  - name: no-error
  - sweep: errors.positional_sigma_cells
    values: [15, 30, 45, 60, 75, 90, 100]
  - sweep: errors.detection_miss_rate
    values: [0.2, 0.4, 0.6, 0.8]
  - name: combined
    set: {errors.positional_sigma_cells: 45, errors.detection_miss_rate: 0.4}
quick:
  replicates: 2
  population: 12
  generations: 6
  evaluations: 2
  validation_layouts: 10
  swap_layouts: 10
