"""A new controller idea in Python, evolved: the random walk with site fidelity. After
delivering a find, a robot goes back to where it found it with the chance `return_to_site`
(a site-fidelity trip: the world adds its travel error), else it searches from the nest
again. Does evolution learn to go back? (Resources cluster, so it should.)

    PYTHONPATH=build/python /usr/bin/python3 examples/python/evolve_controller.py [--quick] [--out DIR]
"""
import argparse
import math
import tempfile

import formica


@formica.register_controller
class FaithfulWalk(formica.Controller):
    id = "example.faithful_walk"
    description = "random walk; after a find, back to its site with a chance (Python)"
    parameters = [
        formica.Parameter("search_give_up", 0, 0.01, unit="probability per search step", symbol="p_ss"),
        formica.Parameter("turn_sigma", 0, math.pi, unit="rad", symbol="sigma"),
        formica.Parameter("return_to_site", 0, 1, unit="probability", symbol="p_r",
                          description="chance to go back to a find's site after delivering it"),
    ]
    private_search = True

    def __init__(self, params, context):
        super().__init__(params, context)
        self.rng = [context.rng(i) for i in range(context.robots)]
        self.trips_back = 0

    def search_step(self, robot, obs):
        r = self.rng[robot]
        if r.bernoulli(self.params["search_give_up"]):
            return formica.SearchAction(give_up=True)
        turn = min(max(r.normal(0.0, self.params["turn_sigma"]), -math.pi), math.pi)
        return formica.SearchAction(turn_rad=turn)

    def at_nest(self, robot, obs, visit):
        if visit.carrying and self.rng[robot].bernoulli(min(self.params["return_to_site"], 1.0)):
            self.trips_back += 1
            return formica.Trip("site_fidelity", visit.found, give_up="never")
        return formica.Trip("uninformed", obs.position)

    def metrics(self):
        return {"trips_back": float(self.trips_back)}


ap = argparse.ArgumentParser()
ap.add_argument("--quick", action="store_true", help="a tiny run (for CI)")
ap.add_argument("--out", default=None, help="the evolve folder (default: a temporary one)")
args = ap.parse_args()
out = args.out or tempfile.mkdtemp(prefix="faithful-walk-")
size = dict(population=8, generations=3, evaluations=2) if args.quick else dict(population=40, generations=30,
                                                                               evaluations=4)


def progress(g):
    row = g["row"]
    print("generation %d/%d: mean %.1f, best %.1f per evaluation; mean return_to_site %.2f" % (
        g["generation"], g["generations"], row["mean_per_eval"], row["best_per_eval"],
        g["mean_genome"]["return_to_site"]))


e = formica.evolve("paper-grid", out, set={"robots.controller": FaithfulWalk.id}, seed=1, callback=progress, **size)
print(e)
for label, genome in (("evolved mean", e.mean), ("never back", {**e.mean, "return_to_site": 0.0})):
    r = formica.evaluate("paper-grid", genome, replicates=10 if args.quick else 50, seed=2,
                         set={"robots.controller": FaithfulWalk.id})
    print("%-13s collected per hour %.1f, trips back %.1f" % (label, r.mean, r["trips_back"].mean()))
