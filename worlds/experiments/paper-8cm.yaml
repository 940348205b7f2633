# The experiments of the 2013 study (docs/model.md §5) in the 8 CM reading of
# positional error: the study's "σ = 15 ... 100 cm" in the cells of the lab's
# later code, 8 cm each, i.e. cm / 8 cells (errors.positional_sigma_cells
# 1.875 ... 12.5; "45 cm" is 5.625 cells). The arena stays the study's 90 cells
# of 10/90 m; only σ is read this way. The other readings: paper.yaml (the study
# code's, the number as cells) and paper-metres.yaml (σ in metres); see
# worlds/README.md. From the three full runs this reading matches the published
# study best by count (docs/results.md: 6 of 12 claims reproduced, 3 partly, 3 not;
# metres 5, 4, 3; cells 3, 6, 2), tied in substance with metres.
#   formica experiment worlds/experiments/paper-8cm.yaml --out runs/paper-8cm          # study size
#   formica experiment worlds/experiments/paper-8cm.yaml --quick --out runs/quick-8cm  # minutes
name: paper-8cm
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
curves: [no-error, positional_sigma_cells=5.625, positional_sigma_cells=12.5, detection_miss_rate=0.4, detection_miss_rate=0.8]
conditions:
  - name: no-error
  - sweep: errors.positional_sigma_cells   # 15, 30, 45, 60, 75, 90, 100 cm / 8 cm
    values: [1.875, 3.75, 5.625, 7.5, 9.375, 11.25, 12.5]
  - sweep: errors.detection_miss_rate
    values: [0.2, 0.4, 0.6, 0.8]
  - name: combined
    set: {errors.positional_sigma_cells: 5.625, errors.detection_miss_rate: 0.4}   # 45 cm / 8 cm
quick:
  replicates: 2
  population: 12
  generations: 6
  evaluations: 2
  validation_layouts: 10
  swap_layouts: 10
