"""Bad input raises ScenarioError with the command line's message; nothing is written."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest

import flexarm
from conftest import run_cli


def toml_text(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return f'"{v}"'
    return str(v)


# (key, value, a fragment of what is allowed)
BAD_SETS = [
    ("payload.mass", -1, "payload.mass = -1"),
    ("model.kind", "xyz", "allowed are rr, tt, ttel, ttfel, tftfel"),
    ("payload.mas", 1, "unknown key"),
    ("model.bending_modes", -1, "model.bending_modes"),
    ("simulation.end_time", -2.5, "simulation.end_time"),
    ("simulation.output_dt", 0, "simulation.output_dt"),
    ("simulation.method", "euler", "simulation.method"),
    ("control.kind", "pid", "control.kind"),
    ("initial.flex", "bent", "allowed are static, undeformed"),
    ("outputs.format", "xlsx", "allowed are csv, parquet"),
    ("trajectory.profile", "sine", "trajectory.profile"),
    ("link1.length", "long", "must be a number"),
    ("preset", "nasa", "allowed are"),
]


@pytest.mark.parametrize("key,value,allowed", BAD_SETS, ids=[k for k, _, _ in BAD_SETS])
def test_bad_set_matches_the_cli(
    cli: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch, key: str, value: Any, allowed: str
) -> None:
    monkeypatch.chdir(tmp_path)
    with pytest.raises(flexarm.ScenarioError) as info:
        flexarm.run(set={key: value})
    msg = str(info.value)
    assert key in msg and allowed in msg, msg
    assert isinstance(info.value, ValueError)
    out = tmp_path / "out"
    done = run_cli(cli, "run", "--set", f"{key}={toml_text(value)}", "--out", str(out))
    assert done.returncode == 2
    assert done.stderr.strip() == f"flexarm: {msg}"
    assert list(tmp_path.iterdir()) == [], "nothing is written"


def test_bad_tables_texts_and_paths(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    cases: list[tuple[Any, dict[str, Any] | None, str]] = [
        ({"link1": {"length": -1.0}}, None, "link1.length"),
        ({"payload": {"mass": [1, 2]}}, None, "payload.mass"),
        ("[simulation]\nend_time = -1\n", None, "simulation.end_time"),
        ("[simulation\nend_time = 1\n", None, "malformed TOML"),
        ("missing.toml", None, "missing.toml: cannot read the scenario file"),
        (None, {"payload.mass": object()}, "payload.mass = <object"),
        (None, {"trajectory.goal_deg": [45.0]}, "trajectory.goal_deg"),
        (3.5, None, "scenario = 3.5"),
    ]
    for scenario, sets, fragment in cases:
        with pytest.raises(flexarm.ScenarioError) as info:
            flexarm.run(scenario, set=sets)
        assert fragment in str(info.value), (scenario, sets, str(info.value))
    with pytest.raises(flexarm.ScenarioError, match="model.kind"):
        flexarm.Arm(set={"model.kind": "xyz"})
    with pytest.raises(flexarm.ScenarioError, match="model.bending_modes"):
        flexarm.modes(set={"model.bending_modes": 99})
    assert list(tmp_path.iterdir()) == []


def test_bad_sweeps_name_the_key(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    with pytest.raises(flexarm.ScenarioError, match=r"--vary payload.mass=-1,2: value -1"):
        flexarm.sweep(None, {"payload.mass": [-1, 2]})
    with pytest.raises(flexarm.ScenarioError, match="unknown key payload.mas"):
        flexarm.sweep(None, {"payload.mas": [1, 2]})
    with pytest.raises(flexarm.ScenarioError, match="listed twice"):
        flexarm.sweep(None, {"payload.mass": [1, 1.0]})
    with pytest.raises(flexarm.ScenarioError, match="also given by --set"):
        flexarm.sweep(None, {"payload.mass": [1, 2]}, set={"payload.mass": 3})
    with pytest.raises(flexarm.ScenarioError, match="--jobs 0"):
        flexarm.sweep(None, {"payload.mass": [1, 2]}, jobs=0)
    assert list(tmp_path.iterdir()) == []
