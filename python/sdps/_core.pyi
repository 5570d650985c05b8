# Types of the Rust extension `sdps._core` (crates/sdps-py/src/lib.rs).
# tests/test_typing.py checks this file against the built module (mypy.stubtest).

from collections.abc import Sequence
from typing import Any, final

import numpy as np
import numpy.typing as npt

from sdps.errors import FileFormatError as FileFormatError
from sdps.errors import InputError as InputError
from sdps.errors import SdpsError as SdpsError
from sdps.errors import SimulationError as SimulationError

__all__ = [
    "Case",
    "load_case_file",
    "load_case_json",
    "case_schema",
    "simulate",
    "Plan",
    "monte_carlo_plan",
    "sweep_plan",
    "vehicle_report",
    "estimate_aero",
    "estimate_aero_geometry",
    "static_fire",
    "curve_file",
    "__version__",
    "SdpsError",
    "InputError",
    "FileFormatError",
    "SimulationError",
    "atmosphere",
    "gravity",
    "geodetic_to_ecef",
    "ecef_to_geodetic",
]

__version__: str

_Floats = npt.NDArray[np.float64]

@final
class Case:
    """A checked case, ready to fly."""

    @property
    def name(self) -> str: ...
    @property
    def base_dir(self) -> str: ...
    def to_json(self) -> str: ...

@final
class Plan:
    """A checked Monte Carlo or sweep plan on a case."""

    @property
    def samples(self) -> int: ...
    @property
    def input_names(self) -> list[str]: ...
    def run(self, indices: Sequence[int], threads: int = 0) -> tuple[list[str], dict[str, Any]]: ...

def load_case_file(path: str) -> Case: ...
def load_case_json(text: str, base_dir: str) -> Case: ...
def case_schema() -> str: ...
def simulate(case: Case, record: bool = True) -> dict[str, Any]:
    """The flight as a dict: ``columns`` (the history's names), ``history`` (a float
    array of len(columns) x rows, each column contiguous, owning the core's buffer),
    ``summary`` and ``events`` (JSON text), ``end_reason``, ``phases``, ``failed``,
    ``bodies`` (dicts of the same keys)."""
    ...
def monte_carlo_plan(case: Case, samples: int | None = None, seed: int | None = None) -> Plan: ...
def sweep_plan(case: Case, sets_json: str) -> Plan: ...
def vehicle_report(case: Case) -> str: ...
def estimate_aero(case: Case) -> dict[str, Any]: ...
def estimate_aero_geometry(
    geometry_json: str,
    reference_area_m2: float,
    reference_diameter_m: float,
    cg_station_m: float,
    mach: Sequence[float],
    altitude_m: float = 0.0,
) -> dict[str, _Floats]: ...
def static_fire(case: Case, ambient_pressure_pa: float | None = None) -> dict[str, Any]: ...
def curve_file(path: str) -> list[dict[str, Any]]: ...
def atmosphere(
    altitude_m: _Floats,
    temperature_offset_k: float = 0.0,
    sea_level_pressure_pa: float | None = None,
) -> dict[str, _Floats]: ...
def gravity(
    latitude_deg: _Floats,
    altitude_m: _Floats,
    model: str = "normal",
    longitude_deg: _Floats | None = None,
) -> tuple[_Floats, _Floats]: ...
def geodetic_to_ecef(latitude_deg: _Floats, longitude_deg: _Floats, altitude_m: _Floats) -> _Floats: ...
def ecef_to_geodetic(x_m: _Floats, y_m: _Floats, z_m: _Floats) -> tuple[_Floats, _Floats, _Floats]: ...
