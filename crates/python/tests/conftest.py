"""Shared fixtures: the `crossvib` CLI that every Python result is compared with.

CROSSVIB_CLI names the binary (the Makefile's test-python sets it); otherwise
$CARGO_TARGET_DIR or the repository's target/ holds release/crossvib.
"""

import json
import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[3]


def _cli_path() -> pathlib.Path:
    if os.environ.get("CROSSVIB_CLI"):
        return pathlib.Path(os.environ["CROSSVIB_CLI"])
    target = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
    return target / "release" / "crossvib"


@pytest.fixture(scope="session")
def cli():
    path = _cli_path()
    assert path.is_file(), f"{path}: no crossvib CLI (cargo build --release -p crossvib-cli, or set CROSSVIB_CLI)"

    def call(*args, stdin=None, code=0):
        p = subprocess.run([str(path), *args], input=stdin, capture_output=True, text=True)
        assert p.returncode == code, f"crossvib {' '.join(args)}: exit {p.returncode}: {p.stderr}"
        return p

    return call


def without_timings(d):
    """A Results dict without what differs between two runs of the same scenario: wall times."""
    d = dict(d)
    d.pop("timing_ms")
    return d


@pytest.fixture(scope="session")
def dask_client():
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        with distributed.Client(cluster) as client:
            yield client
