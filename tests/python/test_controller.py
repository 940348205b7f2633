"""Controllers written in Python: a port of the built-in random walk collects exactly what
the C++ one does (grid and physics), on any thread count; it evolves; a controller that
raises or returns nonsense fails the evaluation with a message naming the robot and time."""
import math
import os
import sys

import numpy as np
import pytest

import formica
from conftest import SOURCE, world

sys.path.insert(0, os.path.join(SOURCE, "examples", "python"))
import random_walk  # noqa: E402  (registers example.py_random_walk)

GRID = world("paper-grid.yaml")
WALK = {"search_give_up": 0.002, "turn_sigma": 0.3}


@formica.register_controller
class PyRandomWalk(random_walk.RandomWalk):
    """The example's port of plugins/random_walk (examples/python/random_walk.py), with a metric."""
    id = "test.py_random_walk"

    def metrics(self):
        return {"py_steps_seen": 1.0}


def run(controller, world_file=GRID, **kw):
    sets = {"robots.controller": controller, **kw.pop("set", {})}
    return formica.evaluate(world_file, WALK, set=sets, **kw)


def test_the_python_port_collects_what_the_built_in_does_in_the_grid():
    py = run("test.py_random_walk", replicates=30, seed=9)
    cpp = run("formica.random_walk", replicates=30, seed=9)
    assert list(py.collected) == list(cpp.collected)
    assert np.array_equal(py["search_steps"], cpp["search_steps"])
    assert py.mean > 0
    assert list(py["py_steps_seen"]) == [1.0] * 30


def test_the_python_port_collects_what_the_built_in_does_in_physics():
    kw = dict(world_file=world("paper-physics.yaml"), replicates=2, seed=4, set={"evaluation.duration_s": 120})
    py, cpp = run("test.py_random_walk", **kw), run("formica.random_walk", **kw)
    assert list(py.collected) == list(cpp.collected)
    assert np.array_equal(py["search_steps"], cpp["search_steps"])
    assert py.emergent == cpp.emergent


def test_threads_give_the_same_results_for_a_python_controller():
    one = run("test.py_random_walk", replicates=8, seed=2, threads=1)
    two = run("test.py_random_walk", replicates=8, seed=2, threads=2)
    assert list(one.collected) == list(two.collected)


def test_a_python_controller_evolves(tmp_path):
    e = formica.evolve(GRID, tmp_path / "evo", population=6, generations=3, evaluations=2, seed=1,
                       set={"robots.controller": "test.py_random_walk"})
    assert e.generations.columns[-2:] == ["mean.search_give_up", "mean.turn_sigma"]
    assert len(e.generations) == 3 and set(e.best) == {"search_give_up", "turn_sigma"}


def test_the_registry_lists_it():
    c = {x["id"]: x for x in formica.controllers()}["test.py_random_walk"]
    assert c["origin"] == "python: test_controller.PyRandomWalk"
    assert [p["name"] for p in c["parameters"]] == ["search_give_up", "turn_sigma"]
    assert c["parameters"][1]["initial_range"] == (0.0, math.pi)


def faulty(name, **methods):
    cls = type(name, (PyRandomWalk,), {"id": "test." + name, **methods})
    return formica.register_controller(cls)


def failure_of(cls, **kw):
    with pytest.raises(formica.EvaluationsFailed) as e:
        run(cls.id, replicates=1, seed=1, **kw)
    return str(e.value)


def test_an_exception_names_the_robot_time_and_method():
    def search_step(self, robot, obs):
        if obs.time_s > 30:
            raise ValueError("a bug in search_step")
        return random_walk.RandomWalk.search_step(self, robot, obs)

    message = failure_of(faulty("Raising", search_step=search_step))
    assert "controller 'test.Raising'" in message
    assert "search_step raised ValueError: a bug in search_step" in message
    assert "robot " in message and " at t = " in message


@pytest.mark.parametrize("name,method,value,expected", [
    ("NoneAction", "search_step", None, "search_step returned None, not a formica.SearchAction"),
    ("IntAction", "search_step", 5, "search_step's action (int) has no 'give_up'"),
    ("NanTurn", "search_step", formica.SearchAction(turn_rad=math.nan), "turn_rad nan is not finite"),
    ("StrTurn", "search_step", formica.SearchAction(turn_rad="left"), "turn_rad is str, not a number"),
    ("BadKind", "begin", formica.Trip("teleport", (0, 0)), "kind 'teleport' is none of"),
    ("BadTarget", "begin", formica.Trip("uninformed", 3), "target is int, not (x, y) in metres"),
    ("ChanceNoRng", "begin", formica.Trip("uninformed", (0, 0), give_up=0.1), "needs rng"),
    ("BadChance", "begin", formica.Trip("uninformed", (0, 0), give_up=2.0), "give_up chance 2 is not in [0, 1]"),
    ("NotBool", "give_up_travel", "yes", "give_up_travel returned str, not a bool"),
])
def test_nonsense_returned_is_named(name, method, value, expected):
    message = failure_of(faulty(name, **{method: lambda self, *a: value}))
    assert expected in message
    assert "robot 0 at t = " in message or "robot " in message


def test_a_constructor_that_raises_and_bad_metrics_are_named():
    def init(self, params, context):
        raise RuntimeError("cannot make it")

    assert "making the team" in failure_of(faulty("BadInit", __init__=init))
    assert "RuntimeError: cannot make it" in failure_of(faulty("BadInit2", __init__=init))
    assert "metrics(): the value of 'x' is str, not a number" in failure_of(
        faulty("BadMetrics", metrics=lambda self: {"x": "y"}))


def test_registration_is_checked():
    with pytest.raises(TypeError, match="subclass of formica.Controller"):
        formica.register_controller(object)

    class NoId(formica.Controller):
        pass

    with pytest.raises(formica.ConfigError, match="id: missing"):
        formica.register_controller(NoId)

    class Again(PyRandomWalk):
        id = "test.py_random_walk"

    formica.register_controller(Again)  # the same parameters: takes the place of the first
    assert {x["id"]: x for x in formica.controllers()}["test.py_random_walk"]["origin"].endswith("Again")
    formica.register_controller(PyRandomWalk)

    class Other(PyRandomWalk):
        id = "test.py_random_walk"
        parameters = PyRandomWalk.parameters[:1]

    with pytest.raises(formica.ConfigError, match="registered already"):
        formica.register_controller(Other)

    class Clash(PyRandomWalk):
        id = "formica.cpfa"

    with pytest.raises(formica.ConfigError, match="formica.cpfa"):
        formica.register_controller(Clash)


def test_a_formica_call_from_inside_a_decision_is_refused():
    def search_step(self, robot, obs):
        formica.load_world(GRID)

    message = failure_of(faulty("Nested", search_step=search_step))
    assert "formica.load_world was called from inside a Python controller's decision" in message


def test_calls_from_several_python_threads_wait_for_each_other():
    import concurrent.futures
    alone = [list(run("test.py_random_walk", replicates=3, seed=s).collected) for s in (1, 2, 3)]
    with concurrent.futures.ThreadPoolExecutor(3) as pool:
        together = list(pool.map(lambda s: list(run("test.py_random_walk", replicates=3, seed=s).collected), (1, 2, 3)))
    assert together == alone
