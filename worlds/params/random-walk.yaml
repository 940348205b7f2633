# Baseline random-walk parameters (see plugins/random_walk/README.md).
controller: formica.random_walk
search_give_up: 0.002   # probability per search step
turn_sigma: 0.3         # rad
