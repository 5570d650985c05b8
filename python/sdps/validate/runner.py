"""Runs the validation suite (all of it, or ``--quick``) and writes its report."""

from __future__ import annotations

import time
import traceback
import warnings
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Sequence

from sdps.validate.registry import (ERROR, FAILED, OK, SKIPPED, Case, CaseResult, Context, Skip, cases,
                                    shared_root, source_root)


@dataclass
class SuiteResult:
    """Every case's result, with what was run and how long it took."""

    results: list[CaseResult]
    quick: bool
    elapsed_s: float
    root: Path
    shared: Path | None
    out: Path
    files: list[Path] = field(default_factory=list)

    def count(self, status: str) -> int:
        return sum(r.status == status for r in self.results)

    @property
    def passed(self) -> bool:
        """True when no case failed or raised (skipped cases do not fail the suite)."""
        return self.count(FAILED) == 0 and self.count(ERROR) == 0


def select(quick: bool, only: Sequence[str] | None = None) -> list[Case]:
    """The cases to run: all, the quick set, or those whose name or family is in ``only``."""
    chosen = [c for c in cases() if c.quick or not quick]
    if only:
        known = {c.name for c in cases()} | {c.family for c in cases()}
        unknown = [o for o in only if o not in known]
        if unknown:
            from sdps.errors import InputError

            raise InputError(f"--case {', '.join(unknown)}: no such case or family (`sdps validate --list`)")
        chosen = [c for c in cases() if c.name in only or c.family in only]
    return chosen


def run_suite(out: str | Path, *, quick: bool = False, only: Sequence[str] | None = None, plots: bool = True,
              progress: Callable[[CaseResult], None] | None = None) -> SuiteResult:
    """Runs the chosen cases, writes ``report.md``, ``report.json`` (and ``plots/``) in ``out``."""
    import matplotlib

    matplotlib.use("Agg")
    from sdps.validate.report import write_report

    root = source_root()
    if not (root / "examples" / "nasa").is_dir():
        from sdps.errors import InputError

        raise InputError(f"sdps validate reads the source checkout's examples/ and validation/ folders: {root} has "
                         "none (set SDPS_SOURCE_ROOT to a checkout)")
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    ctx = Context(root=root, shared=shared_root(root), out=out, quick=quick, plots=plots)
    start = time.perf_counter()
    results = []
    for c in select(quick, only):
        result = CaseResult(c.name, c.family, c.title)
        t0 = time.perf_counter()
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")  # an imported design's notes; the flights' own warnings are kept
                c.run(ctx, result)
        except Skip as exc:
            result.skipped = str(exc)
        except Exception as exc:  # a case that cannot run is reported, and the others still run
            result.error = f"{type(exc).__name__}: {exc}"
            result.data["traceback"] = traceback.format_exc(limit=6)
        result.elapsed_s = time.perf_counter() - t0
        results.append(result)
        if progress:
            progress(result)
    suite = SuiteResult(results, quick, time.perf_counter() - start, root, ctx.shared, out)
    suite.files = write_report(suite)
    return suite


__all__ = ["run_suite", "select", "SuiteResult", "OK", "FAILED", "ERROR", "SKIPPED"]
