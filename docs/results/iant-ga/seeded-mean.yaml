# Per-gene mean genome of generation 40 of a formica evolve run
# (optimizer ga, world /work/main/runs/ga-world/worlds/iant.yaml, seed 1, population 25, 2 evaluations per team per generation).
# Generation 40: best fitness 434, mean 397.76 (sums over 2 evaluations; per evaluation 217 and 198.88).
controller: formica.cpfa
travel_give_up: 0.40529138214957433  # p_st, probability per travel step
pheromone_give_up: 0.44128304807220475  # p_sp, probability per travel step
search_give_up: 0.0005651318112079955  # p_ss, probability per search step
uninformed_search_correlation: 0.44700735256584573  # omega, rad
informed_search_decay: 0.305462208787977  # lambda_id, per informed turn
pheromone_laying_rate: 1.8204868344854839  # lambda_lp, per neighbour, in F(c)
pheromone_following_rate: 0.9577722426168029  # lambda_fp, per neighbour
site_fidelity_rate: 2.8597404779888036  # lambda_sf, per neighbour, in F(c)
pheromone_decay_rate: 0.025157167548365694  # lambda_pd, per tick (1 tick = 1800/6750 s)
