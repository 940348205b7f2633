#!/usr/bin/env python3
"""What a controller written in Python costs: grid evaluations (worlds/paper-grid.yaml, one
hour, 6 robots) of the built-in random walk (C++) against its Python port
(examples/python/random_walk.py), which collects the same on every seed. One thread.

    PYTHONPATH=build/python /usr/bin/python3 bench/python_controller.py [REPLICATES] [REPEATS]

Prints the median wall time per evaluation of each, their ratio, and the mean collected
(equal by construction).
"""
import os
import statistics
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "examples", "python"))

import formica  # noqa: E402
import random_walk  # noqa: E402  (registers "example.py_random_walk")

replicates = int(sys.argv[1]) if len(sys.argv) > 1 else 20
repeats = int(sys.argv[2]) if len(sys.argv) > 2 else 5
world = os.path.join(HERE, "..", "worlds", "paper-grid.yaml")
params = {"search_give_up": 0.002, "turn_sigma": 0.3}
print("formica %s, %s, %d replicates x %d repeats, 1 thread" % (formica.__version__, world, replicates, repeats))
means = {}
per_eval = {}
for controller in ("formica.random_walk", random_walk.RandomWalk.id):
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        r = formica.evaluate(world, params, replicates=replicates, seed=1, threads=1,
                             set={"robots.controller": controller})
        times.append((time.perf_counter() - t0) / replicates)
    per_eval[controller] = statistics.median(times)
    means[controller] = r.mean
    print("%-28s %9.3f ms per evaluation (median of %d), mean collected %.2f, %d search steps per evaluation" % (
        controller, 1000 * per_eval[controller], repeats, r.mean, r["search_steps"].mean()))
ratio = per_eval[random_walk.RandomWalk.id] / per_eval["formica.random_walk"]
print("python / c++: %.1f x" % ratio)
if len(set(means.values())) != 1:
    sys.exit("the two collected differently: %s" % means)
