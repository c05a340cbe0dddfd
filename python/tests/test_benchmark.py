"""ftc.benchmark: the CLI's benchmark from Python, byte for byte, bad input named."""
import json

import pytest

import ftc
from test_tune import short_fault


def test_the_report_is_the_cli_benchmark_json(cli, tmp_path):
    arm = tmp_path / "short.toml"
    arm.write_text(short_fault().to_toml())
    args = ["--arm", arm, "--law", "ctc", "--law", "tde", "--condition", "fault", "--condition", "payload", "--budget", 4, "--seed", 2]
    cli("benchmark", *args, "--out", tmp_path / "cli")
    r = ftc.benchmark(arms=str(arm), laws=["ctc", "tde"], conditions=["fault", "payload"], budget=4, seed=2, out=tmp_path / "py")
    for f in ["benchmark.json", "runs.csv", "benchmark.md", "tuned/paper-fault-ctc.toml"]:
        assert (tmp_path / "py" / f).read_bytes() == (tmp_path / "cli" / f).read_bytes(), f
    assert r == json.loads((tmp_path / "cli" / "benchmark.json").read_text())
    assert [(x["law"], x["gains"]) for x in r["runs"][:4]] == [("ctc", "given"), ("ctc", "tuned"), ("tde", "given"), ("tde", "tuned")]
    assert all(t["best"]["cost"] <= t["start"]["cost"] for t in r["tuning"])


def test_bad_input_is_named():
    with pytest.raises(ValueError, match="law = pid"):
        ftc.benchmark(arms=short_fault(), laws=["pid"], budget=0)
    with pytest.raises(ValueError, match="condition = wind"):
        ftc.benchmark(arms=short_fault(), conditions=["wind"], budget=0)
    with pytest.raises(ValueError, match="budget = 1"):
        ftc.benchmark(arms=short_fault(), budget=1)
    with pytest.raises(ValueError, match="weights"):
        ftc.benchmark(arms=short_fault(), budget=0, weights={"torq": 1.0})
