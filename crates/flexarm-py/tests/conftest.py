"""Shared fixtures: the repository, the real `flexarm` binary, CSV parsing at full precision."""

from __future__ import annotations

import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[3]
SCENARIOS = sorted((REPO / "scenarios").glob("*.toml"))


def binary() -> Path:
    """The command line built by `cargo test --release` (or FLEXARM_BIN)."""
    target = Path(os.environ.get("CARGO_TARGET_DIR", REPO / "target"))
    return Path(os.environ.get("FLEXARM_BIN", target / "release" / "flexarm"))


@pytest.fixture(scope="session")
def cli() -> Path:
    b = binary()
    if not b.is_file():
        pytest.fail(f"{b} not found: build it first (cargo build --release)")
    return b


def run_cli(cli: Path, *args: str, cwd: Path | None = None) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [str(cli), *args], capture_output=True, text=True, cwd=cwd or REPO, check=False
    )


def read_csv(path: Path) -> tuple[list[str], np.ndarray]:
    """Header and values of timeseries.csv, every number parsed exactly (float())."""
    lines = path.read_text().splitlines()
    rows = [[float(x) for x in line.split(",")] for line in lines[1:]]
    return lines[0].split(","), np.array(rows, dtype=np.float64)


def same_bits(a: np.ndarray, b: np.ndarray) -> bool:
    """Equal element by element, NaN where the other is NaN, signs of zero included."""
    if a.shape != b.shape:
        return False
    nan = np.isnan(a)
    return bool(
        np.array_equal(nan, np.isnan(b))
        and np.array_equal(a[~nan], b[~nan])
        and np.array_equal(np.signbit(a[~nan]), np.signbit(b[~nan]))
    )
