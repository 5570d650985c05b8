"""sdps — Six Degree-of-freedom Performance Simulator for hybrid sounding rockets.

The physics runs in a Rust core (``sdps._core``); this package is the Python
face: the environment models (:mod:`sdps.env`), the command-line tool
(:mod:`sdps.cli`) and, as they land, flights, Monte Carlo runs and plots.
Every error it raises on purpose is an :class:`SdpsError` (see :mod:`sdps.errors`).
"""

import os as _os
from pathlib import Path as _Path

# The motor database shipped with the package: the core finds `motor.designation` there
# (after a team's own folder in $SDPS_MOTOR_DIR).
_os.environ.setdefault("SDPS_MOTOR_DB", str(_Path(__file__).resolve().parent / "data" / "motors"))

from sdps._core import __version__  # noqa: E402
from sdps.errors import FileFormatError, InputError, SdpsError, SimulationError
from sdps import aero, env, vehicle
from sdps.flight import Case, Flight, case_schema, load_case, simulate
from sdps.montecarlo import MonteCarloResult, monte_carlo, sweep
from sdps.motor import StaticFire, static_fire
from sdps.report.compare import compare
# Callable packages: sdps.optimize(case) runs a study, sdps.sensitivity(case) a sensitivity analysis.
from sdps import optimize, sensitivity  # noqa: E402

__all__ = [
    "__version__",
    "env",
    "vehicle",
    "aero",
    "Case",
    "Flight",
    "load_case",
    "simulate",
    "monte_carlo",
    "sweep",
    "MonteCarloResult",
    "compare",
    "optimize",
    "sensitivity",
    "static_fire",
    "StaticFire",
    "case_schema",
    "SdpsError",
    "InputError",
    "FileFormatError",
    "SimulationError",
]
