"""Subcommands of the ``sdps`` tool, one module each.

Each module defines ``register(subparsers)``, which adds its parser and sets
``func`` to a function taking the parsed arguments and returning an exit code.
"""

from sdps.commands import (aero, atmosphere, import_ork, montecarlo, motor, motors, new, plot, run, schema, sweep,
                           validate, vehicle, weather)
from sdps.commands import optimize, sensitivity
from sdps.commands import report

MODULES = [run, new, import_ork, plot, vehicle, aero, motor, motors, montecarlo, sweep, schema, atmosphere, weather,
           validate, optimize, sensitivity, report]
