"""formica.evaluate, load_world and read_trace against the command line: the same
numbers bit for bit, and the same errors."""
import csv
import filecmp
import json
import math
import os

import numpy as np
import pytest

import formica
from conftest import SOURCE, world

GRID = world("paper-grid.yaml")
PARAMS = world("params/paper-evolved.yaml")


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


def test_every_column_is_the_cli_s_bit_for_bit(cli, tmp_path):
    code, _, err = cli("evaluate", "--world", GRID, "--params", PARAMS, "--replicates", 40, "--seed", 7,
                       "--set", "errors.detection_miss_rate=0.2", "--out", tmp_path / "cli")
    assert code == 0, err
    r = formica.evaluate(GRID, PARAMS, replicates=40, seed=7, set={"errors.detection_miss_rate": 0.2},
                         out=tmp_path / "py")
    head, rows = read_csv(tmp_path / "cli" / "evaluations.csv")
    assert head == r.columns
    for j, name in enumerate(head):
        cells = [row[j] for row in rows]
        if name == "failure":
            assert list(r[name]) == cells
        elif name == "ok":
            assert list(r[name]) == [c == "1" for c in cells]
        elif name in ("replicate", "layout_seed", "behaviour_seed", "collected"):
            assert [int(v) for v in r[name]] == [int(c) for c in cells]
        else:  # metrics: formica writes doubles with 17 significant digits, so they read back exact
            assert [float(v) for v in r[name]] == [float(c) for c in cells], name
    # The file the Python call wrote is the command's, byte for byte.
    assert filecmp.cmp(tmp_path / "cli" / "evaluations.csv", tmp_path / "py" / "evaluations.csv", shallow=False)


def test_the_mean_is_the_one_the_cli_prints(cli):
    code, out, err = cli("evaluate", "--world", GRID, "--params", PARAMS, "--replicates", 100, "--seed", 1,
                         "--format", "json")
    assert code == 0, err
    r = formica.evaluate("paper-grid", "paper-evolved", replicates=100, seed=1)
    assert r.collected.mean() == json.loads(out)["mean"]
    assert r.mean == json.loads(out)["mean"]


def test_a_dict_of_parameters_runs_what_the_file_runs(tmp_path):
    from_file = formica.evaluate(GRID, PARAMS, replicates=5, seed=3)
    values = formica.load_params("paper-evolved", GRID)
    assert list(values) == formica.load_world(GRID).parameters
    from_dict = formica.evaluate(GRID, values, replicates=5, seed=3, out=tmp_path / "d")
    assert list(from_dict.collected) == list(from_file.collected)
    manifest = json.load(open(tmp_path / "d" / "manifest.json"))
    assert manifest["params"] == values  # the values themselves: no file to hash
    from_list = formica.evaluate(GRID, list(values.values()), replicates=5, seed=3)
    assert list(from_list.collected) == list(from_file.collected)
    with pytest.raises(formica.ConfigError, match="formica.random_walk"):
        formica.load_params("random-walk", GRID)


def test_threads_do_not_change_results():
    one = formica.evaluate(GRID, PARAMS, replicates=12, seed=5, threads=1)
    two = formica.evaluate(GRID, PARAMS, replicates=12, seed=5, threads=2)
    assert list(one.collected) == list(two.collected)
    assert np.array_equal(one["search_steps"], two["search_steps"])


def test_physics_emergent_errors_are_the_cli_s(cli):
    sets = ["evaluation.duration_s=60"]
    code, out, err = cli("evaluate", "--world", world("paper-physics.yaml"), "--params", PARAMS, "--replicates", 2,
                         "--seed", 2, "--set", sets[0], "--format", "json")
    assert code == 0, err
    r = formica.evaluate(world("paper-physics.yaml"), PARAMS, replicates=2, seed=2, set=sets)
    assert r.engine == "physics"
    assert r.emergent == json.loads(out)["emergent"]


def test_load_world_reads_what_it_runs():
    w = formica.load_world("iant")
    assert w.engine == "physics" and w.controller == "formica.cpfa"
    assert w.file.endswith("worlds/iant.yaml")
    assert "travel_give_up" in w.parameters
    g = formica.load_world(GRID, set={"robots.count": 3})
    assert g.robots == 3


def test_a_bad_key_raises_the_cli_s_message(cli):
    code, _, err = cli("evaluate", "--world", GRID, "--params", PARAMS, "--set", "errors.detection_miss_rate=2")
    assert code == 2
    with pytest.raises(formica.ConfigError) as e:
        formica.evaluate(GRID, PARAMS, set={"errors.detection_miss_rate": 2})
    assert str(e.value) == err.strip()
    assert isinstance(e.value, ValueError)
    with pytest.raises(formica.ConfigError, match="no_such_key"):
        formica.load_world(GRID, set={"errors.no_such_key": 1})


@pytest.mark.parametrize("params,message", [
    ({"no_such": 1.0}, "no_such: is not a parameter of controller 'formica.cpfa'"),
    ({}, "missing"),
    ([0.1, 0.2], "2 values for controller 'formica.cpfa'"),
])
def test_bad_parameters_raise_naming_them(params, message):
    with pytest.raises(formica.ConfigError, match=message):
        formica.evaluate(GRID, params, replicates=1)


def test_nan_and_wrong_types_raise():
    good = formica.load_params(PARAMS, GRID)
    name = next(iter(good))
    with pytest.raises(formica.ConfigError, match=name + ": must be finite and >= 0 \\(got nan\\)"):
        formica.evaluate(GRID, {**good, name: math.nan}, replicates=1)
    with pytest.raises(formica.ConfigError, match=name + ": is str, not a number"):
        formica.evaluate(GRID, {**good, name: "0.1"}, replicates=1)
    with pytest.raises(TypeError, match="replicates must be a whole number"):
        formica.evaluate(GRID, PARAMS, replicates=2.5)
    with pytest.raises(TypeError, match="replicates must be a whole number, not bool"):
        formica.evaluate(GRID, PARAMS, replicates=True)
    with pytest.raises(ValueError, match="replicates must be in"):
        formica.evaluate(GRID, PARAMS, replicates=0)
    with pytest.raises(ValueError, match="seed must be in"):
        formica.evaluate(GRID, PARAMS, seed=-1)
    with pytest.raises(TypeError, match="set\\['robots.count'\\]: a dict cannot be"):
        formica.evaluate(GRID, PARAMS, set={"robots.count": {}})
    with pytest.raises(formica.ConfigError, match="params"):
        formica.evaluate(GRID, "no-such-params")


def test_a_trace_is_the_cli_s_and_reads_as_tables(cli, tmp_path):
    code, _, err = cli("evaluate", "--world", GRID, "--params", PARAMS, "--replicates", 3, "--seed", 4,
                       "--trace", tmp_path / "cli", "--trace-replicates", "1")
    assert code == 0, err
    formica.evaluate(GRID, PARAMS, replicates=3, seed=4, trace=tmp_path / "py", trace_replicates="1")
    for f in ("robots.csv.gz", "events.csv.gz", "tags.csv"):
        a, b = tmp_path / "cli" / "replicate-1" / f, tmp_path / "py" / "replicate-1" / f
        if a.exists():
            assert filecmp.cmp(a, b, shallow=False), f
    t = formica.read_trace(tmp_path / "py" / "replicate-1")
    assert t.robots == 6
    assert len(t.samples) % 6 == 0 and len(t.samples) > 0
    assert set(t.samples["mode"]) <= {"travel", "search", "return", "count"}  # the grid's modes (docs/traces.md)
    assert np.all(np.diff(t.samples["t_s"][::6]) > 0)
    picks = t.events["kind"] == "pickup"
    collected = (t.tags["collected_s"] >= 0).sum()
    assert collected == t.header["run"]["collected"]
    assert picks.sum() >= collected
    with pytest.raises(formica.ConfigError, match="trace.json"):
        formica.read_trace(tmp_path)


def test_a_call_leaves_python_s_numeric_locale_as_it_found_it():
    import locale
    before = locale.setlocale(locale.LC_NUMERIC)
    try:
        locale.setlocale(locale.LC_NUMERIC, "C.UTF-8")
        r = formica.evaluate(GRID, PARAMS, replicates=2, seed=1)
        assert locale.setlocale(locale.LC_NUMERIC) == "C.UTF-8"  # restored after the call
        assert list(r.collected) == list(formica.evaluate(GRID, PARAMS, replicates=2, seed=1).collected)
    finally:
        locale.setlocale(locale.LC_NUMERIC, before)
