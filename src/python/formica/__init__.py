"""formica from Python: run, evolve and analyse in-process, and write controllers in Python.

The functions call the same C++ code the ``formica`` command runs (no subprocess), so the
same seed gives the same numbers, bit for bit. Tutorial: docs/python.md.

    import formica
    r = formica.evaluate("paper-grid", "paper-evolved", replicates=100, seed=1)
    r.collected.mean()
"""

import csv
import functools
import json
import math
import numbers
import os
import tempfile
import threading

import numpy as np

from . import _formica
from ._formica import ConfigError, Context, EvaluationsFailed, NestVisit, Observation, Rng, __version__

# One formica call at a time: calls from several Python threads wait for each other (each call
# runs its evaluations on its own threads). A call from inside a Python controller's decision is
# refused: the evaluation it would wait for is the one running it.
_calls = threading.RLock()


def _exclusive(fn):
    @functools.wraps(fn)
    def call(*args, **kwargs):
        if _formica._in_decision():
            raise RuntimeError("formica.%s was called from inside a Python controller's decision; "
                               "call it before or after the evaluation" % fn.__name__)
        with _calls:
            return fn(*args, **kwargs)
    return call


controllers = _exclusive(_formica.controllers)
engines = _exclusive(_formica.engines)
layouts = _exclusive(_formica.layouts)
world_keys = _exclusive(_formica.world_keys)
libraries = _exclusive(_formica.libraries)
load_plugin = _exclusive(_formica.load_plugin)

__all__ = [
    "ConfigError", "EvaluationsFailed", "Table", "World", "load_world", "load_params", "evaluate", "Evaluation", "evolve",
    "Evolution", "compare", "Comparison", "read_trace", "Trace", "Controller", "Parameter", "Trip", "SearchAction",
    "register_controller", "controllers", "engines", "layouts", "world_keys", "libraries", "load_plugin", "Rng",
    "Observation", "NestVisit", "Context", "data_dir", "__version__",
]


def data_dir():
    """The folder of the shipped worlds, models and scripts ("" if none was found)."""
    return _formica.data_dir


# ---------------------------------------------------------------------------
# Tables
# ---------------------------------------------------------------------------

class Table:
    """Named columns of equal length, each a numpy array: ``t.collected`` or ``t["metric.x"]``.

    ``to_pandas()`` gives a DataFrame where pandas is installed (Debian: python3-pandas).
    """

    def __init__(self, columns):
        self._columns = {k: v if isinstance(v, np.ndarray) else np.asarray(v, dtype=object) for k, v in columns.items()}
        lengths = {len(v) for v in self._columns.values()}
        if len(lengths) > 1:
            raise ValueError("columns of different lengths: %s" % {k: len(v) for k, v in self._columns.items()})

    def __getattr__(self, name):
        columns = self.__dict__.get("_columns", {})
        if name in columns:
            return columns[name]
        raise AttributeError("%s has no column %r (columns: %s)" % (type(self).__name__, name, ", ".join(columns)))

    def __getitem__(self, name):
        try:
            return self._columns[name]
        except KeyError:
            raise KeyError("no column %r (columns: %s)" % (name, ", ".join(self._columns))) from None

    def __contains__(self, name):
        return name in self._columns

    def __len__(self):
        return len(next(iter(self._columns.values()))) if self._columns else 0

    @property
    def columns(self):
        """The column names, in order."""
        return list(self._columns)

    def to_dict(self):
        """The columns as a dict of numpy arrays."""
        return dict(self._columns)

    def to_pandas(self):
        """The table as a pandas DataFrame (needs pandas: apt-get install python3-pandas)."""
        try:
            import pandas
        except ImportError as e:
            raise ImportError("to_pandas() needs pandas (Debian: apt-get install python3-pandas); "
                              "to_dict() gives the same columns as numpy arrays") from e
        return pandas.DataFrame(self._columns)

    def __repr__(self):
        names = list(self._columns)
        shown = ", ".join(names[:8]) + (", ... (%d columns)" % len(names) if len(names) > 8 else "")
        return "%s(%d rows: %s)" % (type(self).__name__, len(self), shown)


def _read_csv(path):
    """A CSV formica wrote, as a Table: numbers as float arrays, the rest as object arrays."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        raise ValueError("%s is empty" % path)
    head, body = rows[0], rows[1:]
    columns = {}
    for j, name in enumerate(head):
        cells = [r[j] if j < len(r) else "" for r in body]
        try:
            columns[name] = np.array([float(c) if c != "" else math.nan for c in cells], dtype=float)
        except ValueError:
            columns[name] = np.array(cells, dtype=object)
    return Table(columns)


# ---------------------------------------------------------------------------
# Arguments
# ---------------------------------------------------------------------------

def _whole(name, value, low, high):
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise TypeError("%s must be a whole number, not %s" % (name, type(value).__name__))
    if not low <= value <= high:
        raise ValueError("%s must be in [%d, %d] (got %d)" % (name, low, high, value))
    return int(value)


def _fraction(name, value):
    if isinstance(value, bool) or not isinstance(value, numbers.Real) or not 0 <= value <= 1:
        raise ValueError("%s must be a number in [0, 1] (got %r)" % (name, value))
    return float(value)


def _yaml_value(key, v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, numbers.Integral):
        return str(int(v))
    if isinstance(v, numbers.Real):
        if not math.isfinite(v):
            raise ValueError("set[%r]: %r is not a finite number" % (key, v))
        return repr(float(v))
    if isinstance(v, str):
        return v
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_yaml_value(key, x) for x in v) + "]"
    raise TypeError("set[%r]: a %s cannot be a world key's value (a number, bool, str or list)" % (key, type(v).__name__))


def _sets(set_):
    """--set words from a dict {key: value}, or a list of "key=value" strings."""
    if set_ is None:
        return []
    if isinstance(set_, dict):
        out = []
        for k, v in set_.items():
            if not isinstance(k, str):
                raise TypeError("set: a key is %s, not a str such as 'errors.detection_miss_rate'" % type(k).__name__)
            out.append("%s=%s" % (k, _yaml_value(k, v)))
        return out
    if isinstance(set_, str) or not all(isinstance(s, str) for s in set_):
        raise TypeError("set must be a dict {key: value} or a list of 'key=value' strings")
    return list(set_)


def _world_args(world, set_):
    """(file, --set words) of a World or a path/name, the call's own set after the world's."""
    if isinstance(world, World):
        return world.file, world.sets + _sets(set_)
    if not isinstance(world, (str, os.PathLike)):
        raise TypeError("world must be a path, a shipped world's name or a formica.World, not %s" % type(world).__name__)
    return os.fspath(world), _sets(set_)


def _path(name, p):
    if not isinstance(p, (str, os.PathLike)):
        raise TypeError("%s must be a path, not %s" % (name, type(p).__name__))
    return os.fspath(p)


def _argv(command, pairs):
    """The formica command line a call stands for (recorded in manifest.json)."""
    argv = ["formica", command]
    for k, v in pairs:
        if v is None or v is False:
            continue
        if v is True:
            argv.append("--" + k)
        elif isinstance(v, (list, tuple)):
            for x in v:
                argv += ["--" + k, str(x)]
        else:
            argv += ["--" + k, str(v)]
    argv.append("(from Python)")
    return argv


# ---------------------------------------------------------------------------
# Worlds
# ---------------------------------------------------------------------------

class World:
    """A world file checked and loaded (with ``set`` overrides): what it runs, for reading."""

    def __init__(self, file, sets, info):
        self.file, self.sets, self._info = file, sets, info

    def __getattr__(self, name):
        info = self.__dict__.get("_info", {})
        if name in info:
            return info[name]
        raise AttributeError(name)

    def __repr__(self):
        i = self._info
        return "World(%r: %s engine, %s, %d robots, %d resources, %g s)" % (
            self.file, i["engine"], i["controller"], i["robots"], i["resources"], i["duration_s"])


@_exclusive
def load_world(path, set=None):
    """Loads and checks a world file (a path, or a shipped world's name such as "iant"), with
    ``set`` overrides ({"errors.detection_miss_rate": 0.4}). Bad input raises ConfigError
    with the command line's message (file:line: key: message)."""
    file, sets = _world_args(_path("world", path), set)
    info = _formica._world_info(file, sets)
    return World(info["file"], sets, info)


@_exclusive
def load_params(path, world, set=None):
    """Reads a parameter file (a path or a shipped name such as "paper-evolved") for the
    controller of ``world``, checked as evaluate checks it; returns {name: value} in the
    controller's order. A file for another controller raises ConfigError naming both."""
    file, sets = _world_args(world, set)
    return _formica._load_params(file, sets, _path("params", path))


# ---------------------------------------------------------------------------
# evaluate
# ---------------------------------------------------------------------------

class Evaluation(Table):
    """One row per replicate: the columns of evaluate's evaluations.csv (replicate, layout_seed,
    behaviour_seed, ok, collected, each metric, failure). ``emergent``: the physics worlds'
    emergent errors (the dict ``evaluate --format json`` prints), else None."""

    def __init__(self, raw):
        super().__init__(raw["columns"])
        self.failed = raw["failed"]
        self.failures = raw["failures"]
        self.wall_s = raw["wall_s"]
        self.engine = raw["engine"]
        self.controller = raw["controller"]
        self.emergent = json.loads(raw["emergent_json"]) if raw["emergent_json"] else None

    @property
    def mean(self):
        """Mean collected over the completed evaluations."""
        ok = self.collected[self.ok]
        return float(ok.mean()) if len(ok) else math.nan


@_exclusive
def evaluate(world, params, replicates=30, seed=1, threads=0, first_replicate=0, set=None, max_failed=0.0, out=None,
             trace=None, trace_replicates=None):
    """``formica evaluate``: one parameter set on ``replicates`` layouts.

    world: a path, a shipped world's name, or a World. params: a parameter file (path or
    shipped name), a dict {name: value}, or a sequence of values in the controller's order.
    out: also write evaluations.csv and manifest.json there. trace: write traces there
    (trace_replicates: "K", "K,L", "K-M"; default the first). More failed evaluations than
    ``max_failed`` (a fraction) raise EvaluationsFailed, as the command exits 1.
    """
    file, sets = _world_args(world, set)
    if not isinstance(params, (str, os.PathLike, dict)) and not hasattr(params, "__len__"):
        raise TypeError("params must be a parameter file, a dict {name: value} or a sequence of values")
    if isinstance(params, os.PathLike):
        params = os.fspath(params)
    replicates = _whole("replicates", replicates, 1, 100000000)
    seed = _whole("seed", seed, 0, 2**64 - 1)
    threads = _whole("threads", threads, 0, 4096)
    first_replicate = _whole("first_replicate", first_replicate, 0, 2**52)
    max_failed = _fraction("max_failed", max_failed)
    if trace_replicates is not None and trace is None:
        raise ValueError("trace_replicates given without trace (the folder to write them in)")
    argv = _argv("evaluate", [("world", file), ("params", params if isinstance(params, str) else "<Python>"),
                              ("replicates", replicates), ("seed", seed), ("threads", threads),
                              ("first-replicate", first_replicate or None), ("set", sets), ("out", out),
                              ("max-failed", max_failed or None), ("trace", trace),
                              ("trace-replicates", trace_replicates)])
    raw = _formica._evaluate(file, sets, params, replicates, seed, threads, first_replicate, max_failed,
                             "" if out is None else _path("out", out), "" if trace is None else _path("trace", trace),
                             "" if trace_replicates is None else str(trace_replicates), argv)
    return Evaluation(raw)


# ---------------------------------------------------------------------------
# evolve
# ---------------------------------------------------------------------------

class Evolution:
    """An evolve run's folder read back: ``generations`` (generations.csv as a Table),
    ``best`` and ``mean`` (the last generation's genomes as dicts), ``stopped`` (a callback
    ended it; resume=True goes on)."""

    def __init__(self, out, raw):
        self.out = out
        self.generation = raw["generation"]
        self.stopped = raw["stopped"]
        self.wall_s = raw["wall_s"]
        self.generations = _read_csv(os.path.join(out, "generations.csv"))
        self.best = _genome_file(os.path.join(out, "best.yaml"))
        self.mean = _genome_file(os.path.join(out, "mean.yaml"))

    def __repr__(self):
        g = self.generations
        return "Evolution(%r: %d generations, last mean %.4g, best %.4g per evaluation%s)" % (
            self.out, len(g), g["mean_per_eval"][-1], g["best_per_eval"][-1],
            ", stopped" if self.stopped else "")


def _genome_file(path):
    """The parameters of a parameter file formica wrote (name: value lines, comments)."""
    values = {}
    with open(path) as f:
        for line in f:
            line = line.split("#", 1)[0].strip()
            if ":" not in line:
                continue
            k, v = (x.strip() for x in line.split(":", 1))
            if k != "controller":
                values[k] = float(v)
    return values


@_exclusive
def evolve(world, out, population=100, generations=100, evaluations=8, optimizer="ga", seed=1, threads=0, set=None,
           crossover_rate=0.10, mutation_rate=0.10, mutation_sd=0.05, sigma0=0.3, initial=None, resume=False,
           max_failed=0.0, callback=None):
    """``formica evolve`` into the folder ``out`` (resumable with resume=True, as the CLI).

    callback(g), if given, is called after each generation (its checkpoint written) with a
    dict: generation, generations, row (the generations.csv row by column), best_genome and
    mean_genome (dicts), evaluations_per_s, seconds_left. Returning False stops the run there;
    an exception stops it and is raised again. Returns an Evolution.
    """
    file, sets = _world_args(world, set)
    out = _path("out", out)
    population = _whole("population", population, 2, 1000000)
    generations = _whole("generations", generations, 1, 1000000)
    evaluations = _whole("evaluations", evaluations, 1, 100000)
    seed = _whole("seed", seed, 0, 2**64 - 1)
    threads = _whole("threads", threads, 0, 4096)
    if optimizer not in ("ga", "cmaes"):
        raise ValueError("optimizer must be 'ga' or 'cmaes' (got %r)" % (optimizer,))
    for name, v in (("crossover_rate", crossover_rate), ("mutation_rate", mutation_rate)):
        _fraction(name, v)
    if callback is not None and not callable(callback):
        raise TypeError("callback must be callable, not %s" % type(callback).__name__)
    initial = [_path("initial", p) for p in (initial or [])]
    argv = _argv("evolve", [("world", file), ("population", population), ("generations", generations),
                            ("evaluations", evaluations), ("optimizer", optimizer), ("seed", seed),
                            ("threads", threads), ("set", sets), ("initial", initial), ("out", out),
                            ("resume", bool(resume)), ("max-failed", max_failed or None)])
    raw = _formica._evolve(file, sets, out, population, generations, evaluations, optimizer, seed, threads,
                           float(crossover_rate), float(mutation_rate), float(mutation_sd), float(sigma0), initial,
                           bool(resume), _fraction("max_failed", max_failed), callback, argv)
    return Evolution(out, raw)


# ---------------------------------------------------------------------------
# compare
# ---------------------------------------------------------------------------

class Comparison:
    """compare's tables (docs/reality-gap.md): ``results`` (one row per parameter set, world and
    replicate), ``summary``, ``paired`` (each world against the first), ``paired_params``
    (each parameter set against the first, where there are several), ``emergent`` (dict)."""

    def __init__(self, out):
        self.out = out
        self.results = _read_csv(os.path.join(out, "results.csv"))
        self.summary = _read_csv(os.path.join(out, "summary.csv"))
        self.paired = _read_csv(os.path.join(out, "paired.csv"))
        p = os.path.join(out, "paired_params.csv")
        self.paired_params = _read_csv(p) if os.path.exists(p) else None
        e = os.path.join(out, "emergent.json")
        self.emergent = json.load(open(e)) if os.path.exists(e) else None

    def __repr__(self):
        return "Comparison(%r: %d rows of results)" % (self.out, len(self.results))


@_exclusive
def compare(params, worlds, replicates=30, seed=1, threads=0, set=None, out=None, figures=False, max_failed=0.0):
    """``formica compare``: parameter sets in worlds on paired layouts. params and worlds are
    lists of paths or shipped names (a single one may be given bare). out: the folder for its
    files (default: a new temporary folder, kept, named by Comparison.out)."""
    params = [params] if isinstance(params, (str, os.PathLike)) else list(params)
    worlds = [worlds] if isinstance(worlds, (str, os.PathLike)) else list(worlds)
    params = [_path("params", p) for p in params]
    worlds = [_path("worlds", w) for w in worlds]
    sets = _sets(set)
    replicates = _whole("replicates", replicates, 2, 100000000)
    seed = _whole("seed", seed, 0, 2**64 - 1)
    threads = _whole("threads", threads, 0, 4096)
    out = tempfile.mkdtemp(prefix="formica-compare-") if out is None else _path("out", out)
    argv = _argv("compare", [("params", params), ("worlds", ",".join(worlds)), ("replicates", replicates),
                             ("seed", seed), ("threads", threads), ("set", sets), ("out", out),
                             ("no-figures", not figures), ("max-failed", max_failed or None)])
    _formica._compare(params, worlds, sets, replicates, seed, threads, out, bool(figures),
                      _fraction("max_failed", max_failed), argv)
    return Comparison(out)


# ---------------------------------------------------------------------------
# Traces
# ---------------------------------------------------------------------------

class Trace:
    """A trace folder (evaluate's trace=, docs/traces.md) as tables: ``samples`` (one row per
    robot per sample: t_s, robot, true and estimated pose, target, mode, trip, carrying,
    state), ``events`` and ``tags``; ``header`` is trace.json."""

    def __init__(self, raw):
        self.header = json.loads(raw["header_json"])
        self.robots, n, period = raw["robots"], raw["samples"], raw["sample_period_s"]
        self.sample_period_s = period
        names = lambda key, idx: np.asarray(raw[key], dtype=object)[idx] if len(raw[key]) else np.asarray(
            [""] * len(idx), dtype=object)
        cols = {"t_s": np.repeat(np.arange(n) * period, self.robots), "robot": np.tile(np.arange(self.robots), n)}
        for k in ("x", "y", "yaw", "x_est", "y_est", "yaw_est", "target_x", "target_y"):
            cols[k] = raw[k]
        cols["mode"] = names("modes", raw["mode"])
        cols["trip"] = names("trips", raw["trip"])
        cols["state"] = names("states", raw["state"])
        cols["carrying"] = raw["carrying"].astype(bool)
        self.samples = Table(cols)
        self.events = Table(raw["events"])
        self.tags = Table(raw["tags"])

    def __repr__(self):
        return "Trace(%d robots, %d samples each, %d events, %d tags)" % (
            self.robots, len(self.samples) // max(self.robots, 1), len(self.events), len(self.tags))


@_exclusive
def read_trace(path):
    """Reads a trace folder (one replicate-K folder of evaluate's trace=) into a Trace."""
    return Trace(_formica._read_trace(_path("trace", path)))


# ---------------------------------------------------------------------------
# Controllers written in Python
# ---------------------------------------------------------------------------

class Parameter:
    """An evolvable parameter of a Python controller; the GA draws its first value from
    U(low, high), or from an exponential of rate ``rate`` (Parameter.exponential)."""

    def __init__(self, name, low, high, unit="", description="", symbol=""):
        self.name, self.unit, self.description, self.symbol = name, unit, description, symbol or name
        self.initial = ("uniform", float(low), float(high))

    @classmethod
    def exponential(cls, name, rate, unit="", description="", symbol=""):
        p = cls(name, 0, 1, unit, description, symbol)
        p.initial = ("exponential", float(rate))
        return p

    def __repr__(self):
        return "Parameter(%r, %s)" % (self.name, self.initial)


class Trip:
    """A trip out of the nest: kind "uninformed", "pheromone" or "site_fidelity", a target
    (x, y) in metres, and how its travel may be given up: None (give_up_travel is asked
    before each travel step), "never", or a chance per travel step drawn from ``rng``."""

    __slots__ = ("kind", "target", "give_up", "rng")

    def __init__(self, kind, target, give_up=None, rng=None):
        self.kind, self.target, self.give_up, self.rng = kind, target, give_up, rng

    def __repr__(self):
        return "Trip(%r, %r, give_up=%r)" % (self.kind, self.target, self.give_up)


class SearchAction:
    """One search step's decision: give up (return to the nest), or turn by ``turn_rad``
    (None: no turn; CCW positive) and, unless move=False, step."""

    __slots__ = ("give_up", "turn_rad", "move")

    def __init__(self, give_up=False, turn_rad=None, move=True):
        self.give_up, self.turn_rad, self.move = give_up, turn_rad, move

    def __repr__(self):
        return "SearchAction(give_up=%r, turn_rad=%r, move=%r)" % (self.give_up, self.turn_rad, self.move)


class Controller:
    """A team's decisions for one evaluation, written in Python (docs/python.md).

    Subclass it, set ``id`` (and ``parameters``, a list of Parameter), register the class
    with register_controller, and name the id in a world (robots.controller, or
    set={"robots.controller": id}). Each evaluation makes one instance,
    ``cls(params, context)``: params is a dict {name: value}; context (formica.Context) has
    robots, the arena, seed and rng(robot), each robot's own formica stream. The methods
    are the decisions a C++ plug-in makes (src/core/plugin.h); each gets the robot's index
    and a formica.Observation. Keep state on the instance and draw only from context.rng
    streams: results are then the same for any thread count.
    """

    id = None
    description = ""
    parameters = []
    private_search = False  # True: search_step reads and changes only this robot's state

    def __init__(self, params, context):
        self.params = params
        self.context = context

    def begin(self, robot, obs):
        """The first trip (the robot is at the nest); default: search from where it stands."""
        return Trip("uninformed", obs.position)

    def give_up_travel(self, robot, obs):
        """A travel step is due: True gives it up and starts an uninformed search there."""
        return False

    def travel_gave_up(self, robot, obs):
        """A trip with a give_up chance was given up by the world's draw."""

    def arrived(self, robot, obs):
        """The robot reached its trip's target and begins searching."""

    def search_step(self, robot, obs):
        """A search step is due: return a SearchAction."""
        raise NotImplementedError("%s.search_step is not written" % type(self).__name__)

    def picked_up(self, robot, obs, neighbours):
        """The robot picked up a resource; `neighbours` it detected around it."""

    def at_nest(self, robot, obs, visit):
        """The robot is at the nest (visit: formica.NestVisit): its next trip."""
        return Trip("uninformed", obs.position)

    def metrics(self):
        """Per-evaluation figures {name: number}, reported with the result."""
        return {}

    def trace_state(self, robot):
        """For traces: the robot's state in a few words ("" for none)."""
        return ""


@_exclusive
def register_controller(cls):
    """Registers a Controller subclass under its ``id`` (usable as a class decorator).
    Registering a class again under the same id replaces it, if its parameters are the same."""
    if not isinstance(cls, type) or not issubclass(cls, Controller):
        raise TypeError("register_controller takes a subclass of formica.Controller, not %r" % (cls,))
    _formica._register_controller(cls)
    return cls
