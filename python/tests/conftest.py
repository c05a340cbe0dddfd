"""Shared fixtures: the `ftc` CLI binary (env FTC_BIN, default target/release/ftc) and the
reference data folder (env FTC_REFERENCE_DIR, default ../shared/reference)."""

import json
import os
import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def ftc_bin() -> str:
    path = os.environ.get("FTC_BIN", str(ROOT / "target" / "release" / "ftc"))
    if not Path(path).is_file():
        pytest.fail(f"the ftc CLI is needed at {path} (cargo build --release -p ftc, or set FTC_BIN)")
    return path


@pytest.fixture(scope="session")
def reference_dir() -> Path:
    return Path(os.environ.get("FTC_REFERENCE_DIR", ROOT.parent / "shared" / "reference"))


@pytest.fixture(scope="session")
def cli(ftc_bin):
    """Runs the CLI, returns stdout; fails the test on a non-zero exit."""

    def call(*args, stdin=None):
        p = subprocess.run([ftc_bin, *map(str, args)], input=stdin, capture_output=True, text=True)
        assert p.returncode == 0, f"ftc {' '.join(map(str, args))} exited {p.returncode}: {p.stderr}"
        return p.stdout

    return call


@pytest.fixture(scope="session")
def cli_metrics(cli, tmp_path_factory):
    """metrics.json's first run of `ftc run --scenario NAME [...] --no-figures`; the run's CSVs
    (tens of MB) are removed once read, so a session's temporary files stay small."""
    cache = {}

    def get(*args):
        if args not in cache:
            out = tmp_path_factory.mktemp("cli")
            cli("run", *args, "--out", out, "--no-figures")
            cache[args] = json.loads((out / "metrics.json").read_text())["runs"][0]
            shutil.rmtree(out)
        return cache[args]

    return get
