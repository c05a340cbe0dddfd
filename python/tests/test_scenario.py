"""Scenarios: built-ins, TOML in and out, key paths, every problem at once as the CLI reports."""

import pytest

import ftc


def test_builtins_round_trip_and_equal_the_cli(cli):
    for name in ftc.names()["scenarios"]:
        s = ftc.Scenario.builtin(name)
        assert s.name == name
        assert s.to_toml() == cli("scenario", "show", name)
        assert ftc.Scenario.from_toml(s.to_toml()) == s


def test_get_and_set_by_key_path():
    s = ftc.Scenario.builtin("paper-fault")
    assert s["controllers.gfxtsmc.k1"] == pytest.approx(s["controllers.gfxtsmc.k1"])
    s["controllers.gfxtsmc.k1"] = 2.5
    assert s["controllers.gfxtsmc.k1"] == 2.5
    assert "k1 = 2.5" in s.to_toml()
    onset = s["faults[1].onset"]
    s["faults[1].onset"] = onset + 1
    assert s["faults[1].onset"] == onset + 1
    s["observers.fxtsosmo.substeps"] = 20.0  # a whole float goes into an integer field
    assert s["observers.fxtsosmo.substeps"] == 20 and isinstance(s["observers.fxtsosmo.substeps"], int)
    s["run.controller"] = "ctc"
    assert s["run.controller"] == "ctc"
    assert isinstance(s["faults"], list) and isinstance(s["timing"], dict)
    with pytest.raises(KeyError, match="no key 'kk'.*k1"):
        s["controllers.gfxtsmc.kk"]
    with pytest.raises(KeyError, match="out of range"):
        s["faults[9].onset"] = 1.0
    with pytest.raises(ftc.ScenarioError, match="integer"):
        s["observers.fxtsosmo.substeps"] = 2.5
    with pytest.raises(ftc.ScenarioError):
        s["timing.duration"] = "long"


def test_validate_reports_every_problem():
    s = ftc.Scenario.builtin("paper-fault")
    s["controllers.ctc.kp"] = -1.0
    s["controllers.gfxtsmc.gam"] = 1.25
    with pytest.raises(ftc.ScenarioError) as e:
        s.validate()
    assert isinstance(e.value, ValueError)
    keys = {p.key: p for p in e.value.problems}
    assert set(keys) == {"controllers.ctc.kp", "controllers.gfxtsmc.gam"}
    assert keys["controllers.ctc.kp"].value == "-1" and "> 0" in keys["controllers.ctc.kp"].allowed
    assert keys["controllers.gfxtsmc.gam"].allowed == "must lie in (0.5, 1)"
    with pytest.raises(ftc.ScenarioError):
        ftc.run(s)


def test_file_problems_have_file_line_key_value_allowed(tmp_path, ftc_bin):
    import subprocess

    text = ftc.Scenario.builtin("paper-fault").to_toml()
    text = text.replace("gam = 0.75", "gam = 1.25\ngamma = 3.0", 1).replace("kp = 200.0", "kp = -1.0\nki = 2.0", 1)
    f = tmp_path / "bad.toml"
    f.write_text(text)
    with pytest.raises(ftc.ScenarioError) as e:
        ftc.Scenario.load(f)
    problems = e.value.problems
    assert len(problems) == 4
    line = lambda needle: next(i for i, l in enumerate(text.splitlines(), 1) if l.strip().startswith(needle))
    by_key = {p.key: p for p in problems}
    assert by_key["controllers.gfxtsmc.gamma"].line == line("gamma =")
    assert "unknown field" in by_key["controllers.gfxtsmc.gamma"].allowed
    gam = by_key["controllers.gfxtsmc.gam"]
    assert (gam.file, gam.line, gam.value, gam.allowed) == (str(f), line("gam ="), "1.25", "must lie in (0.5, 1)")
    # the CLI reports the same problems, one per line
    cli = subprocess.run([ftc_bin, "run", str(f), "--out", str(tmp_path / "o")], capture_output=True, text=True)
    assert cli.returncode == 2
    for p in problems:
        assert f"{p.file}:{p.line}: {p.key}:" in cli.stderr
    with pytest.raises(ftc.ScenarioError) as e:
        ftc.Scenario.from_toml("name = \"a\"\n[timing\n")
    assert e.value.problems[0].line == 2


def test_unknown_names_and_missing_files():
    with pytest.raises(ftc.ScenarioError, match="paper-fault") as e:
        ftc.Scenario.builtin("nope")
    assert e.value.problems[0].value == "'nope'"
    with pytest.raises(ftc.ScenarioError, match="cannot read"):
        ftc.Scenario.load("/nonexistent/x.toml")
    with pytest.raises(TypeError, match="built-in name"):
        ftc.run(42)
