"""Studies against `crossvib uncertainty`: on threads and on a two-process Dask LocalCluster the
same JSON for the same seed, also when a worker dies mid-study; run_many on Dask."""

import json
import os
import time

import pytest

import crossvib
import crossvib.study as study
from conftest import without_timings

VARY = {"wheel.lateral_offset": "uniform:-0.002:0.002", "crossing.geometry.nose_tip_lowering": "normal:0.005:0.0003"}
SAMPLES, SEED, METHOD = 6, 3, "morris"


async def _die():
    os._exit(1)


@pytest.fixture(scope="module")
def cli_study(cli):
    args = ["uncertainty", "--samples", str(SAMPLES), "--seed", str(SEED), "--method", METHOD]
    for path, dist in VARY.items():
        args += ["--vary", f"{path}={dist}"]
    return cli(*args).stdout


def test_a_local_study_equals_the_cli_for_the_same_seed(cli_study):
    out = study.uncertainty(crossvib.defaults(), VARY, SAMPLES, seed=SEED, method=METHOD, threads=2)
    assert out.json_text == cli_study.strip()
    assert out.to_dict()["runs"] == SAMPLES and out.to_dict()["failed"] == 0
    frame = out.metrics_frame()
    assert list(frame["key"]) == [m["key"] for m in out.to_dict()["metrics"]]
    assert list(frame["p95"]) == [m["p95"] for m in out.to_dict()["metrics"]]
    assert list(out.criteria_frame()["p_not_met"]) == [c["p_not_met"] for c in out.to_dict()["criteria"]]
    import pickle

    assert pickle.loads(pickle.dumps(out)).json_text == out.json_text


def test_a_dask_study_equals_the_cli_for_the_same_seed(dask_client, cli_study):
    out = study.uncertainty(crossvib.defaults(), VARY, SAMPLES, seed=SEED, method=METHOD, client=dask_client, chunk=2, progress=True)
    assert out.json_text == cli_study.strip()


def test_a_killed_worker_loses_no_sample_and_counts_none_twice(dask_client, cli_study):
    from distributed import as_completed

    s = study.Study.checked(crossvib.defaults(), VARY, SAMPLES, SEED, METHOD)
    before = set(dask_client.scheduler_info()["workers"])
    futures = [dask_client.submit(study._run_chunk, s.scenario, s.study_json, a, b, key=f"kill-{s.key}-{a}", pure=True) for a, b in s.chunks(1)]
    # Once the first chunk is back, a worker that is running another one dies (os._exit).
    next(as_completed(futures))
    deadline = time.time() + 30
    victim = None
    while victim is None and time.time() < deadline:
        busy = [w for w, keys in dask_client.processing().items() if keys]
        victim = busy[0] if busy else None
    assert victim, "no worker was busy to kill"
    dask_client.run(_die, workers=[victim], wait=False)
    lines = [line for part in dask_client.gather(futures) for line in part]
    indices = sorted(json.loads(l)["index"] for l in lines)
    assert indices == list(range(s.runs))
    merged = crossvib._native(crossvib._crossvib.study_summarise, s.scenario, s.study_json, lines)
    assert merged == cli_study.strip()
    # The worker did die (the nanny starts a new one at another address).
    deadline = time.time() + 30
    while victim in dask_client.scheduler_info()["workers"] and time.time() < deadline:
        time.sleep(0.1)
    assert victim not in dask_client.scheduler_info()["workers"] and victim in before
    # The library refuses a merge with a run twice or missing.
    with pytest.raises(ValueError, match="each run must be there once"):
        crossvib._crossvib.study_summarise(s.scenario, s.study_json, lines + lines[:1])
    with pytest.raises(ValueError, match="each run must be there once"):
        crossvib._crossvib.study_summarise(s.scenario, s.study_json, lines[1:])


def test_study_refusals_carry_the_cli_lines(cli):
    expected = cli("uncertainty", "--vary", "receiver.distanse=uniform:8:16", "--samples", "4", code=2).stderr.splitlines()
    with pytest.raises(crossvib.ScenarioError) as e:
        study.uncertainty(crossvib.defaults(), {"receiver.distanse": "uniform:8:16"}, 4)
    assert e.value.lines == expected
    expected = cli("uncertainty", "--vary", "speed=uniform:20:24", "--samples", "3", "--method", "sobol", code=2).stderr.splitlines()
    with pytest.raises(crossvib.ScenarioError) as e:
        study.uncertainty(crossvib.defaults(), {"speed": "uniform:20:24"}, 3, method="sobol")
    assert e.value.lines == expected
    for vary, method, flag in [({"speed": "uniform:24:20"}, "auto", []), ({"speed": "gamma:1:2"}, "auto", []), ({"speed": "uniform:20:24"}, "fast", ["--method", "fast"])]:
        (path, dist), = vary.items()
        expected = cli("uncertainty", "--vary", f"{path}={dist}", "--samples", "4", *flag, code=2).stderr.splitlines()
        with pytest.raises(crossvib.ScenarioError) as e:
            study.uncertainty(crossvib.defaults(), vary, 4, method=method)
        assert e.value.lines == expected
    with pytest.raises(crossvib.ScenarioError, match="--samples"):
        study.uncertainty(crossvib.defaults(), {"speed": "uniform:20:24"}, -4)
    with pytest.raises(crossvib.ScenarioError, match="--vary"):
        study.uncertainty(crossvib.defaults(), {}, 4)


def test_run_many_on_dask_equals_local_runs(dask_client):
    scenarios = [crossvib.defaults(), dict(crossvib.defaults(), speed=30.0), crossvib.preset("soil-stiff")]
    on_dask = study.run_many(scenarios, client=dask_client, chunk=2)

    def fresh(d):
        d = without_timings(d)
        d.pop("cached")
        return d

    assert [fresh(r.to_dict()) for r in on_dask] == [fresh(crossvib.run(s).to_dict()) for s in scenarios]
    with pytest.raises(crossvib.ScenarioError) as e:
        study.run_many([{"speed": -1}], client=dask_client)
    assert e.value.lines == ["[0].speed: must be in (0, 120] m/s (got -1)"]
