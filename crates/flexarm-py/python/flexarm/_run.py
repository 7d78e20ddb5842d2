"""``flexarm.run`` and its result, ``Run``."""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

from . import _native
from ._source import ScenarioLike, Sets, native_source

if TYPE_CHECKING:
    import pandas


class Run:
    """One simulated run: what ``flexarm run`` writes, held in memory.

    ``t`` and ``run["theta1"]`` are float64 arrays (SI units, radians), ``columns`` the
    names of ``timeseries.csv``, ``summary`` the dict of ``summary.json``, ``scenario`` the
    resolved scenario (TOML text that reproduces the run bit for bit), ``q`` and ``qd`` the
    generalized coordinates and rates at each sample (columns as ``coordinates``).
    """

    def __init__(self, data: _native.RunData) -> None:
        self._data = data
        self._table = data.table()
        self._table.setflags(write=False)
        states = data.states()
        n = len(data.coordinates)
        self.q: npt.NDArray[np.float64] = states[:, :n]
        self.qd: npt.NDArray[np.float64] = states[:, n:]
        self.summary: dict[str, Any] = json.loads(data.summary_json)
        self.scenario: str = data.scenario_text
        self.columns: list[str] = list(data.columns)
        self.units: dict[str, str] = dict(zip(data.columns, data.units))
        self.coordinates: list[str] = list(data.coordinates)
        self.failure: str | None = data.failure

    @property
    def t(self) -> npt.NDArray[np.float64]:
        """Sample times (s)."""
        return self["t"]

    @property
    def complete(self) -> bool:
        """Whether the simulation reached its end time."""
        return self.failure is None

    def __getitem__(self, column: str) -> npt.NDArray[np.float64]:
        try:
            i = self.columns.index(column)
        except ValueError:
            raise KeyError(f"{column!r}: allowed are {', '.join(self.columns)}") from None
        return self._table[:, i]

    def __len__(self) -> int:
        return int(self._table.shape[0])

    def __repr__(self) -> str:
        s = self.summary
        return (
            f"<flexarm.Run {s['model']['kind']} {s['status']}: {len(self)} samples, "
            f"t = 0 .. {self.t[-1] if len(self) else 0.0} s>"
        )

    def to_pandas(self) -> pandas.DataFrame:
        """The time series as a DataFrame (columns as ``columns``; pandas is imported now)."""
        import pandas as pd

        return pd.DataFrame(np.array(self._table), columns=self.columns)

    def save(self, out: str | os.PathLike[str]) -> Path:
        """Writes the run folder ``out`` exactly as ``flexarm run --out out`` does
        (timeseries.csv, summary.json, scenario.toml, plots as the scenario asks); an
        existing flexarm output folder is replaced, anything else is refused."""
        return Path(self._data.save(Path(out)))


def run(scenario: ScenarioLike = None, *, set: Sets = None) -> Run:
    """Simulates a scenario, as ``flexarm run`` does, without writing anything.

    ``scenario``: None (the default job), a path, TOML text or a dict of scenario keys;
    ``set``: dotted keys to values, applied in order after the scenario. Raises
    ``ScenarioError`` (a ``ValueError``) for bad input with the command line's message, and
    ``SimulationError`` when the simulation fails, with the partial ``Run`` as ``.run``.
    The GIL is released while the simulation runs.
    """
    try:
        return Run(_native.run(native_source(scenario), set))
    except _native.SimulationError as e:
        data = getattr(e, "run", None)
        if isinstance(data, _native.RunData):
            e.run = Run(data)
        raise
