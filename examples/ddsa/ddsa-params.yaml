# The DDSA's one parameter at the paper's value: rings one sensor width apart. In
# the grid a robot detects one cell (the cell ahead), so the rings are one cell
# (one search step) apart and the team walks every ring once.
controller: ddsa
ring_spacing: 1   # s, search steps (cells) between consecutive rings, rounded, >= 1
