"""ftc.sweep returns the CLI's results.parquet table; the per-case runner works on its own."""

import pyarrow.parquet as pq
import pytest

import ftc

SPEC = """
name = "py-test"
base = "paper-fault"
mode = "grid"

[[axes]]
path = "timing.duration"
values = [11.0]

[[axes]]
path = "controllers.gfxtsmc.k1"
values = [1.0, 3.0]

[[axes]]
path = "faults[0].onset"
values = [5.0, 10.5]
"""


@pytest.fixture(scope="module")
def cli_table(cli, tmp_path_factory):
    d = tmp_path_factory.mktemp("sweep")
    (d / "s.toml").write_text(SPEC)
    cli("sweep", d / "s.toml", "--out", d / "out")
    return d / "s.toml", pq.read_table(d / "out" / "results.parquet")


def test_sweep_equals_the_cli_parquet(cli_table, tmp_path):
    path, want = cli_table
    assert want.num_rows == 4
    got = ftc.sweep(SPEC)
    assert got.schema.names == want.schema.names
    assert got.to_pylist() == want.to_pylist()
    from_file = ftc.sweep(path, out=tmp_path / "o")
    assert from_file.equals(want)
    assert (tmp_path / "o" / "results.csv").is_file()
    resumed = ftc.sweep(path, out=tmp_path / "o", resume=True)
    assert resumed.equals(want)


def test_cases_on_their_own(cli_table):
    path, want = cli_table
    columns, n = ftc._native.sweep_layout(SPEC, ".")
    assert n == 4 and columns == want.schema.names
    rows = ftc._native.sweep_cases(SPEC, ".", [3, 1])
    assert [r["case"] for r in rows] == [3, 1]
    assert rows[0] == want.to_pylist()[3] and rows[1] == want.to_pylist()[1]
    with pytest.raises(ValueError, match="case 7 does not exist; the sweep has 4 cases"):
        ftc._native.sweep_cases(SPEC, ".", [7])


def test_bad_sweeps():
    rows = ftc._native.sweep_cases(SPEC.replace("gfxtsmc.k1", "gfxtsmc.kk"), ".", [0])
    assert "no key 'kk'" in rows[0]["error"] and rows[0]["completed"] is None
    with pytest.raises(ValueError, match="unknown scenario 'nope'"):
        ftc.sweep(SPEC.replace('base = "paper-fault"', 'base = "nope"'))
    with pytest.raises(FileNotFoundError):
        ftc.sweep("missing.toml")
