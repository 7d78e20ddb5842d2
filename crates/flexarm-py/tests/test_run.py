"""flexarm.run equals the command line's timeseries.csv bit for bit."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import flexarm
from conftest import REPO, SCENARIOS, read_csv, run_cli, same_bits

NO_PLOTS = {"outputs.plots": False}


def test_version_is_the_cargo_version() -> None:
    cargo = (REPO / "Cargo.toml").read_text()
    assert f'version = "{flexarm.__version__}"' in cargo


def check_against_cli(cli: Path, tmp_path: Path, scenario: Path | None) -> None:
    out = tmp_path / "cli"
    args = ["run", *([str(scenario)] if scenario else []), "--set", "outputs.plots=false"]
    done = run_cli(cli, *args, "--out", str(out), "--quiet")
    assert done.returncode == 0, done.stderr
    header, values = read_csv(out / "timeseries.csv")
    r = flexarm.run(scenario, set=NO_PLOTS)
    assert r.columns == header
    table = np.column_stack([r[c] for c in r.columns])
    assert same_bits(table, values), f"{scenario}: Python and CLI time series differ"
    assert np.array_equal(r.t, values[:, 0])
    assert r.scenario == (out / "scenario.toml").read_text()


def test_default_job_equals_the_cli(cli: Path, tmp_path: Path) -> None:
    check_against_cli(cli, tmp_path, None)


@pytest.mark.parametrize("scenario", SCENARIOS, ids=[s.stem for s in SCENARIOS])
def test_every_scenario_file_equals_the_cli(cli: Path, tmp_path: Path, scenario: Path) -> None:
    check_against_cli(cli, tmp_path, scenario.relative_to(REPO))


def test_text_dict_and_path_give_the_same_run(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(REPO)
    short = {"simulation.end_time": 0.3, **NO_PLOTS}
    path = "scenarios/bang_bang.toml"
    by_path = flexarm.run(path, set=short)
    by_text = flexarm.run((REPO / path).read_text(), set=short)
    import tomllib

    by_dict = flexarm.run(tomllib.loads((REPO / path).read_text()), set=short)
    for other in (by_text, by_dict):
        assert same_bits(other._table, by_path._table)
        assert other.scenario == by_path.scenario
    again = flexarm.run(by_path.scenario)
    assert same_bits(again._table, by_path._table)


def test_run_fields_and_pandas() -> None:
    r = flexarm.run(set={"model.kind": "ttel", "simulation.end_time": 0.2, **NO_PLOTS})
    assert r.complete and r.summary["status"] == "complete"
    assert r.summary["model"]["coordinates"] == r.coordinates
    assert r.q.shape == (len(r), len(r.coordinates)) == r.qd.shape
    assert np.array_equal(r.q[:, 0], r["theta1"]) and np.array_equal(r.qd[:, 1], r["dtheta2"])
    assert r["theta1"].dtype == np.float64 and r.units["ee_x"] == "m"
    df = r.to_pandas()
    assert list(df.columns) == r.columns and np.array_equal(df["theta2"].to_numpy(), r["theta2"])
    with pytest.raises(KeyError, match="theta3"):
        r["theta3"]


def test_save_writes_what_the_cli_writes(cli: Path, tmp_path: Path) -> None:
    sets = ["--set", "simulation.end_time=0.5", "--set", "model.kind=tt"]
    done = run_cli(cli, "run", *sets, "--out", str(tmp_path / "cli"), "--quiet")
    assert done.returncode == 0, done.stderr
    r = flexarm.run(set={"simulation.end_time": 0.5, "model.kind": "tt"})
    out = r.save(tmp_path / "py")
    assert out == tmp_path / "py"
    cli_files = sorted(p.relative_to(tmp_path / "cli") for p in (tmp_path / "cli").rglob("*"))
    py_files = sorted(p.relative_to(out) for p in out.rglob("*"))
    assert py_files == cli_files and Path("plots") in py_files
    for name in ("timeseries.csv", "scenario.toml"):
        assert (out / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name
    import json

    a = json.loads((out / "summary.json").read_text())
    b = json.loads((tmp_path / "cli" / "summary.json").read_text())
    for volatile in ("command_line", "stats"):
        a.pop(volatile), b.pop(volatile)
    assert a == b
    # An existing output folder is replaced; a folder that is not one is refused.
    r.save(out)
    (tmp_path / "mine").mkdir()
    (tmp_path / "mine" / "notes.txt").write_text("keep")
    with pytest.raises(flexarm.ScenarioError, match="not a flexarm output"):
        r.save(tmp_path / "mine")
    assert [p.name for p in (tmp_path / "mine").iterdir()] == ["notes.txt"]


def test_default_scenario_is_the_cli_text(cli: Path) -> None:
    done = run_cli(cli, "scenario")
    assert done.returncode == 0 and flexarm.default_scenario() == done.stdout


def test_modes_is_the_cli_json(cli: Path) -> None:
    import json

    args = ["--set", "model.kind=ttfel", "--set", "model.bending_modes=2"]
    done = run_cli(cli, "modes", *args, "--json")
    assert done.returncode == 0, done.stderr
    m = flexarm.modes(set={"model.kind": "ttfel", "model.bending_modes": 2})
    assert m == json.loads(done.stdout)
    assert len(m["arm_locked"]["omega_rad_s"]) == 4


def test_a_failed_simulation_carries_the_partial_run(cli: Path, tmp_path: Path) -> None:
    sets = {"simulation.max_steps": 20, **NO_PLOTS}
    with pytest.raises(flexarm.SimulationError) as info:
        flexarm.run(set=sets)
    partial = info.value.run
    assert isinstance(partial, flexarm.Run) and not partial.complete
    assert partial.summary["partial"] is True and "maximum number of steps" in str(info.value)
    done = run_cli(cli, "run", "--set", "simulation.max_steps=20", "--set", "outputs.plots=false",
                   "--out", str(tmp_path / "cli"), "--quiet")
    assert done.returncode == 1
    _, values = read_csv(tmp_path / "cli" / "timeseries.csv")
    assert same_bits(partial._table, values)


def test_a_rust_panic_becomes_an_exception() -> None:
    with pytest.raises(flexarm.SimulationError, match="panicked: boom"):
        flexarm._native._panic_for_test("boom")
