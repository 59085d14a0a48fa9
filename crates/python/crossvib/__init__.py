"""crossvib: ground-borne vibration from trains passing railway crossings, from Python.

The same library as the ``crossvib`` command line (a native module built with PyO3): scenarios are
dicts in the scenario-file format (docs/model.md), results keep their arrays as NumPy arrays, and
``Results.to_dict()`` is the JSON that ``crossvib run`` writes. A refused input raises
:class:`ScenarioError`, carrying the same ``path: reason`` lines as the CLI. The interpreter lock is
released while the chain runs, so threads run in parallel.

>>> import crossvib
>>> r = crossvib.run(crossvib.defaults())
>>> r.band_hz, r.total_db           # one-third-octave centres [Hz], levels [dB re 1e-9 m/s]

Studies (Monte Carlo, Sobol, Morris) on threads or on a Dask cluster: :mod:`crossvib.study`.
"""

from __future__ import annotations

import json
import os
from typing import Any, Dict, Iterable, List, Mapping, Optional, Sequence, Union

import numpy as np

from . import _crossvib

__all__ = [
    "ScenarioError",
    "Results",
    "defaults",
    "presets",
    "building_presets",
    "preset",
    "validate",
    "run",
    "run_many",
    "sweep",
    "assess",
    "map",
    "Map",
    "measure_presets",
    "mitigate",
    "uncertainty",
    "key_numbers_frame",
]
__version__ = _crossvib.__version__

#: A scenario: a dict in the scenario-file format (fields left out take their defaults), or its
#: JSON text.
ScenarioLike = Union[Mapping[str, Any], str]


class ScenarioError(ValueError):
    """A refused input. ``lines`` are the ``path: reason`` lines the CLI prints (exit 2)."""

    def __init__(self, lines: Iterable[str]):
        self.lines: List[str] = list(lines)
        super().__init__("\n".join(self.lines))

    def __reduce__(self):
        return (ScenarioError, (self.lines,))


def _native(fn, *args):
    """Calls the native module, turning its refusals into :class:`ScenarioError`."""
    try:
        return fn(*args)
    except _crossvib.ScenarioError as e:
        raise ScenarioError(e.args[0]) from None


def _text(scenario: ScenarioLike) -> str:
    if isinstance(scenario, str):
        return scenario
    if not isinstance(scenario, Mapping):
        raise ScenarioError([f"scenario: a dict or JSON text, not {type(scenario).__name__}"])
    try:
        return json.dumps(scenario, allow_nan=False)
    except ValueError as e:  # NaN or infinity: no scenario field takes them
        raise ScenarioError([f"scenario: {e}"]) from None
    except TypeError as e:
        raise ScenarioError([f"scenario: not JSON: {e}"]) from None


def _threads(threads: Optional[int]) -> int:
    return max(1, threads or os.cpu_count() or 1)


def defaults() -> Dict[str, Any]:
    """The default scenario (the seed paper's reference case), as ``crossvib defaults``."""
    return json.loads(_crossvib.defaults())


def presets() -> List[str]:
    """The preset ids, as ``crossvib presets``."""
    return list(_crossvib.presets())


def building_presets() -> Dict[str, Dict[str, Any]]:
    """The building presets (``crossvib presets``' ``building:KEY`` lines): key → {"description",
    "building"}; put one in ``scenario["receiver"]["building"]`` (the CLI's ``--building KEY``)."""
    return {k: {"description": d, "building": json.loads(b)} for k, d, b in _crossvib.building_presets()}


def preset(id: str) -> Dict[str, Any]:
    """A preset's scenario (``crossvib preset ID``); an unknown id raises :class:`ScenarioError`."""
    return json.loads(_native(_crossvib.preset, id))


def validate(scenario: ScenarioLike) -> List[str]:
    """Every problem of a scenario as ``path: reason`` lines (``crossvib validate``); empty when valid."""
    try:
        text = _text(scenario)
    except ScenarioError as e:
        return e.lines
    return list(_crossvib.validate(text))


def _arrays(value: Any) -> Any:
    """JSON values with every list of numbers as a float ndarray (``null`` → NaN), every list of
    booleans as a bool ndarray, and every list of equal-length number lists as a 2-D ndarray."""
    if isinstance(value, dict):
        return {k: _arrays(v) for k, v in value.items()}
    if not isinstance(value, list) or not value:
        return value
    if all(isinstance(v, bool) for v in value):
        return np.array(value, dtype=bool)
    if all(v is None or (isinstance(v, (int, float)) and not isinstance(v, bool)) for v in value):
        return np.array([np.nan if v is None else v for v in value], dtype=float)
    items = [_arrays(v) for v in value]
    if all(isinstance(v, np.ndarray) and v.ndim == 1 and v.dtype == float for v in items) and len({len(v) for v in items}) == 1:
        return np.vstack(items)
    return items


def _frame(columns: Mapping[str, Any]):
    try:
        import pandas as pd
    except ImportError as e:  # pandas is optional: only the frames need it
        raise ImportError("crossvib's DataFrames need pandas: pip install pandas") from e
    return pd.DataFrame(columns)


class Results:
    """The output of one run of the chain (schema ``crossvib-results/1``, docs/model.md).

    The run stays in native memory; each part is converted when first asked for. ``to_dict()``
    is the JSON ``crossvib run`` writes; ``section(name)`` a part with its number lists as arrays.
    Picklable (as its JSON).
    """

    __slots__ = ("_native", "_parts")

    def __init__(self, native: "_crossvib.Results"):
        self._native = native
        self._parts: Dict[str, Any] = {}

    @classmethod
    def from_json(cls, text: str) -> "Results":
        """A Results JSON text (``crossvib run -o FILE``) as Results."""
        return cls(_crossvib.Results.from_json(text))

    def __reduce__(self):
        return (Results.from_json, (self.to_json(),))

    def to_json(self) -> str:
        """The Results JSON text, as ``crossvib run`` writes it."""
        return self._native.to_json()

    def to_dict(self) -> Dict[str, Any]:
        """The Results JSON as plain Python values (lists, dicts, floats, ``None``)."""
        return json.loads(self.to_json())

    def section(self, name: str) -> Any:
        """One top-level part (``scenario``, ``geometry``, ``contact``, ``receptance``,
        ``roughness``, ``ground``, ``assessment``, ``timing_ms``, ``cached``, ``warnings``,
        ``key_numbers``) with number lists as ndarrays; ``None`` when the stage did not run."""
        if name not in self._parts:
            self._parts[name] = _arrays(json.loads(self._native.section_json(name)))
        return self._parts[name]

    def __repr__(self) -> str:
        k = self.key_numbers
        return f"<crossvib.Results overall {k.get('overall_level_db')} dB, peak force {k.get('peak_force_n')} N>"

    @property
    def scenario(self) -> Dict[str, Any]:
        """The validated scenario the run used (every field)."""
        return json.loads(self._native.section_json("scenario"))

    @property
    def key_numbers(self) -> Dict[str, Any]:
        """The key numbers (the CLI's sweep table, the app's summary line), SI units."""
        return json.loads(self._native.section_json("key_numbers"))

    @property
    def warnings(self) -> List[Dict[str, str]]:
        return json.loads(self._native.section_json("warnings"))

    def _ground(self, key: str) -> np.ndarray:
        g = self.section("ground")
        return np.array([]) if g is None else g[key]

    @property
    def band_hz(self) -> np.ndarray:
        """One-third-octave band centres at the receiver [Hz]."""
        return self._ground("band_hz")

    @property
    def total_db(self) -> np.ndarray:
        """Total ground velocity level per band [dB re ``ground.reference_m_per_s``]."""
        return self._ground("total_db")

    @property
    def quasi_static_db(self) -> np.ndarray:
        return self._ground("quasi_static_db")

    @property
    def dynamic_db(self) -> np.ndarray:
        return self._ground("dynamic_db")

    @property
    def time_history(self) -> Optional[Dict[str, np.ndarray]]:
        """The receiver's vertical velocity over the passage: ``t_s`` [s], ``velocity_m_per_s``,
        ``quasi_static_m_per_s``, ``dynamic_m_per_s`` [m/s], ``acceleration_m_per_s2``."""
        g = self.section("ground")
        return None if g is None else g.get("time_history")

    @property
    def contact_t_s(self) -> np.ndarray:
        """Time of stage 2's contact forces [s]."""
        c = self.section("contact")
        return np.array([]) if c is None else c["t_s"]

    @property
    def contact_force_n(self) -> np.ndarray:
        """Contact force per contact (rows: ``contact['contact_names']``) over ``contact_t_s`` [N]."""
        c = self.section("contact")
        return np.empty((0, 0)) if c is None else c["force_n"]

    @property
    def assessment(self) -> Optional[Dict[str, Any]]:
        """Metrics, criteria, verdicts and margins (``crossvib assess --json``), or ``None``."""
        return json.loads(self._native.section_json("assessment"))

    def bands_frame(self):
        """A DataFrame of the receiver's bands: centre [Hz], total, quasi-static, dynamic [dB]."""
        return _frame({"band_hz": self.band_hz, "total_db": self.total_db, "quasi_static_db": self.quasi_static_db, "dynamic_db": self.dynamic_db})

    def time_history_frame(self):
        """A DataFrame of the receiver time history (one row per sample, SI units)."""
        h = self.time_history or {}
        return _frame({k: v for k, v in h.items() if k != "band_limits_hz"})

    def criteria_frame(self):
        """A DataFrame of the assessment's criteria: standard, check, value, limit, verdict, margin."""
        a = self.assessment or {"criteria": []}
        return _frame({k: [c[k] for c in a["criteria"]] for k in ("standard", "check", "metric", "value", "limit", "unit", "met", "verdict", "margin", "margin_unit", "source_confirmed")})

    def metrics_frame(self):
        """A DataFrame of the assessment's metrics: key, value, unit, standard."""
        a = self.assessment or {"metrics": []}
        return _frame({k: [m[k] for m in a["metrics"]] for k in ("key", "value", "unit", "standard")})


def run(scenario: ScenarioLike) -> Results:
    """The whole chain on a scenario (``crossvib run``); a refused one raises :class:`ScenarioError`."""
    return Results(_native(_crossvib.run, _text(scenario)))


def run_many(scenarios: Sequence[ScenarioLike], threads: Optional[int] = None) -> List[Results]:
    """Several scenarios on local threads (one chain each), in order. Every scenario is checked
    before anything runs (lines ``[i].path: reason``). On a Dask cluster: :func:`crossvib.study.run_many`."""
    texts = [_text(s) for s in scenarios]
    return [Results(n) for n in _native(_crossvib.run_many, texts, _threads(threads))]


def _value_text(v: Any) -> str:
    return repr(float(v)) if isinstance(v, (float, np.floating)) else str(v)


def sweep(scenario: ScenarioLike, path: str, values: Iterable[Any]) -> List[Results]:
    """One run per value of the field ``path`` (``crossvib sweep --set PATH=V1,V2,..``), through
    one chain so that unchanged stages come from its cache. Values in SI units or a choice's
    name; all are checked before anything runs (``PATH=V: path: reason``)."""
    return [Results(n) for n in _native(_crossvib.sweep, _text(scenario), path, [_value_text(v) for v in values])]


def assess(results_or_scenario: Union[Results, ScenarioLike, None] = None) -> Dict[str, Any]:
    """The assessment at the receiver (``crossvib assess --json``): of a :class:`Results`, or of a
    scenario after running it (``None``: the reference case)."""
    r = results_or_scenario
    if not isinstance(r, Results):
        r = run(defaults() if r is None else r)
    return json.loads(_native(r._native.assess_json))


class Map:
    """``crossvib map``'s output: levels on a plan-view grid of receivers beside the single run.
    ``to_dict()`` is the CLI's JSON; ``m[key]`` a part of it with number lists as ndarrays
    (``m["levels_db"][iy, ix]`` [dB] at ``m["x_m"][ix]``, ``m["y_m"][iy]`` [m])."""

    __slots__ = ("json_text", "_parts")

    def __init__(self, json_text: str):
        self.json_text = json_text
        self._parts: Optional[Dict[str, Any]] = None

    def __reduce__(self):
        return (Map, (self.json_text,))

    def to_dict(self) -> Dict[str, Any]:
        return json.loads(self.json_text)

    def __getitem__(self, key: str) -> Any:
        if self._parts is None:
            self._parts = _arrays(self.to_dict())
        return self._parts[key]

    def keys(self):
        return self.to_dict().keys()


def map(
    scenario: ScenarioLike,
    x: Optional[Sequence[float]] = None,
    y: Optional[Sequence[float]] = None,
    band: Optional[float] = None,
    limit: Optional[float] = None,
    metric: Optional[str] = None,
) -> Map:
    """``crossvib map``: the levels on a grid of receivers at along-track positions ``x`` [m] and
    distances ``y`` [m] from the track's centre line (all positive: both sides; default: the CLI's
    grid), a one-third-octave ``band`` [Hz] mapped too, where the overall level first meets
    ``limit`` [dB] (default ``assessment.level_criterion_db``), and an assessment ``metric`` by key."""
    xs = None if x is None else [float(v) for v in x]
    ys = None if y is None else [float(v) for v in y]
    args = (_text(scenario), xs, ys, None if band is None else float(band), None if limit is None else float(limit), metric)
    return Map(_native(_crossvib.map, *args))


def measure_presets() -> List[Dict[str, str]]:
    """The mitigation measure presets (``crossvib mitigate --list``): key, label, description."""
    return [{"key": k, "label": l, "description": d} for k, l, d in _crossvib.measure_presets()]


#: A measure: a preset key (:func:`measure_presets`), ``"path=value[,path=value..]"``, or a dict
#: ``{path: value}`` of scenario edits (named by its ``path=value`` text).
MeasureLike = Union[str, Mapping[str, Any]]


def _measure_text(m: MeasureLike) -> str:
    if isinstance(m, str):
        return m
    if not isinstance(m, Mapping) or not m:
        raise ScenarioError([f"--measure: a preset key, 'path=value' text or a non-empty dict, not {m!r}"])
    parts = []
    for path, value in m.items():
        v = json.dumps(value) if isinstance(value, bool) else str(value)
        if "," in v or "=" in str(path) or "," in str(path):
            raise ScenarioError([f"--measure {path}: a value or path with ',' or '=' cannot be written as an edit"])
        parts.append(f"{path}={v}")
    return ",".join(parts)


def mitigate(
    scenario: ScenarioLike,
    measures: Sequence[MeasureLike],
    mode: str = "fast",
    rank_by: str = "fta_lv_max_vdb",
) -> Dict[str, Any]:
    """``crossvib mitigate``: each measure against ``scenario`` as the baseline — insertion loss per
    band, every metric and criterion before and after, and the ranking by ``rank_by`` (an assessment
    metric key or ``overall_insertion_loss``). ``mode``: ``fast`` (track measures through the
    baseline's equivalent roughness) or ``full`` (every stage rerun). The output is the CLI's JSON."""
    if isinstance(measures, (str, Mapping)):
        measures = [measures]
    texts = [_measure_text(m) for m in measures]
    return json.loads(_native(_crossvib.mitigate, _text(scenario), texts, str(mode), str(rank_by)))



def key_numbers_frame(results: Sequence[Results], labels: Optional[Sequence[str]] = None):
    """A DataFrame with one row of key numbers per run (SI units), labelled by ``labels``."""
    rows = [r.key_numbers for r in results]
    columns = {"run": list(labels) if labels is not None else list(range(len(rows)))}
    for k in rows[0] if rows else []:
        columns[k] = [row[k] for row in rows]
    return _frame(columns)


from .study import uncertainty  # noqa: E402  (crossvib.uncertainty = crossvib.study.uncertainty)
