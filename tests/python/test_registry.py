"""The registry from Python: what `formica plugins` lists."""
import formica


def test_controllers_engines_layouts_and_keys():
    ids = {c["id"]: c for c in formica.controllers()}
    assert {"formica.cpfa", "formica.random_walk"} <= set(ids)
    cpfa = ids["formica.cpfa"]
    assert cpfa["origin"] == "built-in"
    assert "travel_give_up" in [p["name"] for p in cpfa["parameters"]]
    assert all(p["unit"] is not None for p in cpfa["parameters"])
    assert {"grid", "physics"} <= {e["id"] for e in formica.engines()}
    assert "power_law" in "".join(l["id"] for l in formica.layouts())
    keys = {(k["owner"], k["name"]) for k in formica.world_keys()}
    assert ("world", "evaluation.duration_s") in keys
    assert any(owner == "engine physics" for owner, _ in keys)
    assert formica.libraries() == []


def test_a_library_that_is_not_a_plugin_is_refused(tmp_path):
    bad = tmp_path / "libnot.so"
    bad.write_text("not a library")
    try:
        formica.load_plugin(str(bad))
    except formica.ConfigError as e:
        assert str(bad) in str(e)
    else:
        raise AssertionError("a text file loaded as a plug-in")


def test_version_and_data_dir():
    assert formica.__version__
    assert formica.data_dir().endswith("share/formica")
