"""Type stubs of ftc._native (the compiled part of ftc)."""

from os import PathLike
from typing import Any, Callable, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

ArrayLike = npt.ArrayLike
Path = Union[str, PathLike[str]]

class ScenarioError(ValueError):
    """A scenario problem; ``problems`` lists every one at once."""
    problems: List[Problem]

class Problem:
    """One problem: where (file, 1-based line, key path), the value found, what is allowed."""
    file: Optional[str]
    line: Optional[int]
    key: str
    value: Optional[str]
    allowed: str

class Robot:
    """A robot model. Methods take one state ``(dof,)`` or a batch ``(n, dof)`` of float64
    (ints converted, non-contiguous arrays copied; NaN, complex and object arrays refused)."""
    @staticmethod
    def builtin(name: str) -> Robot:
        """"puma560-akb" (closed form, 3 joints), "puma560" (6), "puma560-akb-links" (6), "panda" (7)."""
    @staticmethod
    def from_urdf(path: Path, tip: Optional[str] = None, strict: bool = False, branches: str = "lock") -> Robot:
        """A serial chain from URDF ending at link `tip`; `branches` ("lock" or "drop") off the chain; `strict` applies the physical inertia checks of --strict."""
    @staticmethod
    def from_mjcf(path: Path, strict: bool = False, tip: Optional[str] = None, branches: str = "lock") -> Robot:
        """A serial arm from MuJoCo MJCF (includes and default classes resolved), ending at body `tip`; `branches` ("lock" or "drop") off the chain."""
    @staticmethod
    def from_dh(path: Path) -> Robot: ...
    def lock(self, joints: Mapping[int, float]) -> Robot:
        """A new Robot with joints (1-based) held at angles (rad)."""
    @property
    def dof(self) -> int: ...
    @property
    def name(self) -> str: ...
    def rnea(self, q: ArrayLike, qd: ArrayLike, qdd: ArrayLike) -> np.ndarray:
        """tau = M qdd + C qd + G: (dof,) or (n, dof)."""
    def mass_matrix(self, q: ArrayLike) -> np.ndarray:
        """M(q): (dof, dof) or (n, dof, dof)."""
    def bias(self, q: ArrayLike, qd: ArrayLike) -> np.ndarray:
        """C(q, qd) qd + G(q)."""
    def gravity(self, q: ArrayLike) -> np.ndarray: ...
    def forward_dynamics(self, q: ArrayLike, qd: ArrayLike, tau: ArrayLike) -> np.ndarray: ...
    def tool_position(self, q: ArrayLike) -> np.ndarray:
        """(3,) or (n, 3), m."""
    def jacobian(self, q: ArrayLike) -> np.ndarray:
        """(6, dof) or (n, 6, dof), linear rows first."""

class Scenario:
    """A scenario; items by sweep key path: ``s["controllers.gfxtsmc.k1"] = 2.0``."""
    @staticmethod
    def builtin(name: str) -> Scenario: ...
    @staticmethod
    def load(path: Path) -> Scenario: ...
    @staticmethod
    def from_toml(text: str, base_dir: Optional[Path] = None) -> Scenario: ...
    def to_toml(self) -> str: ...
    def validate(self) -> None: ...
    def copy(self) -> Scenario: ...
    @property
    def name(self) -> str: ...
    @property
    def dof(self) -> int: ...
    def __getitem__(self, key: str) -> Any: ...
    def __setitem__(self, key: str, value: Any) -> None: ...

STATUS_OK: int
STATUS_NON_FINITE_MEASUREMENT: int
STATUS_MEASUREMENT_OUT_OF_RANGE: int
STATUS_NON_FINITE_TORQUE: int
STATUS_SINGULAR_MASS_MATRIX: int
STATUS_OBSERVER_DIVERGED: int
STATUS_SAMPLES_MISSED: int
STATUS_EARLY_SAMPLE: int
STATUS_REPEATED_TIMESTAMP: int
STATUS_BACKWARD_TIMESTAMP: int
STATUS_CLOCK_JUMP: int

class OnlineController:
    """The scenario's online fault-tolerant block (observers, detector, identification, control
    law, torque limits) for a user's own loop. Call ``step`` once per ``sample_period`` at
    t = 0, h, 2h, ...; it always returns a finite torque: on a step that cannot be trusted the
    scenario's safe output, with ``status`` != 0 and ``status_message`` saying why."""
    def __init__(self, scenario: Union[Scenario, str, Path], controller: Optional[str] = None, observer: Optional[str] = None, monitors: Optional[List[str]] = None) -> None: ...
    @property
    def dof(self) -> int: ...
    @property
    def sample_period(self) -> float: ...
    @property
    def status(self) -> int:
        """0 ok, 1 non-finite measurement, 2 out of range, 3 non-finite torque, 4 singular M, 5 observer diverged, 6 samples missed, 7 early sample, 8 repeated timestamp, 9 backward timestamp, 10 clock jump (the STATUS_* constants)."""
    @property
    def torque_valid(self) -> bool:
        """The last torque is the control law's (status 0, 6 or 7): apply it as on success."""
    @property
    def status_message(self) -> str: ...
    def step(self, t: float, q: ArrayLike, qd: ArrayLike, reference: Optional[Tuple[ArrayLike, ArrayLike, ArrayLike]] = None) -> np.ndarray:
        """Torque (dof,) for sample time t from the measured q, qd; ``reference`` = (q_d, qd_d, qdd_d) overrides the scenario's trajectory."""
    def reset(self) -> None:
        """Back to the initial state; observers restart from the next measured velocity."""
    def diagnosis(self) -> List[Dict[str, Any]]:
        """Per observer (driver first): name, role, omega_hat, gain, alarm, kind ("additive"/"loss"/None), loss, loss_std, alarm_kind ("actuator"/"sensor"/None per joint)."""
    def sensor_diagnosis(self) -> Dict[str, Any]:
        """The sensor-consistency residual (dof,) rad, its latched alarm and alarm_time (s or None) per joint."""
    def reconstruction(self) -> Dict[str, Any]:
        """The sensor-fault accommodation per joint: channel ("position" / "velocity" / "both" / None), since (s or None), safe_stop."""
    def time_scaling(self) -> Optional[Dict[str, Any]]:
        """The time-scaled reference: path_time (s), speed, stopping, hold_fits; None with [online] time_scaling off."""

class Reference:
    """Desired trajectory at the sample."""
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    def __getitem__(self, key: str) -> np.ndarray: ...

class Nominal:
    """Nominal model at the sampled state."""
    M: np.ndarray
    bias: np.ndarray
    def __getitem__(self, key: str) -> np.ndarray: ...

def run(scenario: Union[Scenario, str, Path], controller: Union[None, str, Callable[..., Any]] = None, observer: Optional[str] = None, monitors: Optional[List[str]] = None) -> Tuple[Dict[str, Any], Optional[BaseException], Optional[float]]: ...
def plant_mjcf(scenario: Union[Scenario, str, Path]) -> str: ...
def plant_terms(scenario: Union[Scenario, str, Path], q: Sequence[float], qd: Sequence[float]) -> Dict[str, Any]: ...
def path_torque_terms(scenario: Union[Scenario, str, Path], s: Sequence[float], fault_time: Optional[Sequence[float]] = None) -> Dict[str, np.ndarray]:
    """The path q_d(s) as the plant's commanded torque `a s'' + b s'^2 + c`: q, qs, qss, a, b, c, each (n, dof)."""
def fault_envelopes(scenario: Union[Scenario, str, Path]) -> List[Optional[float]]:
    """Per fault, the largest |value| of its signal over time; None for a loss."""
def cosimulate(scenario: Union[Scenario, str, Path], plant: Any, controller: Optional[str] = None, observer: Optional[str] = None, monitors: Optional[List[str]] = None, out: Optional[Path] = None, figures: bool = True) -> Tuple[Dict[str, Any], Optional[BaseException], Optional[float]]: ...
def paper(out: Optional[Path] = None, figures: bool = True) -> List[Dict[str, Any]]: ...
def bounds_json(scenario: Union[Scenario, str, Path]) -> str: ...
def names() -> Dict[str, List[str]]: ...
def sweep_layout(spec_text: str, base_dir: Path = ".", kind: str = "sweep") -> Tuple[List[str], int]:
    """(results.parquet column names, number of cases)."""
def sweep_cases(spec_text: str, base_dir: Path, indices: Sequence[int], kind: str = "sweep") -> List[Dict[str, Any]]:
    """Runs these cases (in parallel, GIL released); one dict per case keyed by column name."""
def sweep_to_dir(file: Path, out: Path, resume: bool = False) -> str: ...
def sweep_begin(spec_text: str, base_dir: Path, out: Path, resume: bool = False, kind: str = "sweep") -> Optional[List[int]]:
    """Prepares `out` as `ftc sweep --out` does; indices still to run, None if already finished."""
def sweep_case_lines(spec_text: str, base_dir: Path, indices: Sequence[int], kind: str = "sweep") -> List[Tuple[int, str]]:
    """Runs these cases one after the other (GIL released); (index, cases.partial.csv line) each."""
def sweep_finish(spec_text: str, base_dir: Path, out: Path, cases_run: int, seconds: float, threads: int, kind: str = "sweep") -> str:
    """results.csv / results.parquet / figure / timing.json from a complete cases.partial.csv
    (a campaign: runs.csv, runs.parquet, report.json, report.md from runs.partial.csv)."""

def evaluate_to_dir(file: Path, out: Path, resume: bool = False) -> Tuple[str, str]:
    """``ftc evaluate FILE --out OUT``: (summary line, report.json's text)."""

def campaign_run(file: Path, index: int) -> Scenario:
    """``ftc evaluate FILE --show-run INDEX``: the campaign's run INDEX as a scenario; IndexError beyond its runs."""

def tune_json(law: str, scenarios: List[Any], budget: int, seed: int, sigma0: float, weights: List[Optional[float]], out: Optional[str] = None) -> str:
    """``ftc tune``: tune.json's text (GIL released); with ``out``, the files too."""

def benchmark_json(arms: List[Any], laws: List[str], conditions: List[str], budget: int, seed: int, weights: List[Optional[float]], out: Optional[str] = None) -> str:
    """``ftc benchmark``: benchmark.json's text (GIL released; empty lists: the defaults); with ``out``, the files too."""

def campaign_lines_on(spec_text: str, base_dir: Path, indices: Sequence[int], make_plant: Any, plant_substeps: Optional[int] = None) -> List[Tuple[int, str]]:
    """These runs of a campaign, each on ``make_plant(mjcf)``; (index, runs.partial.csv line) each."""
