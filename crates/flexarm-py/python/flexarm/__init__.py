"""flexarm from Python: simulate two-link robot arms with elastic links (Hinds 1988).

Every number comes from the Rust library behind the ``flexarm`` command line, so a run
here and ``flexarm run`` give the same bits. SI units throughout (m, kg, s, rad, N, N m);
degrees only in scenario keys ending in ``_deg``. See ``docs/python.md``.

>>> import flexarm
>>> r = flexarm.run(set={"simulation.end_time": 0.1, "model.kind": "rr"})
>>> r.t[-1]
0.1
"""

from __future__ import annotations

import json
from typing import Any

from . import _native
from ._native import Arm, ScenarioError, SimulationError  # noqa: F401
from ._run import Run, run
from ._source import ScenarioLike, Sets, native_source
from ._sweep import read_results, sweep

__version__: str = _native.__version__

__all__ = [
    "Arm",
    "Run",
    "ScenarioError",
    "ScenarioLike",
    "Sets",
    "SimulationError",
    "__version__",
    "default_scenario",
    "modes",
    "read_results",
    "run",
    "sweep",
]


def default_scenario() -> str:
    """The default scenario as commented TOML (what ``flexarm scenario`` prints)."""
    return _native.default_scenario()


def modes(scenario: ScenarioLike = None, *, set: Sets = None) -> dict[str, Any]:
    """What ``flexarm modes --json`` prints for a scenario, as a dict.

    ``["arm_locked"]["omega_rad_s"]`` holds the natural frequencies (rad/s) of the whole
    arm with the joints locked, at the initial joint angles.
    """
    out: dict[str, Any] = json.loads(_native.modes_json(native_source(scenario), set))
    return out
