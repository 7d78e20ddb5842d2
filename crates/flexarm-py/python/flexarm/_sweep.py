"""``flexarm.sweep``: a grid of runs, in this process or on a Dask cluster."""

from __future__ import annotations

import io
import os
from typing import TYPE_CHECKING, Any, Mapping, Sequence

from . import _native
from ._source import ScenarioLike, Sets, native_source

if TYPE_CHECKING:
    import pandas


def run_point(text: str, values: list[str]) -> list[str]:
    """One sweep point's ``results.csv`` row from its resolved scenario text (the task a
    Dask worker runs, with the flexarm installed there)."""
    return _native.sweep_run_point(text, values)


def sweep(
    base: ScenarioLike,
    grid: Mapping[str, Sequence[Any]],
    *,
    set: Sets = None,
    jobs: int | None = None,
    client: Any = None,
) -> pandas.DataFrame:
    """Runs ``base`` at every point of the cartesian product of ``grid`` (dotted key to
    values; the first key varies slowest), as ``flexarm sweep --vary KEY=V1,V2,...`` does.

    Returns one row per point, in grid order, with the columns of the command's
    ``results.csv`` (parsed as ``pandas.read_csv`` parses that file). Bad input raises
    ``ScenarioError`` before anything runs; a failed run is a row with ``status`` failed.

    Without ``client`` the points run in this process on ``jobs`` threads (default: the
    available cores) with the GIL released. With ``client``, a ``dask.distributed.Client``,
    each point is one task: its resolved scenario text travels to a worker, which runs it
    with its installed flexarm; rows are gathered in grid order. Same numbers either way
    (except ``stats.wall_time_s``, a timing).
    """
    plan = _native.sweep_plan(native_source(base), set, dict(grid), jobs)
    if client is None:
        rows = _native.sweep_run_all(plan, jobs)
    else:
        futures = [
            client.submit(run_point, text, values, pure=False) for values, text in plan.points
        ]
        rows = client.gather(futures)
    return read_results(io.StringIO(_native.csv_text(plan.header, [list(r) for r in rows])))


def read_results(path: str | os.PathLike[str] | io.StringIO) -> pandas.DataFrame:
    """A ``results.csv`` (of ``flexarm sweep``) as the DataFrame ``sweep`` returns: every
    float exactly as written (``float_precision="round_trip"``), empty cells NaN."""
    import pandas as pd

    if int(pd.__version__.split(".")[0]) >= 3:
        return pd.read_csv(path)  # round-trip float parsing is the default from pandas 3
    return pd.read_csv(path, float_precision="round_trip")
