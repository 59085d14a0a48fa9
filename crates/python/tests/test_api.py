"""The package against the CLI: the same scenarios, results, refusals and assessments."""

import json
import pickle
import threading

import numpy as np
import pytest

import crossvib
from conftest import without_timings


def test_defaults_presets_and_preset_equal_the_cli(cli):
    assert crossvib.defaults() == json.loads(cli("defaults").stdout)
    lines = cli("presets").stdout.splitlines()
    assert crossvib.presets() == [l for l in lines if not l.startswith("building:")]
    # The building presets: the CLI's `building:KEY  description` lines, and the CLI's own building.
    buildings = crossvib.building_presets()
    assert [f"building:{k}  {v['description']}" for k, v in buildings.items()] == [l for l in lines if l.startswith("building:")]
    for k, v in buildings.items():
        ran = json.loads(cli("run", "--building", k).stdout)
        assert ran["scenario"]["receiver"]["building"] == v["building"], k
    assert crossvib.preset("soil-soft") == json.loads(cli("preset", "soil-soft").stdout)


def test_run_to_dict_equals_the_cli_run_json(cli, tmp_path):
    for name, scenario in [("reference", crossvib.defaults()), ("speed-160", crossvib.preset("speed-160"))]:
        f = tmp_path / f"{name}.json"
        f.write_text(json.dumps(scenario))
        expected = json.loads(cli("run", str(f)).stdout)
        got = crossvib.run(scenario).to_dict()
        assert without_timings(got) == without_timings(expected), name
        assert set(got["timing_ms"]) == set(expected["timing_ms"])


def test_a_partial_scenario_takes_the_defaults_like_a_scenario_file(cli):
    partial = {"speed": 30.0, "receiver": {"distance": 24.0}}
    expected = json.loads(cli("run", "-", stdin=json.dumps(partial)).stdout)
    assert without_timings(crossvib.run(partial).to_dict()) == without_timings(expected)


def test_arrays_are_the_json_numbers(cli):
    r = crossvib.run(crossvib.defaults())
    d = r.to_dict()
    g = d["ground"]
    for name in ("band_hz", "total_db", "quasi_static_db", "dynamic_db"):
        a = getattr(r, name)
        assert isinstance(a, np.ndarray) and a.dtype == float
        np.testing.assert_array_equal(a, np.array(g[name], dtype=float))
    h = r.time_history
    np.testing.assert_array_equal(h["t_s"], g["time_history"]["t_s"])
    np.testing.assert_array_equal(h["velocity_m_per_s"], g["time_history"]["velocity_m_per_s"])
    assert r.contact_force_n.shape == (len(d["contact"]["contact_names"]), len(d["contact"]["t_s"]))
    np.testing.assert_array_equal(r.contact_force_n[1], d["contact"]["force_n"][1])
    np.testing.assert_array_equal(r.contact_t_s, d["contact"]["t_s"])
    frame = pytest.importorskip("pandas") and r.bands_frame()
    assert list(frame.columns) == ["band_hz", "total_db", "quasi_static_db", "dynamic_db"]
    np.testing.assert_array_equal(frame["total_db"].to_numpy(), g["total_db"])
    assert r.key_numbers["peak_force_n"] == d["contact"]["peak_force_n"]


def test_validate_gives_the_cli_lines(cli, tmp_path):
    bad = {"speed": -1.0, "receiver": {"distance": 0.0}, "soil": [{"shear_wave_speed": -5.0}]}
    f = tmp_path / "bad.json"
    f.write_text(json.dumps(bad))
    expected = cli("validate", str(f), code=2).stderr.splitlines()
    assert len(expected) >= 2
    assert crossvib.validate(bad) == expected
    assert crossvib.validate(crossvib.defaults()) == []


def test_refusals_raise_scenario_error_with_path_reason_lines(cli, tmp_path):
    bad = {"speed": 500.0, "receiver": {"distanse": 3}}
    f = tmp_path / "bad.json"
    f.write_text(json.dumps(bad))
    expected = cli("run", str(f), code=2).stderr.splitlines()
    with pytest.raises(crossvib.ScenarioError) as e:
        crossvib.run(bad)
    assert isinstance(e.value, ValueError)
    assert e.value.lines == expected and str(e.value) == "\n".join(expected)
    unknown = cli("preset", "nope", code=2).stderr.splitlines()
    with pytest.raises(crossvib.ScenarioError) as e:
        crossvib.preset("nope")
    assert e.value.lines == unknown
    with pytest.raises(crossvib.ScenarioError) as e:
        crossvib.run({"speed": float("nan")})
    assert e.value.lines[0].startswith("scenario: ")
    with pytest.raises(crossvib.ScenarioError):
        crossvib.run(["not", "a", "scenario"])


def test_results_scenario_errors_and_studies_pickle():
    r = crossvib.run(crossvib.defaults())
    back = pickle.loads(pickle.dumps(r))
    assert back.to_dict() == r.to_dict()
    np.testing.assert_array_equal(back.total_db, r.total_db)
    e = pickle.loads(pickle.dumps(crossvib.ScenarioError(["speed: too fast", "soil[0]: soft"])))
    assert e.lines == ["speed: too fast", "soil[0]: soft"]
    from crossvib.study import Study

    s = Study.checked(crossvib.defaults(), {"speed": "uniform:20:24"}, 4, seed=1)
    t = pickle.loads(pickle.dumps(s))
    assert (t, t.study_json, t.runs, t.plan) == (s, s.study_json, s.runs, s.plan)


def test_unreadable_results_and_unknown_parts_are_refused():
    with pytest.raises(ValueError, match="not a readable Results JSON"):
        crossvib.Results.from_json('{"schema": "crossvib-results/1"}')
    with pytest.raises(ValueError, match="bogus: not a part of the Results"):
        crossvib.run(crossvib.defaults()).section("bogus")


def test_assess_equals_the_cli_assess_json(cli, tmp_path):
    r = crossvib.run(crossvib.defaults())
    f = tmp_path / "results.json"
    f.write_text(r.to_json())
    expected = json.loads(cli("assess", "--json", str(f)).stdout)
    assert crossvib.assess(r) == expected
    assert r.assessment == expected
    frame = r.criteria_frame()
    assert list(frame["margin"]) == [c["margin"] for c in expected["criteria"]]


def test_sweep_runs_each_value_as_a_run_would(cli):
    runs = crossvib.sweep(crossvib.defaults(), "speed", [20.0, 25.0])
    assert [r.scenario["speed"] for r in runs] == [20.0, 25.0]
    alone = crossvib.run(dict(crossvib.defaults(), speed=25.0)).to_dict()
    second = runs[1].to_dict()
    assert second["cached"], "the second run of a speed sweep reuses the first's stages"
    for d in (second, alone):
        d.pop("timing_ms"), d.pop("cached")
    assert second == alone
    with pytest.raises(crossvib.ScenarioError) as e:
        crossvib.sweep(crossvib.defaults(), "speed", [20.0, "fast"])
    assert e.value.lines == ["speed=fast: speed: `fast` is not a number"]


def test_run_many_on_threads_equals_single_runs():
    scenarios = [crossvib.defaults(), dict(crossvib.defaults(), speed=30.0), crossvib.preset("trailing")]
    many = crossvib.run_many(scenarios, threads=2)

    def fresh(d):  # which stages a thread's chain served from its cache depends on the split
        d = without_timings(d)
        d.pop("cached")
        return d

    assert [fresh(r.to_dict()) for r in many] == [fresh(crossvib.run(s).to_dict()) for s in scenarios]
    with pytest.raises(crossvib.ScenarioError) as e:
        crossvib.run_many([crossvib.defaults(), {"speed": -1}])
    assert e.value.lines == ["[1].speed: must be in (0, 120] m/s (got -1)"]


def test_the_interpreter_lock_is_released_while_the_chain_runs():
    ticks = 0
    done = threading.Event()
    t = threading.Thread(target=lambda: (crossvib.run(crossvib.defaults()), done.set()))
    t.start()
    while not done.is_set():
        ticks += 1
    t.join()
    # Holding the lock for the whole run (~0.2 s) would leave this loop a handful of turns.
    assert ticks > 10_000, ticks


def test_map_equals_the_cli_map_json(cli, tmp_path):
    f = tmp_path / "s.json"
    f.write_text(json.dumps(crossvib.defaults()))
    args = ["map", str(f), "--x", "-10:10:3", "--y", "8:32:3log", "--band", "63", "--limit", "80", "--metric", "fta_lv_max_vdb"]
    expected = json.loads(cli(*args).stdout)
    # The CLI's grid (its log spacing puts −16 m at −15.999999999999998), both sides as given.
    m = crossvib.map(crossvib.defaults(), x=np.array(expected["x_m"]), y=expected["y_m"], band=63, limit=80, metric="fta_lv_max_vdb")
    got = m.to_dict()
    assert without_timings(got) == without_timings(expected)
    assert m["levels_db"].shape == (len(got["y_m"]), len(got["x_m"]))
    np.testing.assert_array_equal(m["levels_db"], np.array(expected["levels_db"]))
    with pytest.raises(crossvib.ScenarioError) as e:
        crossvib.map(crossvib.defaults(), x=[0.0], y=[16.0], band=7000)
    assert e.value.lines[0].startswith("--band: no one-third-octave band at 7000 Hz")
    expected = cli("map", str(f), "--y", "0.5:1:2", code=2).stderr.splitlines()
    with pytest.raises(crossvib.ScenarioError) as e:
        crossvib.map(crossvib.defaults(), y=[0.5, 1.0])
    assert e.value.lines == expected
    assert pickle.loads(pickle.dumps(m)).to_dict() == got


def test_mitigate_equals_the_cli_mitigate_json(cli, tmp_path):
    f = tmp_path / "s.json"
    f.write_text(json.dumps(crossvib.defaults()))
    expected = json.loads(cli("mitigate", str(f), "--measure", "soft_rail_pads", "--measure", "vehicle.wheelset_mass=1600", "--rank-by", "din4150_kb_fmax").stdout)
    got = crossvib.mitigate(crossvib.defaults(), ["soft_rail_pads", {"vehicle.wheelset_mass": 1600}], rank_by="din4150_kb_fmax")
    assert got == expected
    assert [m["name"] for m in got["measures"]] == ["soft_rail_pads", "vehicle.wheelset_mass=1600"]
    keys = [p["key"] for p in crossvib.measure_presets()]
    assert keys == [line.split("\t")[0] for line in cli("mitigate", "--list").stdout.splitlines()]
    # Refusals name the measure as the CLI does, before anything runs.
    expected = cli("mitigate", str(f), "--measure", "track.nope=1", "--measure", "soft_usp", code=2).stderr.splitlines()
    with pytest.raises(crossvib.ScenarioError) as e:
        crossvib.mitigate(crossvib.defaults(), ["track.nope=1", "soft_usp"])
    assert e.value.lines == expected
    with pytest.raises(crossvib.ScenarioError) as e:
        crossvib.mitigate(crossvib.defaults(), ["soft_usp"], mode="slow")
    assert e.value.lines == ["--mode: `slow` is neither fast nor full"]
    with pytest.raises(crossvib.ScenarioError) as e:
        crossvib.mitigate(crossvib.defaults(), [])
    assert e.value.lines[0].startswith("--measure: name at least one measure")


def test_uncertainty_is_the_study_function():
    import crossvib.study

    assert crossvib.uncertainty is crossvib.study.uncertainty


def test_hostile_inputs_are_refused_never_crash():
    """Each bad input raises a ValueError (ScenarioError where it is the user's input)."""
    import crossvib.study as study

    cases = [
        lambda: crossvib.run({"soil": "x"}),
        lambda: crossvib.run('{"speed": 1e999}'),
        lambda: crossvib.run("not json"),
        lambda: crossvib.run({"numerics": {"ground": {"min_band": 0}}}),
        lambda: crossvib.sweep(crossvib.defaults(), "speed", []),
        lambda: crossvib.sweep(crossvib.defaults(), "no.such.field", [1]),
        lambda: crossvib.map(crossvib.defaults(), x=[float("nan")], y=[16.0]),
        lambda: crossvib.map(crossvib.defaults(), x=[0.0], y=[16.0, float("inf")]),
        lambda: crossvib.map(crossvib.defaults(), x=[0.0], y=[16.0], limit=float("nan")),
        lambda: crossvib.map(crossvib.defaults(), x=np.zeros(10_000), y=np.linspace(3, 90, 10_000)),
        lambda: crossvib.map(crossvib.defaults(), metric="no_such_metric", x=[0.0], y=[16.0]),
        lambda: crossvib.Results.from_json("[]"),
        lambda: study.uncertainty(crossvib.defaults(), {"speed": "uniform:20:24"}, 4, seed=2**64),
        lambda: study.uncertainty(crossvib.defaults(), {"speed": "uniform:20:24"}, 10**9),
        lambda: study.run_many([crossvib.defaults()], client=object(), chunk=0),
        lambda: crossvib._crossvib.study_samples(crossvib._crossvib.defaults(), "{}", 0, 1, 1),
    ]
    for i, case in enumerate(cases):
        with pytest.raises(ValueError) as e:
            case()
        assert str(e.value), i
