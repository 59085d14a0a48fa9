"""Studies on local threads or on any ``dask.distributed.Client`` (a LocalCluster, dask-jobqueue
on Slurm, Kubernetes).

:func:`uncertainty` is ``crossvib uncertainty``: the library checks the study and draws its design
(the same Latin hypercubes from the same seed on every machine); the runs are cut into chunks of
sample indices, each a Dask task keyed by the study and the chunk (pure: a task lost with its worker
is rerun by Dask and gives the same samples), and the samples are merged in index order by the
library's ``summarise`` (which refuses a run missing or counted twice). The output equals the CLI's
JSON for the same seed. :func:`run_many` runs many scenarios the same way.
"""

from __future__ import annotations

import hashlib
import json
import math
from dataclasses import dataclass, field
from typing import Any, Dict, Iterable, List, Mapping, Optional, Sequence, Tuple

from . import Results, ScenarioLike, ScenarioError, _crossvib, _frame, _native, _text, _threads

__all__ = ["Study", "UncertaintyResult", "uncertainty", "run_many"]


@dataclass(frozen=True)
class Study:
    """What to vary (``{PATH: DIST}`` as ``crossvib uncertainty --vary PATH=DIST`` takes them),
    how many runs, from which seed, and how to sample and rank (``auto|lhs|sobol|morris``)."""

    scenario: str
    vary: Tuple[Tuple[str, str], ...]
    samples: int
    seed: int = 0
    method: str = "auto"
    #: Filled by :meth:`checked`: the library's study JSON, plan and run count.
    study_json: str = field(default="", compare=False)
    plan: Dict[str, Any] = field(default_factory=dict, compare=False, hash=False)
    runs: int = field(default=0, compare=False)

    @classmethod
    def checked(cls, scenario: ScenarioLike, vary: Mapping[str, str], samples: int, seed: int = 0, method: str = "auto") -> "Study":
        """The study checked as the CLI checks its arguments; a refusal raises
        :class:`crossvib.ScenarioError` with the CLI's ``flag: reason`` / ``path: reason`` lines."""
        text = _text(scenario)
        # The range of each is the library's to check; these are what cannot cross as integers.
        if not isinstance(samples, int) or isinstance(samples, bool) or samples < 0:
            raise ScenarioError([f"--samples: `{samples!r}` is not a whole number"])
        if not isinstance(seed, int) or isinstance(seed, bool) or not 0 <= seed < 2**64:
            raise ScenarioError([f"--seed: `{seed!r}` is not a whole number from 0 to {2**64 - 1}"])
        pairs = tuple((str(p), str(d)) for p, d in vary.items())
        study_json, plan, runs = _native(_crossvib.study, text, [f"{p}={d}" for p, d in pairs], samples, seed, str(method))
        return cls(text, pairs, samples, seed, str(method), study_json, json.loads(plan), runs)

    @property
    def key(self) -> str:
        """A digest of the scenario and the study: the Dask keys of its chunks."""
        return hashlib.sha256((self.scenario + "\n" + self.study_json).encode()).hexdigest()[:20]

    def chunks(self, chunk: int) -> List[Tuple[int, int]]:
        """The runs ``0..runs`` in consecutive blocks of at most ``chunk``."""
        return [(a, min(a + chunk, self.runs)) for a in range(0, self.runs, chunk)]


def _run_chunk(scenario: str, study_json: str, start: int, stop: int, threads: int = 1) -> List[str]:
    """A Dask task: the samples ``start..stop`` of the study as JSON lines (pure)."""
    return list(_native(_crossvib.study_samples, scenario, study_json, start, stop, threads))


@dataclass
class UncertaintyResult:
    """A study's output: ``to_dict()`` is the JSON ``crossvib uncertainty`` writes."""

    json_text: str

    def to_dict(self) -> Dict[str, Any]:
        return json.loads(self.json_text)

    def metrics_frame(self):
        """P5, P50, P95 and mean of every assessment metric over the runs (one row each)."""
        rows = self.to_dict()["metrics"]
        return _frame({q: [m.get(q) for m in rows] for q in ("key", "unit", "p5", "p50", "p95", "mean", "count", "p5_se", "p50_se", "p95_se", "mean_se")})

    def criteria_frame(self):
        """Per criterion: the probability it is not met and its Wilson 95 % interval."""
        rows = self.to_dict()["criteria"]
        return _frame({q: [c.get(q) for c in rows] for q in ("standard", "runs", "not_met", "p_not_met", "p_not_met_se", "interval_95")})


def _progress(futures: list, client, show: bool) -> None:
    """Waits for the futures, with tqdm's bar when tqdm is there, else Dask's."""
    if not show:
        return
    try:
        from tqdm.auto import tqdm
    except ImportError:
        from distributed import progress

        progress(futures)
        return
    from distributed import as_completed

    with tqdm(total=len(futures), desc="crossvib") as bar:
        for _ in as_completed(futures):
            bar.update(1)


def uncertainty(
    scenario: ScenarioLike,
    vary: Mapping[str, str],
    samples: int,
    seed: int = 0,
    method: str = "auto",
    client=None,
    chunk: Optional[int] = None,
    threads: Optional[int] = None,
    progress: bool = False,
    retries: int = 2,
) -> UncertaintyResult:
    """``crossvib uncertainty --vary PATH=DIST ... --samples N --seed S --method M`` on threads
    (``client=None``: ``threads`` of this machine) or as Dask tasks of ``chunk`` runs each on
    ``client`` (default: a quarter of the runs per worker; a chunk shares one chain's cache).
    The same output as the CLI's for the same seed, however it is split. ``progress``: a bar as
    the chunks complete (with a client). ``retries``: reruns of a chunk that raised (a chunk lost
    with its worker is rerun by the scheduler anyway)."""
    study = Study.checked(scenario, vary, samples, seed, method)
    if client is None:
        lines = _run_chunk(study.scenario, study.study_json, 0, study.runs, _threads(threads))
    else:
        workers = max(1, len(client.scheduler_info().get("workers", {})))
        if chunk is not None and (not isinstance(chunk, int) or isinstance(chunk, bool) or chunk < 1):
            raise ScenarioError([f"chunk: `{chunk!r}` is not a whole number of runs ≥ 1"])
        size = chunk or max(1, math.ceil(study.runs / (4 * workers)))
        futures = [
            client.submit(_run_chunk, study.scenario, study.study_json, a, b, key=f"crossvib-uncertainty-{study.key}-{a}-{b}", pure=True, retries=retries)
            for a, b in study.chunks(size)
        ]
        _progress(futures, client, progress)
        lines = [line for part in client.gather(futures) for line in part]
    return UncertaintyResult(_native(_crossvib.study_summarise, study.scenario, study.study_json, lines))


def _run_scenarios(texts: List[str]) -> List[Results]:
    """A Dask task: each scenario's Results (one chain, on the task's thread)."""
    return [Results(n) for n in _native(_crossvib.run_many, texts, 1)]


def run_many(scenarios: Sequence[ScenarioLike], client=None, chunk: int = 1, threads: Optional[int] = None, progress: bool = False, retries: int = 2) -> List[Results]:
    """Every scenario's :class:`crossvib.Results`, in order: on local threads without a client, or
    as Dask tasks of ``chunk`` scenarios each on ``client``. Every scenario is checked before
    anything is submitted (lines ``[i].path: reason``)."""
    texts = [_text(s) for s in scenarios]
    problems = [f"[{i}].{line}" for i, t in enumerate(texts) for line in _crossvib.validate(t)]
    if problems:
        raise ScenarioError(problems)
    if client is None:
        return [Results(n) for n in _native(_crossvib.run_many, texts, _threads(threads))]
    if not isinstance(chunk, int) or isinstance(chunk, bool) or chunk < 1:
        raise ScenarioError([f"chunk: `{chunk!r}` is not a whole number of scenarios ≥ 1"])
    blocks = [texts[a : a + chunk] for a in range(0, len(texts), chunk)]
    futures = [
        client.submit(_run_scenarios, b, key=f"crossvib-run-{hashlib.sha256(json.dumps(b).encode()).hexdigest()[:20]}-{i}", pure=True, retries=retries)
        for i, b in enumerate(blocks)
    ]
    _progress(futures, client, progress)
    return [r for part in client.gather(futures) for r in part]
