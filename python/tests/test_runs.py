"""Runs from Python give the CLI's numbers: metrics equal metrics.json, files byte for byte."""

import json
import shutil

import numpy as np
import pytest

import ftc

SCENARIOS = ftc.names()["scenarios"]


@pytest.mark.parametrize("name", SCENARIOS)
def test_each_builtin_scenario_equals_ftc_run(cli_metrics, name):
    r = ftc.run(name)
    assert r.metrics == cli_metrics("--scenario", name)
    assert r.t[0] == 0.0 and len(r.t) == len(r["q1"]) == len(r)
    assert r.stop == r.metrics["stop"]


@pytest.mark.parametrize("controller,observer,monitors", [("ctc", None, None), ("nftsmc", None, ["fxtsmo"]), ("gfxtsmc", "fxtsmo", ["fxtsosmo"])])
def test_choices_equal_the_cli(cli_metrics, controller, observer, monitors):
    args = ["--scenario", "paper-fault", "--controller", controller]
    if observer:
        args += ["--observer", observer]
    for m in monitors or []:
        args += ["--monitor", m]
    r = ftc.run(ftc.Scenario.builtin("paper-fault"), controller=controller, observer=observer, monitors=monitors)
    assert r.metrics == cli_metrics(*args)
    for o in [observer] + (monitors or []):
        if o:
            assert f"{o}.omega_hat2" in r.columns


def test_scenario_file_path_and_changed_gains(cli, tmp_path):
    s = ftc.Scenario.builtin("paper-fault")
    s["controllers.gfxtsmc.k1"] = 2.0
    s["timing.duration"] = 12.0
    f = tmp_path / "mine.toml"
    f.write_text(s.to_toml())
    out = tmp_path / "out"
    cli("run", f, "--out", out, "--no-figures")
    want = json.loads((out / "metrics.json").read_text())["runs"][0]
    assert ftc.run(s).metrics == want
    assert ftc.run(str(f)).metrics == want
    assert ftc.run(f).metrics == want


def test_divergent_run_stops_and_keeps_samples():
    r = ftc.run("paper-fault-literal")
    assert r.stop is not None and r.metrics["completed"] is False
    assert r.stop["time"] == pytest.approx(r.t[-1] + 0.001, abs=0.0011)
    assert np.all(np.isfinite(r["q2"]))


def test_paper_writes_exactly_the_cli_files(cli, tmp_path):
    mine, theirs = tmp_path / "py", tmp_path / "cli"
    runs = ftc.paper(out=mine, figures=False)
    cli("paper", "--out", theirs, "--no-figures")
    assert list(runs) == [r["id"] for r in json.loads((theirs / "metrics.json").read_text())["runs"]]
    assert (mine / "metrics.json").read_bytes() == (theirs / "metrics.json").read_bytes()
    names = sorted(p.name for p in (theirs / "runs").iterdir())
    assert names == sorted(p.name for p in (mine / "runs").iterdir()) and len(names) == 6
    for n in names:
        assert (mine / "runs" / n).read_bytes() == (theirs / "runs" / n).read_bytes(), n
    assert json.loads((mine / "timing.json").read_text())["schema"] == 1
    again = ftc.paper()
    for k, r in again.items():
        assert r.metrics == runs[k].metrics
        assert np.array_equal(r["tau1"], runs[k]["tau1"])
    shutil.rmtree(tmp_path)  # 300 MB of CSVs, kept only when the test fails


def test_result_columns_arrow_pandas(tmp_path):
    r = ftc.run("paper-fault", controller="gfxtsmc")
    assert r.columns[0] == "t" and "fxtsosmo.omega_hat2" in r.columns and "x_d" in r.columns
    assert r["fxtsosmo.omega_hat2"].shape == r.t.shape
    with pytest.raises(KeyError, match="no column 'q9'"):
        r["q9"]
    table = r.to_arrow()
    assert table.column_names == r.columns and table.num_rows == len(r)
    assert table.schema.field("q1").metadata[b"unit"] == b"rad"
    assert np.array_equal(table.column("e3").to_numpy(), r["e3"])
    df = r.to_pandas()
    assert list(df.columns) == r.columns and np.array_equal(df["tau2"].to_numpy(), r["tau2"])
    figs = r.plot()
    assert set(figs) == {f"{r.id}_{n}" for n in ("tracking", "errors", "torques", "estimation")}
    figs[f"{r.id}_errors"].savefig(tmp_path / "e.png")
    assert (tmp_path / "e.png").stat().st_size > 1000


def test_bounds_equal_the_cli(cli, tmp_path):
    assert ftc.bounds("paper-fault") == json.loads(cli("bounds", "--scenario", "paper-fault", "--json"))
    s = ftc.Scenario.builtin("paper-fault")
    s["observers.fxtsmo.kappa1"] = 5.0
    s["controllers.gfxtsmc.k2"] = 3.0
    f = tmp_path / "gains.toml"
    f.write_text(s.to_toml())
    b = ftc.bounds(s)
    assert b == json.loads(cli("bounds", f, "--json")) == ftc.bounds(f)
    assert b != ftc.bounds("paper-fault")
    with pytest.raises(ValueError, match="closed-form"):
        ftc.bounds("paper-fault-rtb")


def _longest_stall(work) -> "tuple[float, float]":
    """(longest time the main thread waited while `work` ran in another thread, work's duration), s."""
    import threading
    import time

    done = threading.Event()
    th = threading.Thread(target=lambda: (work(), done.set()))
    start = time.perf_counter()
    th.start()
    last, gap = start, 0.0
    while not done.is_set():
        now = time.perf_counter()
        gap, last = max(gap, now - last), now
    th.join()
    return gap, time.perf_counter() - start


def test_runs_and_batches_release_the_gil():
    # Holding the GIL would stall this thread for the whole call; with it released the
    # longest stall is a scheduler or switch-interval slice (a loaded machine gives tens of ms).
    gap, took = _longest_stall(lambda: ftc.run("paper-fault"))
    assert gap < 0.4 * took, (gap, took)
    robot = ftc.Robot.builtin("panda")
    q = np.zeros((300_000, 7))
    gap, took = _longest_stall(lambda: robot.forward_dynamics(q, q, q))
    assert gap < 0.4 * took, (gap, took)


@pytest.mark.parametrize("module,method", [("matplotlib.pyplot", "plot"), ("pyarrow", "to_arrow"), ("pandas", "to_pandas")])
def test_missing_optional_packages_are_a_clear_import_error(monkeypatch, module, method):
    s = ftc.Scenario.builtin("paper-fault")
    s["timing.duration"] = 0.01
    r = ftc.run(s)
    monkeypatch.setitem(__import__("sys").modules, module, None)  # what an absent package looks like to import
    with pytest.raises(ImportError, match=f"pip install {module.split('.')[0]}"):
        getattr(r, method)()
