"""ftc: fixed-time fault-tolerant control of robot manipulators, from Python.

The numbers come from the Rust library (ftc-core, ftc-dynamics) through ``ftc._native``;
this layer adds the :class:`Result` class and pyarrow / pandas / matplotlib conveniences.

>>> import ftc
>>> r = ftc.run("paper-fault", controller="gfxtsmc")
>>> r.metrics["tracking_rms"][0][2] < 1e-3
True
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any, Callable, Dict, List, Optional, Sequence, Union

import numpy as np

from . import _native
from ._native import Nominal, OnlineController, Problem, Reference, Robot, Scenario, ScenarioError
from ._native import (
    STATUS_BACKWARD_TIMESTAMP,
    STATUS_CLOCK_JUMP,
    STATUS_EARLY_SAMPLE,
    STATUS_MEASUREMENT_OUT_OF_RANGE,
    STATUS_NON_FINITE_MEASUREMENT,
    STATUS_NON_FINITE_TORQUE,
    STATUS_OBSERVER_DIVERGED,
    STATUS_OK,
    STATUS_REPEATED_TIMESTAMP,
    STATUS_SAMPLES_MISSED,
    STATUS_SINGULAR_MASS_MATRIX,
)

__all__ = [
    "Robot",
    "Scenario",
    "ScenarioError",
    "Problem",
    "Reference",
    "Nominal",
    "OnlineController",
    "Result",
    "run",
    "cosim",
    "paper",
    "bounds",
    "sweep",
    "evaluate",
    "campaign_run",
    "tune",
    "benchmark",
    "names",
    "STATUS_OK",
    "STATUS_NON_FINITE_MEASUREMENT",
    "STATUS_MEASUREMENT_OUT_OF_RANGE",
    "STATUS_NON_FINITE_TORQUE",
    "STATUS_SINGULAR_MASS_MATRIX",
    "STATUS_OBSERVER_DIVERGED",
    "STATUS_SAMPLES_MISSED",
    "STATUS_EARLY_SAMPLE",
    "STATUS_REPEATED_TIMESTAMP",
    "STATUS_BACKWARD_TIMESTAMP",
    "STATUS_CLOCK_JUMP",
]

ScenarioLike = Union[Scenario, str, "os.PathLike[str]"]
ControllerFn = Callable[[float, np.ndarray, np.ndarray, Reference, Nominal], Any]


class Result:
    """One run: every recorded column as a numpy array, the metrics of metrics.json.

    ``r.t`` is the sample time; ``r["q1"]``, ``r["fxtsosmo.omega_hat2"]``; ``r.columns`` lists
    the names (``r.units`` their units); ``r.metrics`` is this run's entry of ``metrics.json``
    (identical to the CLI's); ``r.stop`` is None or why the run ended early.
    """

    def __init__(self, d: Dict[str, Any]):
        self.id: str = d["id"]
        self.columns: List[str] = list(d["columns"])
        self.units: List[str] = list(d["units"])
        self._data: np.ndarray = d["data"]
        self._data.setflags(write=False)
        self._index = {c: i for i, c in enumerate(self.columns)}
        self.metrics: Dict[str, Any] = json.loads(d["metrics_json"])
        self.observers: List[str] = list(d["observers"])
        self.fault_onsets: List[Optional[float]] = list(d["fault_onsets"])
        self.wall_seconds: float = d["wall_seconds"]

    @property
    def t(self) -> np.ndarray:
        """Sample times, s."""
        return self._data[0]

    @property
    def stop(self) -> Optional[Dict[str, Any]]:
        """None if the run completed; otherwise time, signal, value and message of the stop."""
        return self.metrics["stop"]

    @property
    def dof(self) -> int:
        return len(self.metrics["torque_rms"])

    def __len__(self) -> int:
        return self._data.shape[1]

    def __contains__(self, name: str) -> bool:
        return name in self._index

    def __getitem__(self, name: str) -> np.ndarray:
        try:
            return self._data[self._index[name]]
        except KeyError:
            raise KeyError(f"no column {name!r}; columns: {', '.join(self.columns)}") from None

    def __repr__(self) -> str:
        state = "completed" if self.stop is None else f"stopped at {self.stop['time']:.4f} s"
        return f"Result({self.id!r}, {len(self)} samples, {state})"

    def to_arrow(self):
        """A pyarrow Table, one column per signal (units in the field metadata)."""
        try:
            import pyarrow as pa
        except ImportError as e:
            raise ImportError("Result.to_arrow needs pyarrow: pip install pyarrow") from e
        fields = [pa.field(c, pa.float64(), metadata={"unit": u}) for c, u in zip(self.columns, self.units)]
        return pa.Table.from_arrays([pa.array(self[c]) for c in self.columns], schema=pa.schema(fields, metadata={"id": self.id}))

    def to_pandas(self):
        """A pandas DataFrame, one column per signal."""
        try:
            import pandas as pd
        except ImportError as e:
            raise ImportError("Result.to_pandas needs pandas: pip install pandas") from e
        return pd.DataFrame({c: self[c] for c in self.columns})

    def plot(self, show: bool = False):
        """The CLI's single-run figures with matplotlib: tracking, tracking errors, torques and
        (with observers) the lumped term against its estimates. Returns the Figures by name."""
        from . import _plot

        return _plot.run_figures(self, show=show)


def _result_or_raise(pair) -> Result:
    d, err, t = pair
    r = Result(d)
    if err is not None:
        note = f"ftc.run: the Python controller raised at t = {t:.4f} s; the run stopped there and keeps {len(r)} samples (the exception's .result)"
        try:
            err.result = r
            err.time = t
        except AttributeError:  # exceptions whose type takes no attributes
            pass
        if hasattr(err, "add_note"):
            err.add_note(note)
        raise err
    return r


def cosim(scenario: ScenarioLike, controller: Optional[str] = None, observer: Optional[str] = None, monitors: Optional[Sequence[str]] = None, out: Union[None, str, "os.PathLike[str]"] = None, figures: bool = True, plant_substeps: Optional[int] = None) -> Result:
    """Run one scenario with MuJoCo as the plant in place of ftc's (see ``ftc._cosim``): the
    same online block, faults applied on MuJoCo's side, the same metrics and files as ``run``.
    ``plant_substeps`` sets MuJoCo's RK4 steps per sample (None: the scenario's; 1 is about
    5x faster than the default 10 and agrees with ftc's plant to about 3e-8 rad).
    ``python -m ftc.cosim --study --out DIR`` runs the mismatch study."""
    from ._cosim import cosim as _run

    return _run(scenario, controller=controller, observer=observer, monitors=monitors, out=out, figures=figures, plant_substeps=plant_substeps)


def run(scenario: ScenarioLike, controller: Union[None, str, ControllerFn] = None, observer: Optional[str] = None, monitors: Optional[Sequence[str]] = None) -> Result:
    """Run one scenario (a Scenario, a built-in name or a scenario file's path).

    ``controller``: None (the scenario's ``[run]``), a name ("ctc", "nftsmc", "gfxtsmc",
    "smc", "stsmc", "asmc", "tde", "adrc"), or a
    callable ``fn(t, q, qd, reference, nominal) -> tau`` (``reference.q/.qd/.qdd``,
    ``nominal.M/.bias`` at the sampled state; tau of shape (dof,)). ``observer`` drives gfxtsmc;
    ``monitors`` only watch. The GIL is released while the loop runs (taken per sample by a
    Python controller). An exception in the controller stops the run at that sample and is
    raised here with the partial Result as its ``.result``.
    """
    return _result_or_raise(_native.run(scenario, controller, observer, list(monitors) if monitors is not None else None))


def paper(out: Union[None, str, "os.PathLike[str]"] = None, figures: bool = True) -> Dict[str, Result]:
    """The paper's six runs in parallel, by id; with ``out``, exactly the files of ``ftc paper --out``."""
    return {d["id"]: Result(d) for d in _native.paper(None if out is None else os.fspath(out), figures)}


def bounds(scenario: ScenarioLike) -> Dict[str, Any]:
    """The fixed-time bounds of SPEC section 6 with their conditions: ``ftc bounds --json``."""
    return json.loads(_native.bounds_json(scenario))


def _sweep_text(path_or_spec) -> "tuple[str, Path, Optional[Path]]":
    """(TOML text, base folder, file) of a sweep given as a path or as TOML text."""
    if isinstance(path_or_spec, os.PathLike) or (isinstance(path_or_spec, str) and "\n" not in path_or_spec and "=" not in path_or_spec):
        p = Path(path_or_spec)
        if not p.is_file():
            raise FileNotFoundError(f"sweep: no file {p}; give a sweep file's path or its TOML text")
        return p.read_text(), p.parent, p
    if isinstance(path_or_spec, str):
        return path_or_spec, Path("."), None
    raise TypeError(f"sweep: got {type(path_or_spec).__name__}; expected a sweep file's path or its TOML text")


def _sweep_schema(columns: List[str], n_axes: int):
    import pyarrow as pa

    fields = [pa.field("case", pa.int64(), nullable=False)]
    fields += [pa.field(c, pa.float64(), nullable=False) for c in columns[1 : 1 + n_axes]]
    fields += [pa.field("completed", pa.bool_()), pa.field("t_end", pa.float64())]
    fields += [pa.field(c, pa.float64()) for c in columns[3 + n_axes : -1]]
    fields.append(pa.field("error", pa.string()))
    return pa.schema(fields)


def sweep(path_or_spec, client=None, chunk: Optional[int] = None, out: Union[None, str, "os.PathLike[str]"] = None, resume: bool = False, progress: bool = True):
    """Every case of a sweep (a sweep file's path, or its TOML text) in parallel; returns the
    pyarrow Table of ``results.parquet``. With ``out`` the CLI's files are written there
    (``resume=True`` completes an interrupted sweep); without, nothing is written.

    With ``client`` (a ``dask.distributed.Client``) the cases run on its workers, ``chunk``
    case indices per task (default: ``ftc._dask.default_chunk``), rows appended to
    ``out/cases.partial.csv`` as tasks finish (a temporary folder without ``out``), with a
    progress bar (``progress``); the files equal ``ftc sweep``'s byte for byte, and
    ``ftc sweep FILE --out OUT --resume`` and ``resume=True`` complete each other's sweeps.
    Workers need the ``ftc`` package and, for a ``base_file``, the same path to it."""
    if isinstance(client, (str, os.PathLike)):
        raise TypeError("sweep: the second argument is the Dask client; give the output folder as out=")
    try:
        import pyarrow as pa
        import pyarrow.parquet as pq
    except ImportError as e:
        raise ImportError("ftc.sweep returns a pyarrow Table: pip install pyarrow") from e
    if client is not None:
        import tempfile

        from . import _dask

        text, base, _ = _sweep_text(path_or_spec)
        if out is None:
            if resume:
                raise ValueError("sweep: resume=True needs out= (the folder of the interrupted sweep)")
            with tempfile.TemporaryDirectory() as tmp:
                _dask.sweep(text, base, Path(tmp), client, chunk, False, progress)
                return pq.read_table(Path(tmp) / "results.parquet")
        _dask.sweep(text, base, Path(out), client, chunk, resume, progress)
        return pq.read_table(Path(out) / "results.parquet")
    text, base, file = _sweep_text(path_or_spec)
    if out is not None:
        if file is None:  # the CLI's sweep reads a file; a base_file is then relative to out
            os.makedirs(out, exist_ok=True)
            file = Path(out) / "sweep.toml"
            file.write_text(text)
        _native.sweep_to_dir(os.fspath(file), os.fspath(out), resume)
        return pq.read_table(Path(out) / "results.parquet")
    if resume:
        raise ValueError("sweep: resume=True needs out= (the folder of the interrupted sweep)")
    columns, n = _native.sweep_layout(text, os.fspath(base))
    rows = _native.sweep_cases(text, os.fspath(base), list(range(n)))
    n_axes = columns.index("completed") - 1
    schema = _sweep_schema(columns, n_axes)
    return pa.Table.from_pydict({c: [r[c] for r in rows] for c in columns}, schema=schema)


def evaluate(campaign: Union[str, "os.PathLike[str]"], out: Union[str, "os.PathLike[str]"], client=None, chunk: Optional[int] = None, resume: bool = False, progress: bool = True, plant: str = "ftc", plant_substeps: Optional[int] = None) -> Dict[str, Any]:
    """A detection campaign (a campaign file's path), as ``ftc evaluate CAMPAIGN --out OUT``:
    every run on the sweep engine, then report.json, report.md and the figures in ``out``;
    returns report.json as a dict. With ``client`` (a ``dask.distributed.Client``) the runs
    go to its workers as a sweep's cases do, with the same files byte for byte; ``resume``
    completes an interrupted campaign either way. ``plant="mujoco"`` runs every run on
    MuJoCo as the plant (``ftc.cosim``'s, one run after the other here or on the client's
    workers); the files are those of ftc's plant, so the two reports compare line by line.
    ``plant_substeps`` (MuJoCo only; None: the scenario's) sets MuJoCo's RK4 steps per sample."""
    p = Path(campaign)
    if not p.is_file():
        raise FileNotFoundError(f"evaluate: no file {p}; give a campaign file's path")
    if plant not in ("ftc", "mujoco"):
        raise ValueError(f"evaluate: plant '{plant}': expected 'ftc' or 'mujoco'")
    if plant_substeps is not None:
        if plant != "mujoco":
            raise ValueError("evaluate: plant_substeps is for plant='mujoco' (ftc's plant takes timing.plant_substeps from the campaign's base scenario)")
        from ._cosim import check_plant_substeps

        check_plant_substeps(plant_substeps, "evaluate")
    if client is not None or plant == "mujoco":
        from . import _dask

        _dask.sweep(p.read_text(), p.parent, Path(out), client, chunk, resume, progress, kind="campaign", plant=plant, plant_substeps=plant_substeps)
        return json.loads((Path(out) / "report.json").read_text())
    _, report = _native.evaluate_to_dir(os.fspath(p), os.fspath(out), resume)
    return json.loads(report)


def campaign_run(campaign: Union[str, "os.PathLike[str]"], index: int) -> Scenario:
    """Run ``index`` of a detection campaign, drawn again, as a :class:`Scenario`, as
    ``ftc evaluate CAMPAIGN --show-run INDEX`` prints it: its motion, mismatch, noise seed and
    faults. ``ftc.run`` of it reproduces the campaign row's run bit for bit. IndexError when
    the campaign has no such run."""
    p = Path(campaign)
    if not p.is_file():
        raise FileNotFoundError(f"campaign_run: no file {p}; give a campaign file's path")
    return _native.campaign_run(os.fspath(p), index)


def tune(law: str, scenarios: Union[Any, Sequence[Any]] = "paper-fault", budget: int = 200, seed: int = 0, sigma0: float = 0.5, weights: Optional[Dict[str, float]] = None, out: Union[None, str, "os.PathLike[str]"] = None) -> Dict[str, Any]:
    """``law``'s gains tuned by CMA-ES, as ``ftc tune``: the cost (``cost_definition`` in the
    report) is the mean over ``scenarios`` (a Scenario, a built-in name or a scenario file's
    path, or a list of them) and ``budget`` counts runs of one scenario, the start's included.
    ``weights`` sets any of ``torque``, ``chatter``, ``limits``, ``incomplete`` (the rest keep
    their defaults). Returns tune.json as a dict; with ``out``, also writes tune.json and
    LAW-tuned.toml there. The same arguments give the same report on any number of threads."""
    if isinstance(scenarios, (str, os.PathLike, Scenario)):
        scenarios = [scenarios]
    if isinstance(budget, bool) or not isinstance(budget, int) or budget < 0:
        raise ValueError(f"tune: budget = {budget!r}: a whole number of runs, at least the number of scenarios")
    text = _native.tune_json(law, list(scenarios), budget, seed, sigma0, _weights("tune", weights), None if out is None else os.fspath(out))
    return json.loads(text)


_WEIGHTS = ("torque", "chatter", "limits", "incomplete")


def _weights(who: str, weights: Optional[Dict[str, float]]) -> List[Optional[float]]:
    """The cost's weights in the native order, None for a default; unknown names refused."""
    w = dict(weights or {})
    unknown = sorted(set(w) - set(_WEIGHTS))
    if unknown:
        raise ValueError(f"{who}: weights {unknown}: the weights are {', '.join(_WEIGHTS)}")
    return [w.get(k) for k in _WEIGHTS]


def benchmark(arms: Union[None, Any, Sequence[Any]] = None, laws: Optional[Sequence[str]] = None, conditions: Optional[Sequence[str]] = None, budget: int = 60, seed: int = 0, weights: Optional[Dict[str, float]] = None, out: Union[None, str, "os.PathLike[str]"] = None) -> Dict[str, Any]:
    """Every law on every arm under every condition, with the given and the tuned gains, as
    ``ftc benchmark``: ``arms`` are fault scenarios (a Scenario, a built-in name or a file's
    path, or a list; None: paper-fault, puma560-ranged-fault, panda-fault), ``laws`` and
    ``conditions`` subsets (None: all), ``budget`` tuning runs per law and arm (0: no tuning),
    ``weights`` as for :func:`tune`. Returns benchmark.json as a dict; with ``out``, also writes
    benchmark.json, runs.csv, benchmark.md and tuned/ there. The same arguments give the same
    report on any number of threads."""
    if isinstance(arms, (str, os.PathLike, Scenario)):
        arms = [arms]
    if isinstance(budget, bool) or not isinstance(budget, int) or budget < 0:
        raise ValueError(f"benchmark: budget = {budget!r}: a whole number of runs per law and arm (0: no tuning)")
    text = _native.benchmark_json(list(arms or []), list(laws or []), list(conditions or []), budget, seed, _weights("benchmark", weights), None if out is None else os.fspath(out))
    return json.loads(text)


def names() -> Dict[str, List[str]]:
    """Built-in scenario, robot, controller and observer names."""
    return dict(_native.names())
