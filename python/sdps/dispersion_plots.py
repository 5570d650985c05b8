"""Monte Carlo figures: apogee and landing-distance histograms (the paper's
Figs. 8 and 9), impact points with 50/95/99.7 % ellipses over the site map
(Fig. 7, several configurations overlaid), and descent altitude for a sweep
(Fig. 13).

A run is its per-flight table (pandas DataFrame, one row per sample, with at
least ``sample, impact_north_m, impact_east_m, impact_latitude_deg,
impact_longitude_deg, impact_distance_m, apogee_agl_m, failed``) and its summary
dict (the launch site as ``launch_site``/``launch`` ``{latitude_deg,
longitude_deg}`` or top-level keys; ``ellipses`` as made by
:mod:`sdps.ellipses`, computed from the table when absent).
"""

from __future__ import annotations

import math
import warnings
from pathlib import Path
from typing import Iterable, Mapping, Sequence

import numpy as np
import pandas as pd

from sdps import _core
from sdps.ellipses import DEFAULT_PROBABILITIES, dispersion_ellipses, ellipse_boundary
from sdps.geo import PadFrame
from sdps.plots import NoDataError, _limits, _wind_arrow, save_figures, site_axes

__all__ = ["impact_points", "launch_site", "resolve_ellipses", "histogram", "apogee_histogram",
           "landing_distance_histogram", "dispersion_map", "plot_dispersion", "descent_overlay",
           "save_monte_carlo_plots", "body_runs", "monthly_dispersion_map"]

_RUN_COLORS = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#8c564b", "#e377c2"]
_ELLIPSE_STYLES = {0.5: "-", 0.95: "--", 0.997: ":"}
_ELLIPSE_KEYS = ("probability", "center_north_m", "center_east_m", "semi_major_m", "semi_minor_m", "orientation_deg")


def _table(table) -> pd.DataFrame:
    if table is None or not isinstance(table, pd.DataFrame) or len(table) == 0:
        raise NoDataError("the Monte Carlo run has no samples to plot")
    return table


def _ok(table: pd.DataFrame) -> pd.DataFrame:
    """Samples that did not fail."""
    if "failed" in table:
        return table[~table["failed"].astype(bool)]
    return table


def impact_points(table) -> pd.DataFrame:
    """Rows of samples that did not fail and have a finite impact point."""
    t = _ok(_table(table))
    cols = [c for c in ("impact_north_m", "impact_east_m", "impact_latitude_deg", "impact_longitude_deg") if c in t]
    if len(cols) < 2:
        raise _core.InputError("the Monte Carlo table has no impact_north_m/impact_east_m columns")
    return t[np.isfinite(t[cols].to_numpy(dtype=float)).all(axis=1)]


def launch_site(summary: Mapping | None) -> tuple[float, float]:
    """(latitude_deg, longitude_deg) of the launch site from a Monte Carlo summary."""
    s = summary or {}
    for key in ("launch_site", "launch", "site"):
        site = s.get(key)
        if isinstance(site, Mapping) and "latitude_deg" in site and "longitude_deg" in site:
            return float(site["latitude_deg"]), float(site["longitude_deg"])
    if "latitude_deg" in s and "longitude_deg" in s:
        return float(s["latitude_deg"]), float(s["longitude_deg"])
    raise _core.InputError("the Monte Carlo summary has no launch site: expected launch_site = "
                           "{latitude_deg, longitude_deg}")


def resolve_ellipses(table, summary: Mapping | None = None,
                     probabilities: Iterable[float] = DEFAULT_PROBABILITIES) -> list[dict]:
    """The summary's ellipses if it has them in :mod:`sdps.ellipses` form, else computed from the table."""
    given = (summary or {}).get("ellipses")
    if isinstance(given, Sequence) and given and all(isinstance(e, Mapping) and all(k in e for k in _ELLIPSE_KEYS)
                                                     for e in given):
        return [dict(e) for e in given]
    pts = impact_points(table)
    if len(pts) < 3:
        return []
    return dispersion_ellipses(pts["impact_north_m"], pts["impact_east_m"], probabilities)


def _stats_text(values: np.ndarray, unit: str, scale: float, digits: int) -> str:
    mean, std = float(np.mean(values)), float(np.std(values, ddof=1)) if len(values) > 1 else 0.0
    return (f"n = {len(values)}\nmean {mean * scale:,.{digits}f} {unit}\nσ {std * scale:,.{digits}f} {unit}"
            + (f" ({100 * std / abs(mean):.1f} %)" if mean else ""))


def histogram(table, column: str, xlabel: str, title: str, scale: float = 1.0, unit: str = "",
              digits: int = 1, nominal: float | None = None, bins="auto", ax=None):
    """A histogram of one column over the samples that did not fail, with a normal curve of the same mean and σ."""
    import matplotlib.pyplot as plt

    t = _ok(_table(table))
    if column not in t:
        raise _core.InputError(f"the Monte Carlo table has no {column!r} column")
    values = t[column].to_numpy(dtype=float)
    values = values[np.isfinite(values)]
    if len(values) == 0:
        raise NoDataError(f"no sample has a finite {column}: nothing to plot")
    fig = None
    if ax is None:
        fig, ax = plt.subplots(figsize=(7.0, 4.5))
    x = values * scale
    counts, edges, _ = ax.hist(x, bins=bins, color="#7aa6c2", edgecolor="white", label="samples")
    if len(x) > 1 and np.std(x) > 0:
        mu, sd = float(np.mean(x)), float(np.std(x, ddof=1))
        grid = np.linspace(edges[0], edges[-1], 200)
        width = edges[1] - edges[0]
        ax.plot(grid, len(x) * width * np.exp(-0.5 * ((grid - mu) / sd) ** 2) / (sd * math.sqrt(2 * math.pi)),
                color="k", linewidth=1.0, label="normal, same mean and σ")
        ax.axvline(mu, color="k", linestyle="--", linewidth=0.8)
    if nominal is not None:
        ax.axvline(nominal * scale, color="#c01c28", linewidth=1.2, label="nominal")
    ax.text(0.98, 0.97, _stats_text(values, unit, scale, digits), transform=ax.transAxes, ha="right", va="top",
            fontsize=8, bbox=dict(facecolor="white", alpha=0.8, edgecolor="0.8"))
    ax.set_xlabel(xlabel)
    ax.set_ylabel("samples")
    n_failed = len(table) - len(t)
    ax.set_title(title + (f" ({n_failed} failed samples left out)" if n_failed else ""), fontsize=10)
    ax.legend(fontsize=7, loc="upper left")
    ax.grid(True, linewidth=0.3, axis="y")
    return fig if fig is not None else ax.figure


def _named(title: str, case_name: str | None) -> str:
    return f"{title}\n{case_name}" if case_name else title


def apogee_histogram(table, nominal_m: float | None = None, ax=None, case_name: str | None = None):
    """Histogram of apogee above the pad (the paper's Fig. 8); ``case_name`` goes under the title."""
    return histogram(table, "apogee_agl_m", "apogee above the pad, km", _named("Apogee dispersion", case_name),
                     scale=1e-3, unit="km", digits=2, nominal=nominal_m, ax=ax)


def landing_distance_histogram(table, nominal_m: float | None = None, ax=None, case_name: str | None = None):
    """Histogram of the landing distance from the pad (the paper's Fig. 9); ``case_name`` goes under the title."""
    return histogram(table, "impact_distance_m", "landing distance from the pad, km",
                     _named("Landing distance dispersion", case_name), scale=1e-3, unit="km", digits=2,
                     nominal=nominal_m, ax=ax)


def _runs(runs) -> list[tuple[str, pd.DataFrame, Mapping]]:
    """Normalises a run or runs: (table, summary), {label: (table, summary)} or [(label, table, summary)]."""
    if isinstance(runs, tuple) and len(runs) == 2 and isinstance(runs[0], pd.DataFrame):
        return [("", runs[0], runs[1])]
    if isinstance(runs, Mapping):
        return [(str(k), v[0], v[1]) for k, v in runs.items()]
    out = []
    for r in runs:
        if len(r) != 3:
            raise _core.InputError("each run is (label, table, summary)")
        out.append((str(r[0]), r[1], r[2]))
    if not out:
        raise NoDataError("no Monte Carlo run to plot")
    return out


def dispersion_map(runs, map: bool = True, tiles: bool = False, wind_m_s: tuple[float, float] | None = None,
                   nominal: Mapping | None = None, ax=None, title: str = "Impact dispersion", ellipses: bool = True):
    """Impact points and 50/95/99.7 % ellipses of one or more runs over the site map (the paper's Fig. 7).

    ``runs``: ``(table, summary)``, ``{label: (table, summary)}`` or ``[(label, table, summary), ...]``;
    the first run's launch site centres the map. ``wind_m_s`` = (north, east) draws a wind arrow;
    ``nominal`` a nominal flight's summary (its impact point is marked); ``ellipses=False`` draws
    the points only (a sweep's members are not a random sample). The default title names the case.
    """
    import matplotlib.pyplot as plt

    runs = _runs(runs)
    if title == "Impact dispersion":
        title = _named(title, (runs[0][2] or {}).get("case"))
    lat0, lon0 = launch_site(runs[0][2])
    frame = PadFrame(lat0, lon0, 0.0)
    drawn = []
    for label, table, summary in runs:
        pts = impact_points(table)
        site = launch_site(summary)
        if max(abs(site[0] - lat0), abs(site[1] - lon0)) > 1e-6:
            # Another pad: bring its points into the first run's frame through lat/lon.
            n, e = frame.north_east(pts["impact_latitude_deg"], pts["impact_longitude_deg"])
        else:
            n, e = pts["impact_north_m"].to_numpy(dtype=float), pts["impact_east_m"].to_numpy(dtype=float)
        drawn.append((label, table, summary, np.asarray(n), np.asarray(e), site))
    total = sum(len(d[3]) for d in drawn)
    if total == 0:
        raise NoDataError("the Monte Carlo run has no impact points to plot (every sample failed or the table is empty)")
    fig = None
    if ax is None:
        fig, ax = plt.subplots(figsize=(7.5, 7.5))
    boxes_e, boxes_n = [], []
    ellipse_sets = []
    for label, table, summary, n, e, site in drawn:
        ells = resolve_ellipses(table, summary) if len(n) >= 3 and ellipses else []
        if site != (lat0, lon0) and ells:
            ells = dispersion_ellipses(n, e, [x["probability"] for x in ells])
        ellipse_sets.append(ells)
        boxes_e.append(e)
        boxes_n.append(n)
        for el in ells:
            bn, be = ellipse_boundary(el)
            boxes_e.append(be)
            boxes_n.append(bn)
    xlim, ylim = _limits(np.concatenate(boxes_e) / 1e3, np.concatenate(boxes_n) / 1e3, min_half_km=1.0, pad=0.1)
    site_axes(ax, frame, xlim, ylim, map=map, tiles=tiles)
    ax.plot(0, 0, marker="^", color="k", markersize=9, linestyle="none", zorder=6, label="pad")
    for i, ((label, table, summary, n, e, site), ells) in enumerate(zip(drawn, ellipse_sets)):
        color = _RUN_COLORS[i % len(_RUN_COLORS)]
        failed = len(table) - len(_ok(table))
        name = (label + ": " if label else "") + f"{len(n)} impacts" + (f", {failed} failed" if failed else "")
        ax.scatter(e / 1e3, n / 1e3, s=9, color=color, alpha=0.6, edgecolors="none", zorder=4, label=name)
        for el in ells:
            bn, be = ellipse_boundary(el)
            style = _ELLIPSE_STYLES.get(round(el["probability"], 3), "-.")
            ax.plot(be / 1e3, bn / 1e3, color=color, linewidth=1.3, linestyle=style, zorder=5)
    probabilities = sorted({round(el["probability"], 3) for ells in ellipse_sets for el in ells})
    for p in probabilities:  # one legend entry per probability, in grey: the colours are the runs
        ax.plot([], [], color="0.3", linewidth=1.3, linestyle=_ELLIPSE_STYLES.get(p, "-."),
                label=f"{100 * p:g} % ellipse")
    if nominal and nominal.get("impact_north_m") is not None:
        ax.plot(nominal["impact_east_m"] / 1e3, nominal["impact_north_m"] / 1e3, marker="X", color="k",
                markersize=9, linestyle="none", zorder=6, label="nominal impact")
    if wind_m_s is not None:
        _wind_arrow(ax, float(wind_m_s[0]), float(wind_m_s[1]))
    ax.legend(fontsize=7, loc="best", framealpha=0.85)
    ax.set_title(title, fontsize=10)
    return fig if fig is not None else ax.figure


def plot_dispersion(table, summary, label: str = "", compare: Sequence | None = None, **kwargs):
    """The dispersion map of a run, with other runs ``compare = [(label, table, summary)]`` overlaid."""
    runs = [(label, table, summary)] + list(compare or [])
    return dispersion_map(runs, **kwargs)


def _history_of(item) -> pd.DataFrame:
    h = getattr(item, "history", item)
    if not isinstance(h, pd.DataFrame) or "time_s" not in h or "altitude_agl_m" not in h:
        raise _core.InputError("each sweep member is a Flight or a history DataFrame with time_s and altitude_agl_m")
    return h


def descent_overlay(flights: Mapping[str, object] | Sequence[tuple[str, object]], title: str | None = None,
                    legend_title: str | None = None, ax=None):
    """Altitude against time for several flights, e.g. a sweep of parachute drag coefficients (the paper's Fig. 13).

    ``flights``: ``{label: Flight or history}`` or ``[(label, Flight or history), ...]``.
    """
    import matplotlib.pyplot as plt

    items = list(flights.items()) if isinstance(flights, Mapping) else list(flights)
    if not items:
        raise NoDataError("no flights to overlay")
    fig = None
    if ax is None:
        fig, ax = plt.subplots(figsize=(7.5, 4.8))
    cmap = plt.get_cmap("viridis")
    drawn = 0
    for i, (label, item) in enumerate(items):
        h = _history_of(item)
        if len(h) == 0:
            warnings.warn(f"sweep member {label!r} has no history rows: left out", stacklevel=2)
            continue
        color = cmap(i / max(len(items) - 1, 1) * 0.9)
        ax.plot(h["time_s"], h["altitude_agl_m"] / 1e3, color=color, linewidth=1.2, label=str(label))
        ax.plot(h["time_s"].iloc[-1], h["altitude_agl_m"].iloc[-1] / 1e3, marker="o", markersize=3, color=color)
        drawn += 1
    if drawn == 0:
        raise NoDataError("no flight of the sweep has history rows to plot")
    ax.set_xlabel("time, s")
    ax.set_ylabel("altitude above the pad, km")
    ax.set_ylim(bottom=0)
    ax.set_xlim(left=0)
    ax.grid(True, linewidth=0.3)
    ax.legend(fontsize=7, title=legend_title, title_fontsize=7)
    ax.set_title(title or "Descent altitude", fontsize=10)
    return fig if fig is not None else ax.figure


def body_runs(table, summary: Mapping | None) -> list[tuple[str, pd.DataFrame, dict]]:
    """A staged Monte Carlo's dropped stages as runs of :func:`dispersion_map`: each stage's
    ``<stage>.impact_*`` columns as its table (with the samples' status), over the same launch site."""
    from sdps.dispersion import body_names

    table = _table(table)
    out = []
    for body in body_names(table):
        prefix = f"{body}."
        cols = {c: c[len(prefix):] for c in table.columns if c.startswith(prefix)}
        t = table[["status", *cols]].rename(columns=cols)
        out.append((body, t, {k: v for k, v in (summary or {}).items() if k != "ellipses"}))
    return out


def save_monte_carlo_plots(table, summary, outdir, formats: Iterable[str] = ("png", "svg"), dpi: int = 100,
                           map: bool = True, tiles: bool = False, nominal: Mapping | None = None,
                           wind_m_s: tuple[float, float] | None = None, compare: Sequence | None = None,
                           case_name: str | None = None) -> list[Path]:
    """Writes apogee_histogram, landing_distance_histogram and dispersion_map figures; returns the paths.

    Every figure names the case (``case_name``, default the summary's ``case``); the map marks
    the ``nominal`` flight's landing (its summary) and the wind (``wind_m_s`` = north, east)."""
    name = case_name if case_name is not None else (summary or {}).get("case")
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    formats = [f.lower().lstrip(".") for f in formats]
    nom = nominal or {}
    # A staged vehicle: every dropped stage's impacts and ellipses on the same map (range safety).
    bodies = body_runs(table, summary)
    runs = list(compare or []) + bodies
    label = "upper stage" if bodies else ""
    makers = [
        ("apogee_histogram", lambda: apogee_histogram(table, nom.get("apogee_agl_m"), case_name=name)),
        ("landing_distance_histogram", lambda: landing_distance_histogram(table, nom.get("impact_distance_m"),
                                                                          case_name=name)),
        ("dispersion_map", lambda: plot_dispersion(table, summary, label=label, compare=runs, map=map, tiles=tiles,
                                                   nominal=nominal, wind_m_s=wind_m_s,
                                                   title=_named("Impact dispersion", name))),
    ]
    return save_figures(makers, outdir, formats, dpi)


_MONTH_NAMES = ("Jan", "Feb", "Mar", "Apr", "May", "Jun", "Jul", "Aug", "Sep", "Oct", "Nov", "Dec")


def monthly_dispersion_map(runs, probability: float = 0.95, map: bool = True, tiles: bool = False, ax=None,
                           title: str | None = None, points: bool = True):
    """One landing ellipse per month on one map (the paper's monthly dispersion studies).

    ``runs``: ``[(month, table, summary), ...]`` with ``month`` 1 to 12 (or a label), all
    from the same pad. Each month has a colour of the cyclic ``twilight`` map (December
    beside January), its impact points (``points``) and its ``probability`` ellipse,
    computed from its impacts (:func:`sdps.ellipses.dispersion_ellipses`); the legend
    names the month, its impacts and the ellipse's semi-axes.
    """
    import matplotlib.pyplot as plt

    if not runs:
        raise NoDataError("no month to plot")
    lat0, lon0 = launch_site(runs[0][2])
    frame = PadFrame(lat0, lon0, 0.0)
    drawn = []
    for month, table, summary in runs:
        pts = impact_points(table)
        n = pts["impact_north_m"].to_numpy(dtype=float)
        e = pts["impact_east_m"].to_numpy(dtype=float)
        ell = dispersion_ellipses(n, e, [probability])[0] if len(n) >= 3 else None
        drawn.append((month, n, e, ell))
    if sum(len(d[1]) for d in drawn) == 0:
        raise NoDataError("no month has impact points to plot")
    fig = None
    if ax is None:
        fig, ax = plt.subplots(figsize=(8.0, 7.5))
    boxes_e, boxes_n = [], []
    for _, n, e, ell in drawn:
        boxes_e.append(e)
        boxes_n.append(n)
        if ell is not None:
            bn, be = ellipse_boundary(ell)
            boxes_e.append(be)
            boxes_n.append(bn)
    xlim, ylim = _limits(np.concatenate(boxes_e) / 1e3, np.concatenate(boxes_n) / 1e3, min_half_km=1.0, pad=0.1)
    site_axes(ax, frame, xlim, ylim, map=map, tiles=tiles)
    ax.plot(0, 0, marker="^", color="k", markersize=9, linestyle="none", zorder=6, label="pad")
    cmap = plt.get_cmap("twilight")
    for month, n, e, ell in drawn:
        k = int(month) - 1 if isinstance(month, (int, np.integer)) and 1 <= int(month) <= 12 else None
        name = _MONTH_NAMES[k] if k is not None else str(month)
        color = cmap(((k if k is not None else 0) + 0.5) / 12.0)
        if points:
            ax.scatter(e / 1e3, n / 1e3, s=6, color=color, alpha=0.35, edgecolors="none", zorder=4)
        if ell is None:
            ax.plot([], [], color=color, linewidth=1.6, label=f"{name}: {len(n)} impacts (too few for an ellipse)")
            continue
        bn, be = ellipse_boundary(ell)
        ax.plot(be / 1e3, bn / 1e3, color=color, linewidth=1.6, zorder=5,
                label=f"{name}: {len(n)} impacts, {ell['semi_major_m'] / 1e3:.2f} x {ell['semi_minor_m'] / 1e3:.2f} km")
        ax.plot(ell["center_east_m"] / 1e3, ell["center_north_m"] / 1e3, marker="+", color=color, markersize=8,
                linestyle="none", zorder=5)
    ax.legend(fontsize=7, loc="best", framealpha=0.85, title=f"{100 * probability:g} % landing ellipse",
              title_fontsize=7)
    ax.set_title(title or "Landing dispersion by month", fontsize=10)
    return fig if fig is not None else ax.figure
