"""ftc.evaluate: the CLI's files byte for byte, on one process, on a Dask cluster and after an
interruption; and the same campaign with MuJoCo as the plant, which on the matched model
alarms where ftc's plant does."""

import csv
import json
from pathlib import Path

import pytest

import ftc

ROOT = Path(__file__).resolve().parents[2]
SMOKE = ROOT / "campaigns" / "smoke.toml"
FILES = ["runs.csv", "runs.parquet", "report.json", "report.md"]

MUJOCO = """
name = "mujoco-small"
base_file = "{base}"
seed = 3
duration = 1.5
warmup = 0.5
onset = [0.8, 1.0]

[[detectors]]
observer = "fxtsosmo"
thresholds = [0.5, 50.0]
count = 6

[[detectors]]
observer = "momentum"
thresholds = [0.5, 50.0]
count = 6

[[conditions]]
name = "matched"

[healthy]
runs = 2

[[faults]]
name = "step"
kind = "additive_step"
runs = 3
size = [20.0, 60.0]
"""


@pytest.fixture(scope="module")
def cli_out(cli, tmp_path_factory):
    out = tmp_path_factory.mktemp("cli") / "smoke"
    cli("evaluate", SMOKE, "--out", out)
    return out


def same(got: Path, want: Path) -> None:
    for name in FILES:
        assert (got / name).read_bytes() == (want / name).read_bytes(), name
    assert not (got / "runs.partial.csv").exists()


def test_equals_the_cli_and_returns_the_report(cli_out, tmp_path):
    report = ftc.evaluate(SMOKE, tmp_path / "o")
    same(tmp_path / "o", cli_out)
    assert report == json.loads((cli_out / "report.json").read_text())
    assert report["runs"] == 22 and [d["observer"] for d in report["detectors"]] == ["fxtsosmo", "momentum"]


def test_on_dask_and_after_an_interruption(cli_out, tmp_path):
    distributed = pytest.importorskip("distributed")
    from ftc import _dask

    class Stop(Exception):
        pass

    def stop_after_five(i, seen=[]):
        seen.append(i)
        if len(seen) == 5:
            raise Stop

    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0") as cluster, distributed.Client(cluster) as client:
        ftc.evaluate(SMOKE, tmp_path / "dask", client=client, chunk=3, progress=False)
        same(tmp_path / "dask", cli_out)
        with pytest.raises(Stop):
            _dask.sweep(SMOKE.read_text(), SMOKE.parent, tmp_path / "cut", client, 2, False, False, on_case=stop_after_five, kind="campaign")
    assert (tmp_path / "cut" / "runs.partial.csv").exists()
    ftc.evaluate(SMOKE, tmp_path / "cut", resume=True)  # the CLI's own resume, in this process
    same(tmp_path / "cut", cli_out)


def test_bad_arguments_are_named(tmp_path):
    with pytest.raises(FileNotFoundError, match="no file"):
        ftc.evaluate(tmp_path / "missing.toml", tmp_path / "o")
    with pytest.raises(ValueError, match="plant 'gazebo'"):
        ftc.evaluate(SMOKE, tmp_path / "o", plant="gazebo")
    bad = tmp_path / "bad.toml"
    bad.write_text(SMOKE.read_text().replace("duration = 2.0", "duration = 0.0"))
    with pytest.raises(ValueError, match=r"bad.toml:\d+: duration"):
        ftc.evaluate(bad, tmp_path / "o")


def rows(path: Path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


@pytest.mark.parametrize("plant_substeps", [None, 1], ids=["mujoco-at-scenario-step", "mujoco-one-step-per-sample"])
def test_on_mujoco_the_matched_model_alarms_where_ftc_plant_does(cli, tmp_path, plant_substeps):
    """MuJoCo at the scenario's 10 RK4 steps per sample, and at one (10x its step, 5x faster)."""
    pytest.importorskip("mujoco")
    spec = tmp_path / "mujoco-small.toml"
    spec.write_text(MUJOCO.format(base=ROOT / "campaigns" / "bases" / "paper-fault-links.toml"))
    cli("evaluate", spec, "--out", tmp_path / "ftc")
    report = ftc.evaluate(spec, tmp_path / "mujoco", plant="mujoco", progress=False, plant_substeps=plant_substeps)
    assert report["runs"] == 5 and report["failed_runs"] == 0
    a, b = rows(tmp_path / "ftc" / "runs.csv"), rows(tmp_path / "mujoco" / "runs.csv")
    grid = [c for c in a[0] if c.startswith("grid_")]
    assert len(grid) == 2 * 3 * 6
    for ra, rb in zip(a, b):
        for c in grid:
            x, y = ra[c], rb[c]
            if "detection" in c and x and y:
                assert abs(float(x) - float(y)) <= 1e-3 + 1e-9, (ra["case"], c, x, y)  # within one sample
            else:
                assert x == y, (ra["case"], c, x, y)
        assert abs(float(ra["tracking_rms_mean_w1"]) - float(rb["tracking_rms_mean_w1"])) < 1e-6


def test_plant_substeps_is_refused_where_it_means_nothing(tmp_path):
    spec = tmp_path / "mujoco-small.toml"
    spec.write_text(MUJOCO.format(base=ROOT / "campaigns" / "bases" / "paper-fault-links.toml"))
    with pytest.raises(ValueError, match="plant_substeps is for plant='mujoco'"):
        ftc.evaluate(spec, tmp_path / "a", plant_substeps=1, progress=False)
    for bad in (0, -2, 1.5, True):
        with pytest.raises(ValueError, match=r"plant_substeps .*at least 1"):
            ftc.evaluate(spec, tmp_path / "b", plant="mujoco", plant_substeps=bad, progress=False)
    assert not (tmp_path / "a").exists() and not (tmp_path / "b").exists()


def test_campaign_run_is_the_cli_show_run_and_reruns_its_row(cli, cli_out):
    with open(cli_out / "runs.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    for index in (0, 7, len(rows) - 1):
        s = ftc.campaign_run(SMOKE, index)
        assert s.to_toml() == cli("evaluate", SMOKE, "--show-run", index)
        row = next(r for r in rows if int(r["case"]) == index)
        m = ftc.run(s).metrics
        # The row's CSV numbers are the shortest text that reads back as the same double.
        assert m["tracking_rms"][0][0] == float(row["tracking_rms_j1_w1"]), index
        assert m["torque_rms"][2] == float(row["torque_rms_j3"]), index
    with pytest.raises(IndexError, match=f"the campaign has {len(rows)} runs, 0 to {len(rows) - 1}"):
        ftc.campaign_run(SMOKE, len(rows))
    with pytest.raises(FileNotFoundError, match="campaign_run: no file"):
        ftc.campaign_run(ROOT / "campaigns" / "missing.toml", 0)
