"""Type stubs of the extension module ``flexarm._native`` (built from crates/flexarm-py)."""

import os
from typing import Any, Mapping, final

import numpy as np
import numpy.typing as npt
from typing_extensions import Self

__all__ = [
    "__version__", "ScenarioError", "SimulationError", "COLUMNS", "UNITS", "RunData",
    "SweepPlan", "Arm", "run", "default_scenario", "modes_json", "sweep_plan",
    "sweep_run_all", "sweep_run_point", "csv_text", "_panic_for_test",
]

__version__: str
COLUMNS: list[str]
UNITS: list[str]

class ScenarioError(ValueError):
    """Bad input: the message is the command line's (the key, the value, what is allowed)."""

class SimulationError(RuntimeError):
    """A numerical failure; ``run`` holds the partial Run when there is one (else None)."""

    run: Any

@final
class RunData:
    @property
    def columns(self) -> list[str]: ...
    @property
    def units(self) -> list[str]: ...
    @property
    def coordinates(self) -> list[str]: ...
    def table(self) -> npt.NDArray[np.float64]: ...
    def states(self) -> npt.NDArray[np.float64]: ...
    @property
    def summary_json(self) -> str: ...
    @property
    def scenario_text(self) -> str: ...
    @property
    def failure(self) -> str | None: ...
    def save(self, out: str | os.PathLike[str]) -> str: ...

@final
class SweepPlan:
    @property
    def header(self) -> list[str]: ...
    @property
    def points(self) -> list[tuple[list[str], str]]: ...

_Source = str | os.PathLike[str] | dict[str, Any] | None
_Sets = Mapping[str, Any] | None
_Vector = npt.ArrayLike

def run(scenario: _Source = None, set: _Sets = None) -> RunData: ...
def default_scenario() -> str: ...
def modes_json(scenario: _Source = None, set: _Sets = None) -> str: ...
def sweep_plan(
    scenario: _Source, set: _Sets, grid: dict[str, Any], jobs: int | None = None
) -> SweepPlan: ...
def sweep_run_all(plan: SweepPlan, jobs: int | None = None) -> list[list[str]]: ...
def sweep_run_point(text: str, values: list[str]) -> list[str]: ...
def csv_text(header: list[str], rows: list[list[str]]) -> str: ...
def _panic_for_test(message: str) -> None: ...

@final
class Arm:
    """The dynamics of a scenario's arm model, ``M(q) qddot + h(q, qdot) = [tau, 0, ...]``.

    SI units: q holds joint angles (rad) and elastic coordinates (m, rad); tau the joint
    torques (N m). Everything is the library's exact model (derivatives by AD).
    """

    def __new__(cls, scenario: _Source = None, *, set: _Sets = None) -> Self: ...
    @property
    def dof(self) -> int:
        """Number of generalized coordinates."""
    @property
    def coordinates(self) -> list[str]:
        """Names of the generalized coordinates, in order."""
    def mass_matrix(self, q: _Vector) -> npt.NDArray[np.float64]:
        """M(q), dof x dof, symmetric positive definite."""
    def bias(self, q: _Vector, qd: _Vector) -> npt.NDArray[np.float64]:
        """h(q, qdot): Coriolis, gravity, elastic and damping forces."""
    def forward_dynamics(self, q: _Vector, qd: _Vector, tau: _Vector) -> npt.NDArray[np.float64]:
        """qddot = M^-1 ([tau, 0, ...] - h)."""
    def energy(self, q: _Vector, qd: _Vector) -> float:
        """Total energy T + V (J)."""
    def energy_parts(self, q: _Vector, qd: _Vector) -> dict[str, float]:
        """Kinetic, gravity and elastic energy and their total (J)."""
    def static_equilibrium(self, theta: _Vector) -> npt.NDArray[np.float64]:
        """q at rest under gravity with the joints held at theta (rad)."""
    def linearize(
        self, q: _Vector, qd: _Vector | None = None, tau: _Vector | None = None
    ) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
        """(A, B) of xdot = A x + B tau about (q, qd, tau), x = [q, qd], exact (AD);
        qd defaults to zero, tau to the joint rows of h(q, qd)."""
