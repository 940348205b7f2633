# The experiments of the 2013 study (docs/model.md §5) in the METRES reading of
# positional error: the study's "σ = 15 ... 100 cm" taken literally, as
# errors.positional_sigma_m 0.15 ... 1.00 (converted with the cell size, 10/90 m:
# 0.45 m is 4.05 cells). The other readings: paper.yaml (the study code's, the
# number as cells) and paper-8cm.yaml (the lab's later 8 cm cells); see
# worlds/README.md. From the three full runs this reading and the 8 cm one match
# the published study best (docs/results.md: 5 of 12 claims reproduced, 4 partly,
# 3 not; 8 cm 6, 3, 3; cells 3, 6, 2): tied in substance, 8 cm one claim ahead.
#   formica experiment worlds/experiments/paper-metres.yaml --out runs/paper-metres          # study size
#   formica experiment worlds/experiments/paper-metres.yaml --quick --out runs/quick-metres  # minutes
name: paper-metres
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
curves: [no-error, positional_sigma_m=0.45, positional_sigma_m=1, detection_miss_rate=0.4, detection_miss_rate=0.8]
conditions:
  - name: no-error
  - sweep: errors.positional_sigma_m
    values: [0.15, 0.3, 0.45, 0.6, 0.75, 0.9, 1]
  - sweep: errors.detection_miss_rate
    values: [0.2, 0.4, 0.6, 0.8]
  - name: combined
    set: {errors.positional_sigma_m: 0.45, errors.detection_miss_rate: 0.4}
quick:
  replicates: 2
  population: 12
  generations: 6
  evaluations: 2
  validation_layouts: 10
  swap_layouts: 10
