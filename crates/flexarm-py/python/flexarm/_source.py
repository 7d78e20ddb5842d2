"""How a scenario argument is read: None, a path, TOML text or a dict of keys."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any, Mapping, Union

ScenarioLike = Union[None, str, "os.PathLike[str]", Mapping[str, Any]]
"""None (the default scenario), a path (``str`` or ``os.PathLike``), TOML text (a ``str``
holding a newline or ``=``) or a dict with the keys of a scenario file."""

Sets = Union[None, Mapping[str, Any]]
"""Overrides: dotted key to value, e.g. ``{"payload.mass": 3.0}`` (``--set`` on the
command line)."""


def native_source(scenario: ScenarioLike) -> Any:
    """The argument as the native module takes it: a str without a newline or ``=`` is a
    path; a str with one is TOML text; a mapping becomes a dict."""
    if isinstance(scenario, str) and "\n" not in scenario and "=" not in scenario:
        return Path(scenario)
    if isinstance(scenario, Mapping) and not isinstance(scenario, dict):
        return dict(scenario)
    return scenario
