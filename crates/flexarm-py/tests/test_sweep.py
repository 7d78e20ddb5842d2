"""flexarm.sweep in process, on a Dask LocalCluster, and `flexarm sweep`: the same rows."""

from __future__ import annotations

from pathlib import Path

import pandas as pd
import pytest

import flexarm
from conftest import run_cli

BASE = {"simulation.end_time": 0.5, "outputs.plots": False}
GRID = {"payload.mass": [1, 3], "model.damping_ratio": [0, 0.01, 0.02]}
TIMING = "stats.wall_time_s"


@pytest.fixture(scope="module")
def in_process() -> pd.DataFrame:
    return flexarm.sweep(None, GRID, set=BASE, jobs=2)


def test_in_process_sweep_equals_the_cli(cli: Path, tmp_path: Path, in_process: pd.DataFrame) -> None:
    args = ["sweep", "--vary", "payload.mass=1,3", "--vary", "model.damping_ratio=0,0.01,0.02"]
    for k, v in BASE.items():
        args += ["--set", f"{k}={str(v).lower()}"]
    done = run_cli(cli, *args, "--out", str(tmp_path / "s"), "--quiet", "--jobs", "2")
    assert done.returncode == 0, done.stderr
    cli_rows = flexarm.read_results(tmp_path / "s" / "results.csv")
    assert list(in_process.columns) == list(cli_rows.columns)
    assert len(in_process) == 6 and (in_process["status"] == "complete").all()
    assert list(in_process["payload.mass"]) == [1, 1, 1, 3, 3, 3]
    assert list(in_process["model.damping_ratio"]) == [0, 0.01, 0.02] * 2
    pd.testing.assert_frame_equal(
        in_process.drop(columns=TIMING), cli_rows.drop(columns=TIMING), check_exact=True
    )


def test_dask_sweep_equals_the_in_process_sweep(in_process: pd.DataFrame) -> None:
    distributed = pytest.importorskip("dask.distributed")
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster, distributed.Client(cluster) as client:
        on_dask = flexarm.sweep(None, GRID, set=BASE, client=client)
        workers = client.run(lambda: __import__("os").getpid())
    assert len(workers) == 2
    pd.testing.assert_frame_equal(
        on_dask.drop(columns=TIMING), in_process.drop(columns=TIMING), check_exact=True
    )


def test_a_failed_point_is_a_failed_row() -> None:
    rows = flexarm.sweep(None, {"simulation.max_steps": [20, 100000]}, set={"simulation.end_time": 0.2, "outputs.plots": False})
    assert list(rows["status"]) == ["failed", "complete"]
    assert "maximum number of steps" in rows["failure_reason"][0]
