# The study's plan, run with the iAnt world standing in for the robots (issue 17): evolve
# with the study's GA in three grid stand-ins of the iAnt, each with GA replicates at the
# study's size, and swap their genomes (a) against the others in their own worlds (the
# grid's prediction, steps 4-5 of docs/experiments.md). The swap in worlds/iant.yaml
# itself, the rank correlations and the GA in iant.yaml (d) are scripts/iant_swap.sh.
#   (a) no-error:   worlds/iant-grid.yaml, error-free
#   (b) measured:   the lab's measured errors (worlds/iant-grid-measured.yaml)
#   (c) calibrated: the lines and probabilities fitted to worlds/iant.yaml
#                   (worlds/iant-grid-calibrated.yaml, `formica calibrate --model distance`)
#   formica experiment worlds/experiments/iant-swap.yaml --out runs/iant-swap
name: iant-swap
world: ../iant-grid.yaml
seed: 1
replicates: 5               # GA runs per condition
ga:
  optimizer: ga
  population: 100           # the study's size: 100 x 100 generations x 8 evaluations
  generations: 100
  evaluations: 8
validation_layouts: 100
swap_layouts: 100
baseline: no-error
conditions:
  - name: no-error
  - name: measured          # as worlds/iant-grid-measured.yaml
    set:
      errors.localisation: "{slope: [0.164, 0.166], intercept_m: [-0.153, -0.161]}"
      errors.travel: "{slope: [0.045, 0.173], intercept_m: [0.0932, -0.139]}"
      errors.detection_miss_rate: 0.45
      errors.neighbour_miss_rate: 0.57
  - name: calibrated        # as worlds/iant-grid-calibrated.yaml
    set:
      errors.localisation: "{slope: [0.0865556, 0.0808388], intercept_m: [0.129326, 0.144903]}"
      errors.travel: "{slope: [0.0629804, 0.0615519], intercept_m: [0.13094, 0.144837]}"
      errors.detection_miss_rate: 0.489245
      errors.neighbour_miss_rate: 0.533691
quick:
  replicates: 2
  population: 12
  generations: 4
  evaluations: 2
  validation_layouts: 10
  swap_layouts: 10
