"""Every example in examples/python runs on a small setting."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

from conftest import REPO

EXAMPLES = REPO / "examples" / "python"


def run(name: str, *args: str) -> str:
    done = subprocess.run(
        [sys.executable, str(EXAMPLES / name), *args],
        capture_output=True, text=True, cwd=REPO, timeout=300, check=False,
    )
    assert done.returncode == 0, done.stderr
    return done.stdout


def test_quickstart(tmp_path: Path) -> None:
    out = run("quickstart.py", "--end-time", "0.5", "--out", str(tmp_path))
    assert "251 samples" in out and "theta1 at the end" in out


def test_dask_sweep(tmp_path: Path) -> None:
    out = run("dask_sweep.py", "--quick", "--out", str(tmp_path))
    assert "payload mass (kg) x damping ratio" in out
    assert (tmp_path / "dask_sweep.csv").read_text().count("\n") == 5


def test_control_design() -> None:
    out = run("control_design.py")
    worst = float(re.search(r"difference from flexarm.modes: (\S+)", out).group(1))  # type: ignore[union-attr]
    assert worst < 1e-3, out  # static sag vs undeformed pose: a small, nonzero difference
    assert out.count("\n") > 10
