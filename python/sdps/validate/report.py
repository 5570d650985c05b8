"""The validation report: Markdown for a reviewer, JSON of every number."""

from __future__ import annotations

import datetime as _dt
import json
import math
import platform
from pathlib import Path
from typing import TYPE_CHECKING

import sdps
from sdps.validate.registry import DOCUMENTED, ERROR, FAIL, FAILED, FAMILIES, OK, SKIPPED, Check

if TYPE_CHECKING:
    from sdps.validate.runner import SuiteResult

STATUS_TEXT = {OK: "PASS", FAILED: "FAIL", ERROR: "ERROR", SKIPPED: "skipped"}
OUTCOME_TEXT = {"pass": "pass", FAIL: "**FAIL**", DOCUMENTED: "differs (documented)"}


def fmt(x: float | None, digits: int = 10) -> str:
    """A number in a table: up to ``digits`` significant figures, - when missing."""
    if x is None or not math.isfinite(x):
        return "-"
    if x == 0:
        return "0"
    if abs(x) >= 1e10 or abs(x) < 1e-4:
        return f"{x:.4e}"
    return f"{x:.{digits}g}"


def difference_text(c: Check) -> str:
    d = c.difference
    if c.relative:
        return f"{100 * d:+.3g} %" if math.isfinite(d) else "-"
    return f"{d:+.3g}" if math.isfinite(d) else "-"


def tolerance_text(c: Check) -> str:
    return f"{100 * c.tolerance:.3g} %" if c.relative else f"{c.tolerance:.3g}"


def git_revision(root: Path) -> str:
    """The checkout's commit (and whether it has local changes), or '' outside git."""
    import subprocess

    try:
        rev = subprocess.run(["git", "-C", str(root), "rev-parse", "--short=12", "HEAD"], capture_output=True,
                             text=True, timeout=10).stdout.strip()
        dirty = subprocess.run(["git", "-C", str(root), "status", "--porcelain", "--untracked-files=no"],
                               capture_output=True, text=True, timeout=10).stdout.strip()
        return rev + (" (with local changes)" if dirty and rev else "")
    except (OSError, subprocess.SubprocessError):
        return ""


def markdown(suite: "SuiteResult") -> str:
    when = _dt.datetime.now(_dt.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    lines = [f"# sdps validation report{' (quick)' if suite.quick else ''}", "",
             f"sdps {sdps.__version__}, source {git_revision(suite.root) or suite.root}, {when}, "
             f"Python {platform.python_version()} on {platform.machine()}; {suite.elapsed_s:.0f} s.",
             f"Reference data outside the repository (../shared/validation): "
             f"{'found' if suite.shared else 'absent: the cases that need it are skipped'}.", "",
             f"**{'PASS' if suite.passed else 'FAIL'}**: {suite.count(OK)} cases pass, {suite.count(FAILED)} fail, "
             f"{suite.count(ERROR)} could not run, {suite.count(SKIPPED)} skipped. A check passes when "
             "|sdps - reference| <= tolerance (relative where the tolerance is in %); \"differs (documented)\" "
             "is a known difference explained in its note and in docs/validation, shown but not failing.", "",
             "| family | case | status | checks | time (s) |", "|---|---|---|---|---|"]
    for r in suite.results:
        passed = sum(c.outcome == "pass" for c in r.checks)
        documented = sum(c.outcome == DOCUMENTED for c in r.checks)
        counts = f"{passed}/{len(r.checks)}" + (f" ({documented} documented)" if documented else "")
        lines.append(f"| {r.family} | [{r.name}](#{r.name}) | {STATUS_TEXT[r.status]} | {counts} | {r.elapsed_s:.1f} |")
    for family, title in FAMILIES.items():
        members = [r for r in suite.results if r.family == family]
        if not members:
            continue
        lines += ["", f"## {title}"]
        for r in members:
            lines += ["", f"<a id=\"{r.name}\"></a>", f"### {r.name}: {r.title}", "",
                      f"Status: **{STATUS_TEXT[r.status]}** ({r.elapsed_s:.1f} s)."]
            if r.skipped:
                lines.append(f"Skipped: {r.skipped}")
            if r.error:
                lines.append(f"Could not run: `{r.error}`")
            for n in r.notes:
                lines += ["", n]
            if r.checks:
                # Each tolerance's reason once, numbered: cases compare many numbers against one band.
                reasons: list[str] = []
                lines += ["", "| quantity | sdps | reference | difference | tolerance | outcome | reference source "
                              "| why |", "|---|---|---|---|---|---|---|---|"]
                for c in r.checks:
                    if c.justification not in reasons:
                        reasons.append(c.justification)
                    unit = f" ({c.unit})" if c.unit else ""
                    note = f" {c.note}" if c.note else ""
                    lines.append(f"| {c.quantity}{unit} | {fmt(c.value)} | {fmt(c.reference)} | {difference_text(c)} | "
                                 f"{tolerance_text(c)} | {OUTCOME_TEXT[c.outcome]} | {c.source} | "
                                 f"[{reasons.index(c.justification) + 1}]{note} |")
                lines += [""] + [f"{i}. {why}" for i, why in enumerate(reasons, start=1)]
            for p in r.plots:
                lines += ["", f"![{p.stem}](plots/{p.name})"]
    return "\n".join(lines) + "\n"


def to_json(suite: "SuiteResult") -> dict:
    return {"sdps_version": sdps.__version__, "source": git_revision(suite.root), "quick": suite.quick,
            "passed": suite.passed, "elapsed_s": round(suite.elapsed_s, 3),
            "shared_validation_found": suite.shared is not None,
            "counts": {s: suite.count(s) for s in (OK, FAILED, ERROR, SKIPPED)},
            "cases": [r.to_dict() for r in suite.results]}


def write_report(suite: "SuiteResult") -> list[Path]:
    """Writes report.md and report.json in the suite's folder; returns their paths."""
    md = suite.out / "report.md"
    md.write_text(markdown(suite))
    js = suite.out / "report.json"
    js.write_text(json.dumps(plain(to_json(suite)), indent=1, allow_nan=False) + "\n")
    return [md, js]


def plain(o):
    """``o`` as JSON values: numpy numbers and arrays as Python ones, NaN and infinities as null."""
    import numpy as np

    if isinstance(o, dict):
        return {str(k): plain(v) for k, v in o.items()}
    if isinstance(o, (list, tuple)):
        return [plain(v) for v in o]
    if isinstance(o, np.ndarray):
        return plain(o.tolist())
    if isinstance(o, np.generic):
        o = o.item()
    if isinstance(o, float) and not math.isfinite(o):
        return None
    if isinstance(o, Path):
        return str(o)
    return o
