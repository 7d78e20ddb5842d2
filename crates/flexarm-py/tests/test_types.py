"""The type stubs and annotations pass mypy --strict and agree with the module (stubtest)."""

from __future__ import annotations

import subprocess
import sys

from conftest import REPO


def mypy(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", *args], capture_output=True, text=True, cwd=REPO, check=False
    )


def test_mypy_strict_on_the_package() -> None:
    done = mypy(
        "mypy", "--strict", "--no-incremental", "--cache-dir", "/dev/null",
        "crates/flexarm-py/python/flexarm",
    )
    assert done.returncode == 0, done.stdout + done.stderr


def test_stubtest_on_the_native_module() -> None:
    done = mypy("mypy.stubtest", "--mypy-config-file", "/dev/null", "flexarm._native")
    assert done.returncode == 0, done.stdout + done.stderr
