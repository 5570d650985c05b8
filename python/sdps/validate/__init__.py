"""``sdps validate``: every verification and validation case of sdps in one run, with a report.

>>> from sdps.validate import run_suite
>>> suite = run_suite("out/validate", quick=True)      # doctest: +SKIP
>>> suite.passed, [f.name for f in suite.files]        # doctest: +SKIP

The families (one module each): :mod:`sdps.validate.nasa` (NASA's 6-DOF check cases),
:mod:`sdps.validate.flights` (measured flights), :mod:`sdps.validate.openrocket` (OpenRocket's
example designs), :mod:`sdps.validate.paper` (the paper's figures and tables) and
:mod:`sdps.validate.invariants` (conservation laws, Kepler, integrator orders). See
docs/validation/README.md.
"""

from sdps.validate.registry import Case, CaseResult, Check, Context, cases
from sdps.validate.runner import SuiteResult, run_suite, select

__all__ = ["run_suite", "select", "cases", "SuiteResult", "Case", "CaseResult", "Check", "Context"]
