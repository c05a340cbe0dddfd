"""ftc.tune: the CLI's tuner from Python, the report as a dict, bad input named."""
import json
import re

import pytest

import ftc


def short_fault() -> "ftc.Scenario":
    """paper-fault in 6 s with the faults at 2 s, the cost's window after them."""
    text = ftc.Scenario.builtin("paper-fault").to_toml()
    text = text.replace("windows = [[0.0, 10.0], [10.0, 20.0], [20.0, 40.0]]", "windows = [[0.0, 2.0], [2.0, 6.0]]")
    text = text.replace("duration = 40.0", "duration = 6.0")
    text = re.sub(r"(?m)^onset = .*$", "onset = 2.0", text)
    return ftc.Scenario.from_toml(text)


def test_a_small_tune_lowers_the_cost_and_writes_the_files(tmp_path):
    r = ftc.tune("ctc", scenarios=short_fault(), budget=20, seed=1, out=tmp_path)
    assert r["evaluations"] == 20 and r["law"] == "ctc"
    assert r["best"]["cost"] <= r["start"]["cost"]
    assert set(r["best"]["gains"]) == {"controllers.ctc.kp", "controllers.ctc.kd"}
    tuned = ftc.Scenario.from_toml((tmp_path / "ctc-tuned.toml").read_text())
    assert tuned["controllers.ctc.kp"] == r["best"]["gains"]["controllers.ctc.kp"]
    assert ftc.tune("ctc", scenarios=[short_fault()], budget=20, seed=1) == r


def test_bad_input_is_named():
    with pytest.raises(ValueError, match="law = pid"):
        ftc.tune("pid", scenarios=short_fault(), budget=5)
    with pytest.raises(ValueError, match="budget = 0"):
        ftc.tune("ctc", scenarios=short_fault(), budget=0)
    with pytest.raises(ValueError, match="weights"):
        ftc.tune("ctc", scenarios=short_fault(), budget=5, weights={"torq": 1.0})
    with pytest.raises(TypeError, match="scenario"):
        ftc.tune("ctc", scenarios=[3], budget=5)


def test_the_report_is_the_cli_tune_json(cli, tmp_path):
    scenario = tmp_path / "short.toml"
    scenario.write_text(short_fault().to_toml())
    cli("tune", "--law", "gfxtsmc", "--scenario", scenario, "--budget", 8, "--seed", 3, "--out", tmp_path / "cli")
    r = ftc.tune("gfxtsmc", scenarios=str(scenario), budget=8, seed=3, out=tmp_path / "py")
    assert (tmp_path / "py" / "tune.json").read_bytes() == (tmp_path / "cli" / "tune.json").read_bytes()
    assert r == json.loads((tmp_path / "cli" / "tune.json").read_text())
