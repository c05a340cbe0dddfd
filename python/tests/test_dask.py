"""ftc.sweep on a Dask LocalCluster (2 worker processes, 1 thread each) writes the CLI's files
byte for byte, also when a worker dies mid-sweep or the client is interrupted and resumes;
the Slurm job-array command lines, run here for every task id, merge to the same table."""

import os
import signal
import subprocess
from pathlib import Path

import pytest

import ftc
from ftc import _dask

distributed = pytest.importorskip("distributed")

HERE = Path(__file__).parent
SPEC = HERE / "sweeps" / "dask-small.toml"
SHARD_TASK = HERE.parent / "examples" / "slurm" / "shard_task.sh"
N = 18


class Stop(Exception):
    pass


@pytest.fixture(scope="module")
def client():
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0") as cluster, distributed.Client(cluster) as c:
        yield c


@pytest.fixture(scope="module")
def cli_out(cli, tmp_path_factory):
    out = tmp_path_factory.mktemp("cli") / "out"
    cli("sweep", SPEC, "--out", out)
    return out


def same_files(got: Path, want: Path) -> None:
    for name in ["results.csv", "results.parquet"]:
        assert (got / name).read_bytes() == (want / name).read_bytes(), name
    assert not (got / "cases.partial.csv").exists()


def test_equals_the_cli(client, cli_out, tmp_path):
    table = ftc.sweep(SPEC, client=client, chunk=2, out=tmp_path / "o", progress=False)
    same_files(tmp_path / "o", cli_out)
    assert table.num_rows == N
    errors = [e for e in table.column("error").to_pylist() if e]
    assert len(errors) == 6 and all("k1" in e for e in errors)
    assert ftc.sweep(SPEC, client=client, progress=False).equals(table)  # no out: a temporary folder


def test_a_worker_dies_mid_sweep(client, cli_out, tmp_path):
    seen = []

    def kill_one(i):
        seen.append(i)
        if len(seen) == 1:
            victim = sorted(client.scheduler_info()["workers"])[0]
            pid = client.run(os.getpid, workers=[victim])[victim]
            os.kill(pid, signal.SIGKILL)  # as the OOM killer or a lost node would

    _dask.sweep(SPEC.read_text(), SPEC.parent, tmp_path / "o", client, 1, False, False, on_case=kill_one)
    assert sorted(seen) == list(range(N))  # every case once
    same_files(tmp_path / "o", cli_out)
    client.wait_for_workers(2, timeout=30)  # the nanny restarts it, for the next tests


def interrupt_after(k):
    def hook(i, seen=[]):
        seen.append(i)
        if len(seen) == k:
            raise Stop

    return hook


def test_resume_after_the_client_stops(client, cli, cli_out, tmp_path):
    text, base = SPEC.read_text(), SPEC.parent
    for out in [tmp_path / "py", tmp_path / "cli"]:
        with pytest.raises(Stop):
            _dask.sweep(text, base, out, client, 1, False, False, on_case=interrupt_after(5))
        assert (out / "cases.partial.csv").is_file() and not (out / "results.csv").exists()
    with pytest.raises(ValueError, match="holds an unfinished sweep"):
        ftc.sweep(SPEC, client=client, out=tmp_path / "py", progress=False)
    kept = len((tmp_path / "py" / "cases.partial.csv").read_text().splitlines()) - 1
    assert kept >= 5
    rerun = []
    _dask.sweep(text, base, tmp_path / "py", client, 1, True, False, on_case=rerun.append)
    assert len(rerun) == N - kept  # only the missing indices were submitted
    same_files(tmp_path / "py", cli_out)
    cli("sweep", SPEC, "--out", tmp_path / "cli", "--resume")  # the CLI completes a Dask sweep
    same_files(tmp_path / "cli", cli_out)
    assert ftc.sweep(SPEC, client=client, out=tmp_path / "py", resume=True, progress=False).num_rows == N


def test_the_slurm_array_command_lines(ftc_bin, cli_out, tmp_path):
    env = {**os.environ, "FTC_BIN": ftc_bin}
    shards = 3
    for i in range(shards):  # what each array task runs, with SLURM_ARRAY_TASK_ID = i
        subprocess.run([SHARD_TASK, "run", SPEC, tmp_path, str(i), str(shards)], check=True, env=env, capture_output=True)
    subprocess.run([SHARD_TASK, "merge", SPEC, tmp_path, str(shards)], check=True, env=env, capture_output=True)
    for name in ["results.csv", "results.parquet"]:
        assert (tmp_path / "merged" / name).read_bytes() == (cli_out / name).read_bytes()


def test_bad_input_fails_before_any_case(client, tmp_path):
    text = SPEC.read_text()
    with pytest.raises(ValueError, match="axis 'controllers.gfxtsmc.kk': no key 'kk'"):
        ftc.sweep(text.replace("gfxtsmc.k1", "gfxtsmc.kk"), client=client, out=tmp_path / "a", progress=False)
    assert not (tmp_path / "a" / "cases.partial.csv").exists()
    with pytest.raises(ValueError, match="range"):
        ftc.sweep(text.replace("values = [0.5, 0.8, 1.0, 1.2, 1.5, 1.8]", 'range = ["early", 1.8]\nsteps = 3'), client=client, progress=False)
    with pytest.raises(ValueError, match="axis 'run.controller': the base scenario holds string there, not a number"):
        ftc.sweep(text.replace("timing.duration", "run.controller"), client=client, progress=False)
    with pytest.raises(ValueError, match="chunk"):
        ftc.sweep(SPEC, client=client, chunk=-1, out=tmp_path / "c", progress=False)
    with pytest.raises(TypeError, match="out="):
        ftc.sweep(SPEC, str(tmp_path / "b"))


def test_an_unreachable_scheduler(tmp_path):
    with pytest.raises((ConnectionError, OSError), match="tcp://127.0.0.1:9"):
        distributed.Client("tcp://127.0.0.1:9", timeout="1s")
    with distributed.LocalCluster(n_workers=1, processes=False, dashboard_address=":0") as cluster:
        c = distributed.Client(cluster)
    c.close()  # a client whose scheduler is gone
    with pytest.raises(ConnectionError, match="cannot reach its scheduler"):
        ftc.sweep(SPEC, client=c, out=tmp_path / "o", progress=False)
    assert not (tmp_path / "o").exists()


def test_a_task_releases_the_gil():
    """A worker thread running cases leaves the interpreter free (heartbeats, other tasks):
    this thread spins about as fast beside it as beside a sleep (a GIL-holding call would
    slow it about a hundredfold)."""
    import threading
    import time

    def spin_rate(target, *args):
        t = threading.Thread(target=target, args=args)
        spins, start = 0, time.perf_counter()
        t.start()
        while t.is_alive():
            spins += 1
        return spins / (time.perf_counter() - start)

    text = SPEC.read_text().replace("values = [2.0]", "values = [6.0]")
    assert spin_rate(_dask.run_chunk, text, str(SPEC.parent), list(range(6, 18))) > 0.1 * spin_rate(time.sleep, 0.1)
