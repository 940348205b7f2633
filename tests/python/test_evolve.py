"""formica.evolve and formica.compare against the command line: the same files, a callback
that stops a run, and a resume that makes the uninterrupted run's table."""
import filecmp

import pytest

import formica
from conftest import world

GRID = world("paper-grid.yaml")
SMALL = dict(population=6, generations=3, evaluations=2, seed=11)


def test_evolve_writes_the_cli_s_table(cli, tmp_path):
    code, _, err = cli("evolve", "--world", GRID, "--population", 6, "--generations", 3, "--evaluations", 2,
                       "--seed", 11, "--out", tmp_path / "cli")
    assert code == 0, err
    e = formica.evolve(GRID, tmp_path / "py", **SMALL)
    for f in ("generations.csv", "best.yaml", "mean.yaml", "checkpoint"):
        assert filecmp.cmp(tmp_path / "cli" / f, tmp_path / "py" / f, shallow=False), f
    assert len(e.generations) == 3 and not e.stopped
    assert e.mean.keys() == set(formica.load_world(GRID).parameters)
    assert e.generations["mean_per_eval"][-1] > 0


def test_a_callback_sees_each_generation_and_can_stop_then_resume_completes(tmp_path):
    formica.evolve(GRID, tmp_path / "whole", **SMALL)
    seen = []

    def stop_after_two(g):
        seen.append(g)
        return g["generation"] < 2

    e = formica.evolve(GRID, tmp_path / "cut", callback=stop_after_two, **SMALL)
    assert e.stopped and len(e.generations) == 2
    assert [g["generation"] for g in seen] == [1, 2]
    assert seen[0]["row"]["generation"] == 1 and seen[0]["generations"] == 3
    assert set(seen[0]["mean_genome"]) == set(formica.load_world(GRID).parameters)
    assert seen[1]["row"]["mean_per_eval"] == e.generations["mean_per_eval"][1]
    done = formica.evolve(GRID, tmp_path / "cut", resume=True, **SMALL)
    assert not done.stopped and len(done.generations) == 3
    assert filecmp.cmp(tmp_path / "whole" / "generations.csv", tmp_path / "cut" / "generations.csv", shallow=False)


def test_an_exception_in_the_callback_stops_the_run_and_is_raised(tmp_path):
    def boom(g):
        raise ZeroDivisionError("from the callback")

    with pytest.raises(ZeroDivisionError, match="from the callback"):
        formica.evolve(GRID, tmp_path / "e", callback=boom, **SMALL)
    assert (tmp_path / "e" / "checkpoint").exists()  # generation 1 was saved: resumable
    with pytest.raises(formica.ConfigError, match="pass --resume"):
        formica.evolve(GRID, tmp_path / "e", **SMALL)
    assert len(formica.evolve(GRID, tmp_path / "e", resume=True, **SMALL).generations) == 3


def test_evolve_refuses_bad_options(tmp_path):
    with pytest.raises(ValueError, match="optimizer must be"):
        formica.evolve(GRID, tmp_path / "x", optimizer="sgd")
    with pytest.raises(TypeError, match="callback must be callable"):
        formica.evolve(GRID, tmp_path / "x", callback=3, **SMALL)
    with pytest.raises(ValueError, match="population must be in"):
        formica.evolve(GRID, tmp_path / "x", population=1)


def test_compare_writes_the_cli_s_results(cli, tmp_path):
    params = [world("params/paper-evolved.yaml"), world("params/example.yaml")]
    code, _, err = cli("compare", "--params", params[0], "--params", params[1], "--worlds", GRID, "--replicates", 6,
                       "--seed", 3, "--no-figures", "--out", tmp_path / "cli")
    assert code == 0, err
    c = formica.compare(params, GRID, replicates=6, seed=3, out=tmp_path / "py")
    for f in ("results.csv", "summary.csv", "paired_params.csv"):
        assert filecmp.cmp(tmp_path / "cli" / f, tmp_path / "py" / f, shallow=False), f
    assert len(c.results) == 12
    assert len(c.paired_params) == 1
    assert c.summary["mean"][0] == pytest.approx(c.results["collected"][:6].mean(), rel=0, abs=1e-9)


def test_a_call_inside_the_callback_keeps_the_run_s_folder_locked(cli, tmp_path):
    seen = []

    def evaluate_best(g):
        r = formica.evaluate(GRID, g["best_genome"], replicates=2, seed=99, out=tmp_path / ("inner%d" % g["generation"]))
        # The evolve run still holds its folder: another formica is refused it.
        code, _, err = cli("evolve", "--world", GRID, "--generations", 1, "--out", tmp_path / "outer", "--resume")
        seen.append((r.mean, code, err))

    formica.evolve(GRID, tmp_path / "outer", callback=evaluate_best, **SMALL)
    assert len(seen) == 3
    for mean, code, err in seen:
        assert mean > 0
        assert code == 2 and "another formica run is writing in this folder" in err
    assert (tmp_path / "inner3" / "evaluations.csv").exists()
