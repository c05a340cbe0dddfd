"""ftc.sweep on a Dask cluster: chunks of case indices go out as tasks, each runs in Rust on a
worker (GIL released), and the client appends the rows to ``OUT/cases.partial.csv`` as tasks
finish. The folder is prepared, and the final files written, by the CLI's own code
(``_native.sweep_begin`` / ``sweep_finish``), and the lines come from it too, so ``ftc sweep
FILE --out OUT --resume`` can complete a Dask sweep, ``resume=True`` a CLI one, and the
results equal ``ftc sweep``'s byte for byte.

Faults: Dask reschedules the tasks of a worker that dies; a row is written once per case index
whatever arrives twice; an interrupted client leaves the partial file, and ``resume=True``
submits only the indices missing there. A case that fails (an invalid combination of values)
is a row with its error, as in the CLI.
"""

from __future__ import annotations

import math
import os
import sys
import time
from pathlib import Path
from typing import Callable, List, Optional, Sequence

from . import _native

# Measured here (python/benchmarks/dask_sweep.py --overhead, 2-core machine): a no-op task
# costs a 2-worker LocalCluster 3.4 ms of worker time (11 ms one-at-a-time round trip, hidden
# by the scheduler sending the next task ahead); a 40 s fault-1000 case takes 0.1-0.18 s.
TASK_OVERHEAD_S = 0.004
# Chunks stay small enough that every worker thread gets many: the last chunks leave threads
# idle for about half a chunk's run time, so a slow or lost worker costs little, and progress
# stays smooth.
TASKS_PER_THREAD = 16


def default_chunk(n_cases: int, threads: int, case_seconds: float = 0.1) -> int:
    """Cases per task: the fewest that keep the per-task overhead under 5 % of the task's
    run time (chunk * case_seconds >= 20 * overhead), but no more than keep
    TASKS_PER_THREAD tasks per worker thread."""
    floor = max(1, math.ceil(20 * TASK_OVERHEAD_S / max(case_seconds, 1e-6)))
    spread = max(1, n_cases // max(1, TASKS_PER_THREAD * threads))
    return max(floor, min(spread, 64))


def run_chunk(spec_text: str, base_dir: str, indices: Sequence[int], kind: str = "sweep", plant: str = "ftc", plant_substeps: Optional[int] = None) -> List[tuple]:
    """The task: these cases in Rust on the worker; (index, partial-file line) each. A
    campaign's runs go on MuJoCo with ``plant="mujoco"`` (the worker needs mujoco), at
    ``plant_substeps`` RK4 steps per sample (None: the scenario's)."""
    if plant == "mujoco":
        from ._cosim import MujocoPlant

        return _native.campaign_lines_on(spec_text, base_dir, list(indices), MujocoPlant, plant_substeps)
    return _native.sweep_case_lines(spec_text, base_dir, list(indices), kind)


class _Progress:
    """tqdm when installed; otherwise one stderr line with cases done, rate and ETA."""

    def __init__(self, total: int, done: int, enabled: bool):
        self.total, self.n, self.start, self.bar = total, done, time.monotonic(), None
        self.first, self.enabled = done, enabled
        if enabled:
            try:
                from tqdm import tqdm

                self.bar = tqdm(total=total, initial=done, unit="case")
            except ImportError:
                pass

    def update(self, k: int) -> None:
        self.n += k
        if self.bar is not None:
            self.bar.update(k)
        elif self.enabled:
            rate = (self.n - self.first) / max(time.monotonic() - self.start, 1e-9)
            eta = (self.total - self.n) / rate if rate > 0 else float("inf")
            sys.stderr.write(f"\r{self.n}/{self.total} cases, {rate:.1f} cases/s, ETA {eta:.0f} s ")
            sys.stderr.flush()

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()
        elif self.enabled:
            sys.stderr.write("\n")


def _threads(client) -> int:
    try:
        return max(1, sum(client.nthreads().values()))
    except Exception as e:  # a client whose scheduler is gone
        raise ConnectionError(f"sweep: the Dask client cannot reach its scheduler ({e})") from e


def _released(fut) -> List[tuple]:
    """A finished task's lines; the scheduler forgets the task."""
    lines = fut.result()
    fut.release()
    return lines


def sweep(text: str, base: Path, out: Path, client, chunk: Optional[int], resume: bool, progress: bool, on_case: Optional[Callable[[int], None]] = None, kind: str = "sweep", plant: str = "ftc", plant_substeps: Optional[int] = None) -> str:
    """Runs the sweep (``kind="campaign"``: the detection campaign; ``plant="mujoco"``: its
    runs on MuJoCo) on ``client`` into ``out`` (``client=None``: chunk after chunk in this
    process); returns the CLI's summary line. ``on_case`` is called with each case index once
    its row is on disk (raising there stops the sweep, as an interrupted client would: the
    tests use it)."""
    if chunk is not None and chunk < 1:
        raise ValueError(f"sweep: chunk must be >= 1 case per task, got {chunk}")
    threads = 1 if client is None else _threads(client)  # before touching out: an unreachable cluster changes nothing
    todo = _native.sweep_begin(text, os.fspath(base), os.fspath(out), resume, kind)
    if todo is None:
        return f"{kind} already complete in {out}"
    _, n = _native.sweep_layout(text, os.fspath(base), kind)
    size = chunk or default_chunk(len(todo), threads)
    chunks = [todo[i : i + size] for i in range(0, len(todo), size)]
    start = time.monotonic()
    if client is None:
        futures = []
        done = (run_chunk(text, os.fspath(base), c, kind, plant, plant_substeps) for c in chunks)
    else:
        from distributed import as_completed

        futures = [client.submit(run_chunk, text, os.fspath(base), c, kind, plant, plant_substeps, pure=False) for c in chunks]
        done = (_released(fut) for fut in as_completed(futures))
    written = set()
    bar = _Progress(n, n - len(todo), progress)
    try:
        partial = "runs.partial.csv" if kind == "campaign" else "cases.partial.csv"
        with open(Path(out) / partial, "a", encoding="utf-8", newline="") as f:
            for lines in done:
                fresh = [(i, line) for i, line in lines if i not in written]
                f.write("".join(line for _, line in fresh))
                f.flush()
                bar.update(len(fresh))
                for i, _ in fresh:
                    written.add(i)
                    if on_case is not None:
                        on_case(i)
    except BaseException:
        if client is not None:
            client.cancel(futures)
        raise
    finally:
        bar.close()
    return _native.sweep_finish(text, os.fspath(base), os.fspath(out), len(written), time.monotonic() - start, threads, kind)
