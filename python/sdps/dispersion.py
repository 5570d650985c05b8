"""Statistics of a Monte Carlo table: per-column moments and percentiles, and
landing-dispersion ellipses with the circular error probable.

Ellipses. For impact points with mean m and covariance C (east, north), the
squared Mahalanobis distance d^2 = (x - m)^T C^-1 (x - m) of a bivariate normal
is chi-square distributed with 2 degrees of freedom, whose CDF is
F(k^2) = 1 - exp(-k^2 / 2). The ellipse holding a fraction p of the points is
therefore d^2 = k^2 with k^2 = -2 ln(1 - p): k = 1.177 (50 %), 2.448 (95 %),
3.409 (99.7 %), not the 1-D 1/2/3-sigma rule (which would cover only 39 %,
86 % and 99 % in 2-D). Its semi-axes are k sqrt(lambda_i) along the
eigenvectors of C. (Johnson & Wichern, Applied Multivariate Statistical
Analysis, 6th ed., result 4.7.)

CEP: the radius of the circle about the mean impact point that holds half of
the impact points, taken empirically (the median radial distance), together
with the same about the pad.
"""

from __future__ import annotations

import math
from typing import Iterable, Sequence

import numpy as np
import pandas as pd

__all__ = ["summarize", "ellipse", "ellipse_coverage", "COVERAGES", "PERCENTILES", "format_summary"]

COVERAGES = (0.50, 0.95, 0.997)
PERCENTILES = (1, 5, 25, 50, 75, 95, 99)

#: Outcome columns, in the order the text summary shows them.
MAIN_OUTCOMES = (
    "apogee_agl_m", "apogee_time_s", "max_mach", "max_speed_m_s", "max_dynamic_pressure_pa",
    "max_acceleration_m_s2", "burnout_speed_m_s", "burnout_altitude_agl_m", "rail_exit_speed_m_s",
    "impact_distance_m", "impact_bearing_deg", "impact_east_m", "impact_north_m", "flight_time_s",
    "max_angle_of_attack_deg",
)


def column_stats(x: Iterable[float]) -> dict:
    """count, mean, sd (n - 1), min, max and percentiles of the finite values."""
    a = np.asarray(list(x) if not isinstance(x, (np.ndarray, pd.Series)) else x, dtype=float)
    a = a[np.isfinite(a)]
    out = {"count": int(a.size)}
    if a.size == 0:
        return out
    out.update({"mean": float(a.mean()), "sd": float(a.std(ddof=1)) if a.size > 1 else 0.0,
                "min": float(a.min()), "max": float(a.max())})
    for p, v in zip(PERCENTILES, np.percentile(a, PERCENTILES)):
        out[f"p{p}"] = float(v)
    return out


def ellipse(points: np.ndarray, coverage: float) -> dict:
    """The coverage ellipse of 2-D points (columns east, north), from their covariance."""
    pts = np.asarray(points, dtype=float)
    mean = pts.mean(axis=0)
    cov = np.cov(pts, rowvar=False)
    evals, evecs = np.linalg.eigh(cov)          # ascending
    k2 = -2.0 * math.log(1.0 - coverage)        # chi-square, 2 dof, quantile p
    major = evecs[:, 1]
    # Orientation of the major axis as a bearing, deg clockwise from north (0-180).
    bearing = math.degrees(math.atan2(major[0], major[1])) % 180.0
    return {"coverage": coverage, "k": math.sqrt(k2),
            "semi_major_m": float(math.sqrt(k2 * max(evals[1], 0.0))),
            "semi_minor_m": float(math.sqrt(k2 * max(evals[0], 0.0))),
            "major_axis_bearing_deg": float(bearing),
            "center_east_m": float(mean[0]), "center_north_m": float(mean[1])}


def ellipse_coverage(points: np.ndarray, coverage: float) -> float:
    """The fraction of the points inside their own coverage ellipse."""
    pts = np.asarray(points, dtype=float)
    d = pts - pts.mean(axis=0)
    inv = np.linalg.inv(np.cov(pts, rowvar=False))
    m2 = np.einsum("ij,jk,ik->i", d, inv, d)
    return float(np.mean(m2 <= -2.0 * math.log(1.0 - coverage)))


def body_names(table: pd.DataFrame) -> list[str]:
    """A staged vehicle's dropped stages, from their landing columns (``<stage>.impact_east_m``)."""
    return [c[: -len(".impact_east_m")] for c in table.columns if c.endswith(".impact_east_m")]


def landing(table: pd.DataFrame, body: str | None = None) -> dict | None:
    """Landing ellipses and CEP of the samples that reached the ground (of a dropped stage ``body``)."""
    if body is not None:
        prefix = f"{body}."
        cols = {c: c[len(prefix):] for c in table.columns if c.startswith(prefix)}
        table = table[list(cols)].rename(columns=cols)
    ok = table[np.isfinite(table["impact_east_m"]) & np.isfinite(table["impact_north_m"])]
    if len(ok) < 3:
        return None
    pts = ok[["impact_east_m", "impact_north_m"]].to_numpy()
    cov = np.cov(pts, rowvar=False)
    centre = pts.mean(axis=0)
    out = {"count": int(len(ok)),
           "mean_east_m": float(centre[0]), "mean_north_m": float(centre[1]),
           "covariance_m2": cov.tolist(),
           "cep_m": float(np.median(np.hypot(*(pts - centre).T))),
           "cep_about_pad_m": float(np.median(np.hypot(*pts.T))),
           "ellipses": []}
    if np.linalg.matrix_rank(cov) == 2:
        for p in COVERAGES:
            e = ellipse(pts, p)
            e["empirical_coverage"] = ellipse_coverage(pts, p)
            out["ellipses"].append(e)
    if "under_canopy" in ok:
        out["under_canopy"] = int(ok["under_canopy"].sum())
        out["ballistic"] = int((~ok["under_canopy"].astype(bool)).sum())
    return out


def summarize(table: pd.DataFrame, inputs: Sequence[str] = (), ellipses: bool = True) -> dict:
    """Summary statistics of a Monte Carlo (or sweep) table."""
    numeric = [c for c in table.columns
               if c not in ("sample", "status", "reason", "steps") and not c.startswith("fail.")
               and pd.api.types.is_numeric_dtype(table[c]) and not pd.api.types.is_bool_dtype(table[c])]
    summary = {
        "status": {str(k): int(v) for k, v in table["status"].value_counts().items()},
        "inputs": {c: column_stats(table[c]) for c in inputs if c in numeric},
        "outcomes": {c: column_stats(table[c]) for c in numeric if c not in inputs},
        "failures": {c[5:]: int(table[c].sum()) for c in table.columns if c.startswith("fail.")},
    }
    if ellipses:
        summary["landing"] = landing(table)
        bodies = {b: landing(table, b) for b in body_names(table)}
        if bodies:
            summary["bodies_landing"] = bodies
    return summary


def format_summary(summary: dict, columns: Sequence[str] = MAIN_OUTCOMES) -> str:
    """The summary as a text table (and the landing ellipses)."""
    lines = []
    head = f"{'quantity':<28}{'n':>6}{'mean':>13}{'sd':>12}{'min':>13}{'p5':>13}{'p50':>13}{'p95':>13}{'max':>13}"
    lines.append(head)
    lines.append("-" * len(head))
    rows = [(k, v) for k, v in summary.get("inputs", {}).items()]
    rows += [(k, summary["outcomes"][k]) for k in columns if k in summary.get("outcomes", {})]
    for name, s in rows:
        if s.get("count", 0) == 0:
            lines.append(f"{name:<28}{0:>6}")
            continue
        vals = "".join(f"{s[k]:>13.6g}" if k != "sd" else f"{s[k]:>12.4g}"
                       for k in ("mean", "sd", "min", "p5", "p50", "p95", "max"))
        lines.append(f"{name:<28}{s['count']:>6}{vals}")
    status = ", ".join(f"{k}: {v}" for k, v in summary.get("status", {}).items())
    lines.append(f"\nstatus: {status}")
    if summary.get("failures"):
        lines.append("injected failures: " + ", ".join(f"{k}: {v}" for k, v in summary["failures"].items()))
    landings = [("landing", summary.get("landing"))]
    landings += [(f"{name} landing", v) for name, v in (summary.get("bodies_landing") or {}).items()]
    for label, land in landings:
        if not land:
            continue
        lines.append(f"{label} ({land['count']} impacts): mean point {land['mean_east_m']:,.0f} m east, "
                     f"{land['mean_north_m']:,.0f} m north of the pad; CEP {land['cep_m']:,.0f} m about it "
                     f"({land['cep_about_pad_m']:,.0f} m about the pad)")
        for e in land["ellipses"]:
            lines.append(f"  {100 * e['coverage']:5.1f} % ellipse (k = {e['k']:.3f}): semi-axes "
                         f"{e['semi_major_m']:,.0f} x {e['semi_minor_m']:,.0f} m, major axis bearing "
                         f"{e['major_axis_bearing_deg']:.1f} deg; holds {100 * e['empirical_coverage']:.1f} %")
    return "\n".join(lines)
