# A hand-picked CPFA parameter set for trying formica out: strong site fidelity,
# pheromones laid on rich finds and followed, slow pheromone decay. It is not a
# set evolved by the study; run `formica evolve` for one.
# Units: probabilities are per travel or search step of one cell; rates are per
# neighbour in F(c) = 1 - exp(-lambda (c+1)), per informed turn, or per tick
# (1 tick = 1800/6750 s); omega is in radians.
controller: formica.cpfa
travel_give_up: 0.005                 # p_st, probability per travel step
pheromone_give_up: 0.005              # p_sp, probability per travel step to a pheromone
search_give_up: 0.002                 # p_ss, probability per search step
uninformed_search_correlation: 0.4    # omega, rad
informed_search_decay: 0.15           # lambda_id, per informed turn
pheromone_laying_rate: 0.8            # lambda_lp, per neighbour
pheromone_following_rate: 0.5         # lambda_fp, per neighbour
site_fidelity_rate: 1.5               # lambda_sf, per neighbour
pheromone_decay_rate: 0.0005          # lambda_pd, per tick
