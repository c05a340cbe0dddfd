"""The Dask sweep against the CLI's rayon sweep, and what sets its chunk size and memory.

    python dask_sweep.py               # fault-1000: ftc sweep (all cores) vs ftc.sweep on a
                                       # LocalCluster of 2 workers x 1 thread, files compared
    python dask_sweep.py --overhead    # per-task cost of a LocalCluster, one case's cost
    python dask_sweep.py --rss 10000   # peak RSS of client and workers for N cheap cases
                                       # (fault-1000's axes, 1 s per case instead of 40 s)

FTC_BIN names the CLI (default target/release/ftc). Each mode starts its own cluster, so run
--rss once per N: peak RSS is per process lifetime.
"""

import argparse
import os
import re
import resource
import subprocess
import tempfile
import time
from pathlib import Path

import ftc
from ftc import _native

ROOT = Path(__file__).resolve().parents[2]
FAULT_1000 = ROOT / "sweeps" / "fault-1000.toml"


def cluster(workers=2):
    from distributed import Client, LocalCluster

    c = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None)
    return c, Client(c)


def overhead() -> None:
    _, client = cluster()
    client.submit(int, 0).result()  # warm up
    m = 400
    t = time.perf_counter()
    client.gather(client.map(lambda i: i, range(m), pure=False))
    wall = time.perf_counter() - t
    print(f"{m} no-op tasks on 2 worker threads: {wall:.2f} s, {wall * 2 / m * 1e3:.2f} ms of worker time per task")
    t = time.perf_counter()
    for i in range(50):
        client.submit(lambda i: i, i, pure=False).result()
    print(f"one task's round trip: {(time.perf_counter() - t) / 50 * 1e3:.2f} ms")
    text = FAULT_1000.read_text()
    k = 16
    t = time.perf_counter()
    _native.sweep_case_lines(text, str(FAULT_1000.parent), list(range(k)))
    print(f"one fault-1000 case on one core: {(time.perf_counter() - t) / k:.3f} s")


def versus_cli() -> None:
    ftc_bin = os.environ.get("FTC_BIN", str(ROOT / "target" / "release" / "ftc"))
    with tempfile.TemporaryDirectory() as tmp:
        t = time.perf_counter()
        subprocess.run([ftc_bin, "sweep", FAULT_1000, "--out", f"{tmp}/cli"], check=True, capture_output=True)
        cli_s = time.perf_counter() - t
        c, client = cluster()
        t = time.perf_counter()
        ftc.sweep(FAULT_1000, client=client, out=f"{tmp}/dask")
        dask_s = time.perf_counter() - t
        same = all(Path(f"{tmp}/cli/{n}").read_bytes() == Path(f"{tmp}/dask/{n}").read_bytes() for n in ["results.csv", "results.parquet"])
        print(f"fault-1000: ftc sweep {cli_s:.1f} s, Dask LocalCluster 2x1 {dask_s:.1f} s ({dask_s / cli_s - 1:+.1%}); files identical: {same}")


def rss(n: int) -> None:
    text = re.sub(r"samples = \d+", f"samples = {n}", FAULT_1000.read_text())
    text += '\n[[axes]]\npath = "timing.duration"\nvalues = [1.0]\n'
    c, client = cluster()
    peak = lambda: resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024  # noqa: E731 (KiB on Linux)
    before = client.run(peak)
    with tempfile.TemporaryDirectory() as tmp:
        t = time.perf_counter()
        ftc.sweep(text, client=client, out=tmp, progress=False)
        wall = time.perf_counter() - t
    workers = client.run(peak)
    print(f"{n} cases of 1 s in {wall:.1f} s: client peak RSS {peak():.0f} MiB; workers {', '.join(f'{v:.0f}' for v in workers.values())} MiB (at start {', '.join(f'{v:.0f}' for v in before.values())})")


if __name__ == "__main__":
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--overhead", action="store_true")
    p.add_argument("--rss", type=int)
    a = p.parse_args()
    if a.overhead:
        overhead()
    elif a.rss:
        rss(a.rss)
    else:
        versus_cli()
