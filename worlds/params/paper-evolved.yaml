# The per-gene mean genome of generation 100 of the study-size GA run in the
# error-free paper world (the genome the study's analyses used):
#   formica evolve --world worlds/paper-grid.yaml --seed 1 --out runs/paper
# (100 teams x 100 generations x 8 layouts; 30 s on 2 cores). Best team of
# generation 100: 173.1 resources per evaluation; team mean 165.4.
controller: formica.cpfa
travel_give_up: 0.10346530241165543  # p_st, probability per travel step
pheromone_give_up: 0.0002947279836887816  # p_sp, probability per travel step
search_give_up: 0.00671798509610954  # p_ss, probability per search step
uninformed_search_correlation: 0.3850148360792536  # omega, rad
informed_search_decay: 0.3232787087939604  # lambda_id, per informed turn
pheromone_laying_rate: 0.5869846927911699  # lambda_lp, per neighbour, in F(c)
pheromone_following_rate: 0.6782914085302397  # lambda_fp, per neighbour
site_fidelity_rate: 0.5921901484342157  # lambda_sf, per neighbour, in F(c)
pheromone_decay_rate: 0.0054351920510036875  # lambda_pd, per tick (1 tick = 1800/6750 s)
