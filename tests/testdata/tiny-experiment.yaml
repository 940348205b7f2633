# A tiny experiment for tests: 2 conditions, 2 replicates, a few seconds.
name: tiny
world: ../../worlds/paper-grid.yaml
seed: 4
replicates: 2
ga: {population: 6, generations: 3, evaluations: 1}
validation_layouts: 4
swap_layouts: 5
baseline: no-error
conditions:
  - name: no-error
  - sweep: errors.detection_miss_rate
    values: [0.5]
