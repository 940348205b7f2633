"""A controller written in Python: the built-in random walk (plugins/random_walk), ported.

Importing this module registers it as "example.py_random_walk". Run on the same seeds it
collects exactly what formica.random_walk does, because it draws from the same per-robot
streams (context.rng) in the same order.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/random_walk.py
"""
import math

import formica


@formica.register_controller
class RandomWalk(formica.Controller):
    id = "example.py_random_walk"
    description = "correlated random walk from the nest, return on a find or on giving up (Python)"
    parameters = [
        formica.Parameter("search_give_up", 0, 0.01, unit="probability per search step", symbol="p_ss",
                          description="chance per search step to give up and return to the nest"),
        formica.Parameter("turn_sigma", 0, math.pi, unit="rad", symbol="sigma",
                          description="standard deviation of the turn before each search step"),
    ]
    private_search = True  # search_step reads and changes this robot's own state only

    def __init__(self, params, context):
        super().__init__(params, context)
        self.give_up = params["search_give_up"]
        self.sigma = params["turn_sigma"]
        self.rng = [context.rng(robot) for robot in range(context.robots)]

    # begin and at_nest are the base class's: a zero-length uninformed trip, so every search
    # starts where the robot stands (at the nest).
    def search_step(self, robot, obs):
        r = self.rng[robot]
        if r.bernoulli(self.give_up):
            return formica.SearchAction(give_up=True)
        return formica.SearchAction(turn_rad=min(max(r.normal(0.0, self.sigma), -math.pi), math.pi))


if __name__ == "__main__":
    params = {"search_give_up": 0.002, "turn_sigma": 0.3}
    for controller in ("formica.random_walk", RandomWalk.id):
        r = formica.evaluate("paper-grid", params, replicates=20, seed=1, set={"robots.controller": controller})
        print("%-24s collected per hour: %s (mean %.2f)" % (controller, list(r.collected[:5]), r.mean))
