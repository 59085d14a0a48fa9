"""The screening example (examples/screening.py) on a two-process LocalCluster: one row per
building, ranked by margin, each row the run of its scenario."""

import importlib.util
import pathlib

import pytest

import crossvib

EXAMPLES = pathlib.Path(__file__).resolve().parents[1] / "examples"


def _screening():
    spec = importlib.util.spec_from_file_location("screening", EXAMPLES / "screening.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_screening_example_ranks_every_building(dask_client):
    pytest.importorskip("pandas")
    screening = _screening()
    rows = screening.read_inventory(EXAMPLES / "inventory.csv")
    table = screening.screen(rows, dask_client)
    assert sorted(table["building"]) == sorted(r["building"] for r in rows)
    margins = list(table["margin_db"])
    assert margins == sorted(margins)
    # Every row is its own scenario's run: value, limit, verdict and margin of the FTA criterion.
    for row in rows[:2] + rows[-1:]:
        c = next(c for c in crossvib.run(screening.scenario(row)).assessment["criteria"] if c["metric"] == screening.METRIC)
        got = table[table["building"] == row["building"]].iloc[0]
        assert (got["value"], got["limit"], got["verdict"], got["margin_db"]) == (c["value"], c["limit"], c["verdict"], c["margin"])
        assert got["value"] - got["limit"] == pytest.approx(-got["margin_db"], abs=1e-9)
    # The inventory's speed, traffic, soil and distance reach the scenario.
    s = screening.scenario(rows[2])
    assert s["speed"] == pytest.approx(100 / 3.6) and s["receiver"]["distance"] == 12.0
    assert s["soil"] == crossvib.preset("soil-soft")["soil"] and s["assessment"]["passages_night"] == 8.0
