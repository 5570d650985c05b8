"""The validation suite's cases and results.

A *case* is one verification or validation question (a NASA check case, a measured flight, an
OpenRocket design, a figure of the paper, a physical invariant). It runs as a function of a
:class:`Context` and returns a :class:`CaseResult`: one :class:`Check` per compared number (the
reference and its source, the sdps value, the difference, the tolerance and why it is that,
pass or fail), the plots it drew, and the numbers behind them.

Cases register themselves with :func:`case`; :func:`cases` lists them in suite order.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable

#: The families, in report order.
FAMILIES = {
    "nasa": "NASA TM-2015-218675 atmospheric check cases (verification)",
    "flights": "Measured flights (validation)",
    "openrocket": "OpenRocket 24.12 example designs (code-to-code)",
    "paper": "The paper's figures and tables (reproduction)",
    "invariants": "Physical invariants and integrator orders (verification)",
}

#: A check's outcome. "documented" is a difference the project knows and explains (named in the
#: check's note and in docs/validation): it is shown, but does not fail the suite.
PASS, FAIL, DOCUMENTED = "pass", "fail", "documented"
#: A case's status: its checks all pass (or are documented), one fails, it could not run
#: (an exception), or it was skipped (reference data absent, an optional package missing).
OK, FAILED, ERROR, SKIPPED = "pass", "fail", "error", "skip"


@dataclass
class Check:
    """One compared number."""

    quantity: str
    value: float
    reference: float
    source: str
    tolerance: float
    justification: str
    unit: str = ""
    relative: bool = False
    documented: bool = False
    note: str = ""

    @property
    def difference(self) -> float:
        """sdps minus the reference (relative to it when the tolerance is relative)."""
        d = self.value - self.reference
        return d / abs(self.reference) if self.relative and self.reference != 0 else d

    @property
    def outcome(self) -> str:
        ok = math.isfinite(self.value) and abs(self.difference) <= self.tolerance
        if ok:
            return PASS
        return DOCUMENTED if self.documented else FAIL

    def to_dict(self) -> dict[str, Any]:
        return {"quantity": self.quantity, "unit": self.unit, "value": _num(self.value),
                "reference": _num(self.reference), "source": self.source,
                "difference": _num(self.difference), "relative": self.relative,
                "tolerance": self.tolerance, "justification": self.justification,
                "outcome": self.outcome, "note": self.note}


def _num(x: float) -> float | None:
    """JSON has no NaN: a missing number is null."""
    return float(x) if x is not None and math.isfinite(x) else None


@dataclass
class CaseResult:
    """What one case found."""

    name: str
    family: str
    title: str
    checks: list[Check] = field(default_factory=list)
    plots: list[Path] = field(default_factory=list)
    data: dict[str, Any] = field(default_factory=dict)
    notes: list[str] = field(default_factory=list)
    skipped: str = ""
    error: str = ""
    elapsed_s: float = 0.0

    def check(self, quantity: str, value: float, reference: float, *, source: str, tolerance: float,
              justification: str, unit: str = "", relative: bool = False, documented: bool = False,
              note: str = "") -> Check:
        """Adds a compared number and returns it."""
        c = Check(quantity, float(value), float(reference), source, float(tolerance), justification, unit,
                  relative, documented, note)
        self.checks.append(c)
        return c

    @property
    def status(self) -> str:
        if self.error:
            return ERROR
        if self.skipped:
            return SKIPPED
        if any(c.outcome == FAIL for c in self.checks):
            return FAILED
        return OK if self.checks else SKIPPED

    def to_dict(self) -> dict[str, Any]:
        return {"name": self.name, "family": self.family, "title": self.title, "status": self.status,
                "skipped": self.skipped, "error": self.error, "elapsed_s": round(self.elapsed_s, 3),
                "notes": self.notes, "plots": [p.name for p in self.plots],
                "checks": [c.to_dict() for c in self.checks], "data": self.data}


class Skip(Exception):
    """Raised by a case that cannot run here (its reference data or a package is absent)."""


@dataclass
class Context:
    """Where a case finds its inputs and puts its outputs."""

    root: Path                  # the source checkout (examples/, validation/, crates/)
    shared: Path | None         # ../shared/validation, or None when it is absent
    out: Path                   # the report folder; each case's plots go in out/plots
    quick: bool = False
    plots: bool = True

    def plot_path(self, case: str, what: str) -> Path:
        folder = self.out / "plots"
        folder.mkdir(parents=True, exist_ok=True)
        return folder / f"{case}-{what}.png"

    def need_shared(self, *parts: str) -> Path:
        """A path under ../shared/validation; skips the case when it is absent (CI has none)."""
        if self.shared is None or not (self.shared.joinpath(*parts)).exists():
            raise Skip(f"../shared/validation/{'/'.join(parts)} is absent (reference data kept outside "
                       "the repository; see docs/validation/README.md)")
        return self.shared.joinpath(*parts)


@dataclass
class Case:
    """A registered case."""

    name: str
    family: str
    title: str
    run: Callable[[Context, CaseResult], None]
    quick: bool
    cost_s: float               # about how long it takes on this 2-core machine (for the --quick choice)


_CASES: list[Case] = []


def case(name: str, family: str, title: str, *, quick: bool = False, cost_s: float = 1.0):
    """Registers ``run(context, result)`` as a case of the suite (``quick``: also in ``--quick``)."""
    if family not in FAMILIES:
        raise ValueError(f"family {family!r}: expected one of {', '.join(FAMILIES)}")

    def wrap(run: Callable[[Context, CaseResult], None]):
        if any(c.name == name for c in _CASES):
            raise ValueError(f"case {name!r} is registered twice")
        _CASES.append(Case(name, family, title, run, quick, cost_s))
        return run

    return wrap


def cases() -> list[Case]:
    """Every registered case, family by family in report order."""
    from sdps.validate import flights, invariants, nasa, openrocket, paper  # noqa: F401  (they register)

    order = list(FAMILIES)
    return sorted(_CASES, key=lambda c: order.index(c.family))


def source_root() -> Path:
    """The source checkout the suite reads (``$SDPS_SOURCE_ROOT``, else the one this package is in)."""
    env = os.environ.get("SDPS_SOURCE_ROOT")
    root = Path(env) if env else Path(__file__).resolve().parents[3]
    return root


def shared_root(root: Path) -> Path | None:
    """../shared/validation next to the checkout (``$SDPS_SHARED_VALIDATION`` overrides), or None."""
    env = os.environ.get("SDPS_SHARED_VALIDATION")
    path = Path(env) if env else root.parent / "shared" / "validation"
    return path if path.is_dir() else None
