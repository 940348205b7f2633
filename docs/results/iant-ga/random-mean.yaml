# Per-gene mean genome of generation 40 of a formica evolve run
# (optimizer ga, world /work/main/runs/ga-world/worlds/iant.yaml, seed 1, population 25, 2 evaluations per team per generation).
# Generation 40: best fitness 350, mean 293.92 (sums over 2 evaluations; per evaluation 175 and 146.96).
controller: formica.cpfa
travel_give_up: 0.07338443981720612  # p_st, probability per travel step
pheromone_give_up: 0.2967236128261893  # p_sp, probability per travel step
search_give_up: 0.0008437736525493791  # p_ss, probability per search step
uninformed_search_correlation: 1.3833472949797514  # omega, rad
informed_search_decay: 0.3876123844177482  # lambda_id, per informed turn
pheromone_laying_rate: 0.02597860139327889  # lambda_lp, per neighbour, in F(c)
pheromone_following_rate: 0.5050566313889808  # lambda_fp, per neighbour
site_fidelity_rate: 1.2306013993620304  # lambda_sf, per neighbour, in F(c)
pheromone_decay_rate: 0.037883786961022105  # lambda_pd, per tick (1 tick = 1800/6750 s)
