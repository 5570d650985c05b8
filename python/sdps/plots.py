"""Figures of one flight: time plots with the events marked, a one-page
summary, a 3-D trajectory and a ground track on the site map.

Every function takes a :class:`sdps.Flight` (simulated, or read back with
:meth:`sdps.Flight.load`) and returns a matplotlib ``Figure``; nothing is shown
or saved unless asked (:func:`save_flight_plots`), so they work in notebooks and
headless (the Agg backend) alike. A flight with no history rows raises
:class:`NoDataError` (a :class:`sdps.InputError`) with a clear message.
"""

from __future__ import annotations

import math
import warnings
from pathlib import Path
from typing import Iterable

import numpy as np

from sdps import _core
from sdps.geo import PadFrame

__all__ = ["NoDataError", "TIME_PLOTS", "time_plot", "summary_figure", "trajectory_3d", "trajectory_views",
           "ground_track", "save_flight_plots", "save_figures", "pad_frame", "unwrap_deg", "stagger"]


class NoDataError(_core.InputError):
    """There is nothing to plot or export (no history rows, no finite impact points)."""


_PHASE_COLORS = {"rail": "#7f7f7f", "powered": "#d62728", "coast": "#ff7f0e", "under_canopy": "#1f77b4"}

# name -> (title, panels); a panel is (ylabel, [(column, label, scale)]).
TIME_PLOTS: dict[str, tuple[str, list]] = {
    "altitude": ("Altitude", [("altitude, km", [("altitude_agl_m", "above pad", 1e-3),
                                                 ("altitude_msl_m", "above sea level", 1e-3)])]),
    "speed": ("Speed", [("speed, m/s", [("speed_m_s", "ground-relative", 1.0),
                                        ("airspeed_m_s", "airspeed", 1.0)])]),
    "acceleration": ("Acceleration", [("acceleration, m/s²", [("acceleration_m_s2", "magnitude", 1.0),
                                                              ("specific_force_x_m_s2", "axial specific force", 1.0)])]),
    "mach": ("Mach number", [("Mach", [("mach", "Mach", 1.0)])]),
    "alpha_beta": ("Angles of attack and sideslip", [("angle, deg", [("alpha_deg", "α", 1.0),
                                                                     ("beta_deg", "β", 1.0)])]),
    "body_rates": ("Body rates", [("rate, deg/s", [("p_deg_s", "p (roll)", 1.0), ("q_deg_s", "q (pitch)", 1.0),
                                                   ("r_deg_s", "r (yaw)", 1.0)])]),
    "euler_angles": ("Euler angles (3-2-1, body from NED)", [("angle, deg", [("yaw_deg", "yaw ψ", 1.0),
                                                                             ("pitch_deg", "pitch θ", 1.0),
                                                                             ("roll_deg", "roll φ", 1.0)])]),
    "aero_forces": ("Aerodynamic forces (body axes)", [("force, N", [("aero_force_x_n", "X", 1.0),
                                                                     ("aero_force_y_n", "Y", 1.0),
                                                                     ("aero_force_z_n", "Z", 1.0)])]),
    "aero_moments": ("Aerodynamic moments about the CG (body axes)", [("moment, N·m", [
        ("aero_moment_l_n_m", "L (roll)", 1.0), ("aero_moment_m_n_m", "M (pitch)", 1.0),
        ("aero_moment_n_n_m", "N (yaw)", 1.0)])]),
    "thrust_mass_cg": ("Thrust, mass and centre of gravity", [
        ("thrust, N", [("thrust_n", "thrust", 1.0)]),
        ("mass, kg", [("mass_kg", "mass", 1.0)]),
        ("station aft of nose, m", [("cg_station_m", "CG", 1.0), ("cp_station_m", "CP", 1.0)])]),
    "static_margin": ("Static margin", [("static margin, calibres", [("static_margin_cal", "static margin", 1.0)])]),
}


def _require_history(flight) -> None:
    h = getattr(flight, "history", None)
    if h is None or len(h) == 0:
        name = getattr(flight, "case_name", "") or "the flight"
        reason = getattr(flight, "end_reason", "")
        raise NoDataError(f"{name} has no trajectory rows to plot or export"
                          f"{f' (it ended: {reason})' if reason else ''}")


def _title(flight, text: str) -> str:
    name = getattr(flight, "case_name", "") or flight.summary.get("name", "")
    failed = " — FAILED: " + str(flight.end_reason) if getattr(flight, "failed", False) else ""
    return f"{text}\n{name}{failed}" if name else f"{text}{failed}"


def _events(flight) -> list[dict]:
    return [e for e in (getattr(flight, "events", None) or []) if e.get("time_s") is not None]


#: Angles that wrap at ±180 deg (3-2-1 yaw and roll); drawn unwrapped, without full-height jumps.
WRAPPED_ANGLES = ("yaw_deg", "roll_deg")


def unwrap_deg(values) -> np.ndarray:
    """An angle in degrees made continuous across its ±180 deg wrap (numpy's unwrap, period 360 deg);
    NaN rows stay NaN and do not break the unwrapping of the rows around them."""
    y = np.asarray(values, dtype=float).copy()
    ok = np.isfinite(y)
    if ok.sum() > 1:
        y[ok] = np.degrees(np.unwrap(np.radians(y[ok])))
    return y


def stagger(times, span: float, min_gap_fraction: float = 0.06) -> list[int]:
    """A label level for each time, so that labels closer than ``min_gap_fraction`` of ``span``
    never share a level (greedy: each label takes the lowest level whose last label is far enough)."""
    order = sorted(range(len(times)), key=lambda i: times[i])
    last: list[float] = []
    out = [0] * len(times)
    gap = min_gap_fraction * (span if span > 0 else 1.0)
    for i in order:
        for level, t_last in enumerate(last):
            if times[i] - t_last >= gap:
                last[level] = times[i]
                out[i] = level
                break
        else:
            last.append(times[i])
            out[i] = len(last) - 1
    return out


def _mark_events(ax, flight, label: bool, t_max_s: float | None = None) -> None:
    events = [ev for ev in _events(flight) if t_max_s is None or ev["time_s"] <= t_max_s]
    lo, hi = ax.get_xlim() if ax.has_data() else (0.0, 1.0)
    # Labels of close events (rail exit and burnout of a short motor, apogee and deployment)
    # step down one label height each instead of overprinting.
    levels = stagger([ev["time_s"] for ev in events], hi - lo, 0.035)
    for ev, level in zip(events, levels):
        ax.axvline(ev["time_s"], color="0.45", linewidth=0.7, linestyle="--", zorder=1)
        if label:
            ax.annotate(str(ev["name"]).replace("_", " "), (ev["time_s"], 1.0), xycoords=("data", "axes fraction"),
                        xytext=(2, -2 - 9 * level), textcoords="offset points", fontsize=6.5, va="top",
                        color="0.3", bbox=dict(facecolor="white", alpha=0.7, edgecolor="none", pad=0.5))


#: Plots drawn over the whole flight even when a long descent under canopy follows.
_WHOLE_FLIGHT = ("altitude", "speed")


def _ascent_end_s(flight) -> float | None:
    """End of the ascent window for flights with a long descent under canopy (else None)."""
    s = flight.summary
    deploys = [d["time_s"] for d in s.get("deployments", []) if d.get("time_s") is not None]
    end = flight.history["time_s"].iloc[-1]
    if not deploys:
        return None
    t_max = max(min(deploys) + 20.0, 1.1 * (s.get("apogee_time_s") or 0.0))
    return float(t_max) if t_max < 0.5 * end else None


def time_plot(flight, name: str, t_max_s: float | str | None = "auto", ax=None):
    """One of :data:`TIME_PLOTS` (e.g. ``"altitude"``) against time, events marked.

    ``t_max_s="auto"`` draws the ascent only (to 20 s after the first deployment)
    when a long descent under canopy follows, except for altitude and speed;
    ``None`` draws the whole flight. Yaw and roll are drawn unwrapped (continuous
    through ±180 deg). ``ax``: draw onto this matplotlib axis (a one-panel plot;
    the lines are named by the case) so that several flights overlay.
    """
    import matplotlib.pyplot as plt

    _require_history(flight)
    if name not in TIME_PLOTS:
        raise _core.InputError(f"time plot {name!r}: expected one of {', '.join(TIME_PLOTS)}")
    title, panels = TIME_PLOTS[name]
    if ax is not None:
        return _time_plot_on(ax, flight, name, t_max_s)
    h = flight.history
    if t_max_s == "auto":
        t_max_s = None if name in _WHOLE_FLIGHT else _ascent_end_s(flight)
    if t_max_s is not None:
        h = h[h["time_s"] <= float(t_max_s)]
        title += f" (ascent: to t = {float(t_max_s):.0f} s)"
    t = h["time_s"].to_numpy()
    fig, axes = plt.subplots(len(panels), 1, figsize=(7.0, 2.2 + 1.9 * len(panels)), sharex=True, squeeze=False)
    for ax, (ylabel, series) in zip(axes[:, 0], panels):
        drawn = 0
        for column, label, scale in series:
            if column not in h:
                continue
            y = h[column].to_numpy(dtype=float) * scale
            if not np.isfinite(y).any():
                continue
            if column in WRAPPED_ANGLES:
                y = unwrap_deg(y)
                label += " (unwrapped)"
            ax.plot(t, y, linewidth=1.1, label=label)
            drawn += 1
        if drawn == 0:
            ax.text(0.5, 0.5, "no data in this run", transform=ax.transAxes, ha="center", va="center", color="0.4")
        elif len(series) > 1:
            ax.legend(fontsize=7, loc="best")
        ax.set_ylabel(ylabel)
        ax.grid(True, linewidth=0.3)
        _mark_events(ax, flight, label=ax is axes[0, 0], t_max_s=t_max_s)
    axes[-1, 0].set_xlabel("time, s")
    axes[0, 0].set_title(_title(flight, title), fontsize=10)
    fig.tight_layout()
    return fig


def _time_plot_on(ax, flight, name: str, t_max_s):
    """A one-panel time plot drawn onto ``ax``, each line named by the flight's case."""
    title, panels = TIME_PLOTS[name]
    if len(panels) != 1:
        raise _core.InputError(f"time plot {name!r} has {len(panels)} panels: ax= takes a one-panel plot "
                               f"(e.g. altitude, speed, mach, alpha_beta)")
    h = flight.history
    if t_max_s == "auto":
        t_max_s = None if name in _WHOLE_FLIGHT else _ascent_end_s(flight)
    if t_max_s is not None:
        h = h[h["time_s"] <= float(t_max_s)]
    ylabel, series = panels[0]
    case = getattr(flight, "case_name", "") or flight.summary.get("name", "")
    for column, label, scale in series:
        if column not in h or not np.isfinite(h[column].to_numpy(dtype=float)).any():
            continue
        y = h[column].to_numpy(dtype=float) * scale
        if column in WRAPPED_ANGLES:
            y = unwrap_deg(y)
        ax.plot(h["time_s"], y, linewidth=1.1, label=f"{label}: {case}" if len(series) > 1 else case)
    ax.set_ylabel(ylabel)
    ax.set_xlabel("time, s")
    ax.grid(True, linewidth=0.3)
    ax.set_title(title, fontsize=10)
    ax.legend(fontsize=7, loc="best")
    return ax.figure


def pad_frame(flight) -> PadFrame:
    """The pad's frame from the first history row (the pad is where north = east = down = 0)."""
    _require_history(flight)
    r0 = flight.history.iloc[0]
    # Shift the first row's position back to the pad with the local radii of curvature;
    # the offset is the CG's metres on the rail, so the shift's own error is negligible.
    a, e2 = 6378137.0, 6.69437999014e-3  # WGS 84 (NIMA TR8350.2)
    s = math.sin(math.radians(r0["latitude_deg"]))
    m_radius = a * (1 - e2) / (1 - e2 * s * s) ** 1.5
    n_radius = a / math.sqrt(1 - e2 * s * s)
    lat = r0["latitude_deg"] - math.degrees(r0["north_m"] / m_radius)
    lon = r0["longitude_deg"] - math.degrees(r0["east_m"] / (n_radius * math.cos(math.radians(lat))))
    return PadFrame(lat, lon, float(r0["altitude_msl_m"] - r0["altitude_agl_m"]))


def _phase_segments(h):
    """(phase name, row slice) runs of the same phase, each sharing its first row with the previous run."""
    phases = h["phase"].astype(str).to_numpy()
    if len(phases) == 0:
        return []
    cuts = np.flatnonzero(phases[1:] != phases[:-1]) + 1
    starts = np.concatenate([[0], cuts])
    ends = np.concatenate([cuts, [len(phases)]])
    return [(phases[s], slice(max(s - 1, 0), e)) for s, e in zip(starts, ends)]


def _event_rows(flight):
    """(event, interpolated history values) for events inside the history's time range."""
    h = flight.history
    t = h["time_s"].to_numpy()
    out = []
    for ev in _events(flight):
        if t[0] <= ev["time_s"] <= t[-1]:
            out.append((ev, {c: float(np.interp(ev["time_s"], t, h[c].to_numpy(dtype=float)))
                             for c in ("north_m", "east_m", "altitude_agl_m", "altitude_msl_m",
                                       "latitude_deg", "longitude_deg")}))
    return out


def _wind_arrow(ax, wind_north_m_s: float, wind_east_m_s: float, label: str = "wind") -> None:
    """An arrow pointing downwind in the top-left corner, labelled with speed and 'from' direction."""
    speed = math.hypot(wind_north_m_s, wind_east_m_s)
    if not speed > 0:
        return
    from_deg = (math.degrees(math.atan2(-wind_east_m_s, -wind_north_m_s))) % 360.0
    dx, dy = 0.07 * wind_east_m_s / speed, 0.07 * wind_north_m_s / speed
    cx, cy = 0.12, 0.86
    ax.annotate("", xy=(cx + dx, cy + dy), xytext=(cx - dx, cy - dy), xycoords="axes fraction",
                arrowprops=dict(arrowstyle="-|>", color="#1a5fb4", linewidth=2), zorder=10)
    ax.text(cx, cy - 0.11, f"{label} {speed:.1f} m/s\nfrom {from_deg:.0f}°", transform=ax.transAxes,
            ha="center", va="top", fontsize=7, color="#1a5fb4", zorder=10,
            bbox=dict(facecolor="white", alpha=0.7, edgecolor="none", pad=1))


def _limits(east_km: np.ndarray, north_km: np.ndarray, min_half_km: float = 1.0, pad: float = 0.25):
    e = np.concatenate([np.asarray(east_km, float).ravel(), [0.0]])
    n = np.concatenate([np.asarray(north_km, float).ravel(), [0.0]])
    e, n = e[np.isfinite(e)], n[np.isfinite(n)]
    cx, cy = 0.5 * (e.min() + e.max()), 0.5 * (n.min() + n.max())
    half = max(0.5 * (e.max() - e.min()), 0.5 * (n.max() - n.min()), min_half_km) * (1 + pad)
    return (cx - half, cx + half), (cy - half, cy + half)


def _plain_axes(ax, xlim, ylim):
    ax.set_xlim(*xlim)
    ax.set_ylim(*ylim)
    ax.set_aspect("equal", adjustable="box")
    ax.grid(True, linewidth=0.3)
    ax.set_xlabel("east of pad, km")
    ax.set_ylabel("north of pad, km")


def site_axes(ax, frame: PadFrame, xlim, ylim, map: bool = True, tiles: bool = False) -> str:
    """The map under a plan view, or plain axes if there is no map data (warns). Returns what was drawn."""
    if not map:
        _plain_axes(ax, xlim, ylim)
        return "none"
    from sdps.maps import MapDataError, draw_site_map

    try:
        return draw_site_map(ax, frame, xlim, ylim, tiles=tiles)
    except (MapDataError, ImportError) as exc:
        warnings.warn(f"drawing without a map: {exc}", stacklevel=3)
        _plain_axes(ax, xlim, ylim)
        return "none"


_BODY_COLORS = ["#8f3f97", "#1c71d8", "#986a44", "#2ec27e", "#e66100"]


def _bodies(flight) -> list:
    """The dropped stages of a staged flight that have a history (each a Flight), in separation order."""
    out = []
    for b in getattr(flight, "bodies", None) or []:
        h = getattr(b, "history", None)
        if h is not None and len(h):
            out.append(b)
    return out


def _body_name(body) -> str:
    return str(getattr(body, "case_name", "") or body.summary.get("name", "stage"))


def _track_extent_km(flight) -> tuple[np.ndarray, np.ndarray]:
    """East and north of the flight's track and every dropped stage's, km (for the plot limits)."""
    es, ns = [flight.history["east_m"].to_numpy()], [flight.history["north_m"].to_numpy()]
    for b in _bodies(flight):
        es.append(b.history["east_m"].to_numpy())
        ns.append(b.history["north_m"].to_numpy())
    return np.concatenate(es) / 1e3, np.concatenate(ns) / 1e3


def _draw_bodies(ax, flight, three_d: bool = False) -> None:
    """Each dropped stage's track from its separation (dashed, a colour per stage) and its landing point."""
    for k, b in enumerate(_bodies(flight)):
        color = _BODY_COLORS[k % len(_BODY_COLORS)]
        h, name = b.history, _body_name(b)
        e, n = h["east_m"].to_numpy() / 1e3, h["north_m"].to_numpy() / 1e3
        if three_d:
            ax.plot(e, n, h["altitude_agl_m"].to_numpy() / 1e3, color=color, linewidth=1.2, linestyle="--",
                    label=f"{name} (dropped)")
        else:
            ax.plot(e, n, color=color, linewidth=1.2, linestyle="--", zorder=3, label=f"{name} (dropped)")
        s = b.summary
        if s.get("impact_north_m") is not None:
            x, y = s["impact_east_m"] / 1e3, s["impact_north_m"] / 1e3
            label = f"{name} impact, {s.get('impact_distance_m', 0) / 1e3:.2f} km"
            if three_d:
                ax.scatter([x], [y], [0.0], marker="X", color=color, s=50, label=label)
            else:
                ax.plot(x, y, marker="X", color=color, markersize=9, linestyle="none", zorder=5, label=label)


def ground_track(flight, map: bool = True, tiles: bool = False, ax=None):
    """The ground track over the site map: pad, track by phase, events, impact point, wind arrow."""
    import matplotlib.pyplot as plt

    _require_history(flight)
    h = flight.history
    fig = None
    if ax is None:
        fig, ax = plt.subplots(figsize=(7.0, 7.0))
    xlim, ylim = _limits(*_track_extent_km(flight))
    site_axes(ax, pad_frame(flight), xlim, ylim, map=map, tiles=tiles)
    _draw_track(ax, flight)
    ax.set_title(_title(flight, "Ground track"), fontsize=10)
    return fig if fig is not None else ax.figure


def _draw_track(ax, flight):
    h = flight.history
    seen = set()
    for phase, sl in _phase_segments(h):
        # A phase met again (a staged flight's second burn) is not listed twice.
        label = phase.replace("_", " ") if phase not in seen else "_nolegend_"
        seen.add(phase)
        ax.plot(h["east_m"].to_numpy()[sl] / 1e3, h["north_m"].to_numpy()[sl] / 1e3,
                color=_PHASE_COLORS.get(phase, "k"), linewidth=1.6, zorder=3, label=label)
    ax.plot(0, 0, marker="^", color="k", markersize=9, linestyle="none", zorder=5, label="pad")
    for ev, row in _event_rows(flight):
        if ev["name"] in ("apogee", "burnout") or str(ev["name"]).startswith("deploy"):
            ax.plot(row["east_m"] / 1e3, row["north_m"] / 1e3, marker="o", markersize=4, color="k", zorder=4)
            ax.annotate(str(ev["name"]).replace("_", " "), (row["east_m"] / 1e3, row["north_m"] / 1e3),
                        xytext=(4, 3), textcoords="offset points", fontsize=7, zorder=4)
    s = flight.summary
    if s.get("impact_north_m") is not None:
        ax.plot(s["impact_east_m"] / 1e3, s["impact_north_m"] / 1e3, marker="X", color="#c01c28", markersize=10,
                linestyle="none", zorder=5, label=f"impact, {s.get('impact_distance_m', 0) / 1e3:.2f} km")
    ax.plot([], [])
    _draw_bodies(ax, flight)
    # The wind met at 10 m above the pad (the meteorological surface wind, the height a power-law
    # case states its speed at), not the first row's: there the CG is a metre up, under the profile.
    up = h[h["altitude_agl_m"] >= 10.0]
    row = up.iloc[0] if len(up) else h.iloc[0]
    _wind_arrow(ax, float(row["wind_north_m_s"]), float(row["wind_east_m_s"]),
                "wind at 10 m" if len(up) else "surface wind")
    ax.legend(fontsize=7, loc="lower left", framealpha=0.85)


def trajectory_3d(flight, ax=None, vertical_exaggeration: float = 1.0):
    """The trajectory in 3-D (km east, north, up of the pad), coloured by phase, with its ground shadow.

    Drawn at true scale (the box's sides as long as the spans they show, times
    ``vertical_exaggeration`` upward) in an orthographic projection, so that heights and
    drifts read the same anywhere in the box (a perspective box shortens the far side).
    ``ax``: a 3-D matplotlib axis to draw onto (another flight's, to overlay them).
    """
    import matplotlib.pyplot as plt

    _require_history(flight)
    if not vertical_exaggeration > 0:
        raise _core.InputError(f"vertical_exaggeration = {vertical_exaggeration}: expected a factor > 0")
    h = flight.history
    fig = None
    if ax is None:
        fig = plt.figure(figsize=(7.0, 6.5))
        ax = fig.add_subplot(projection="3d")
    e, n, z = (h[c].to_numpy() / 1e3 for c in ("east_m", "north_m", "altitude_agl_m"))
    ax.plot(e, n, np.zeros_like(z), color="0.6", linewidth=0.8, label="ground track")
    seen = set()
    for phase, sl in _phase_segments(h):
        ax.plot(e[sl], n[sl], z[sl], color=_PHASE_COLORS.get(phase, "k"), linewidth=1.6,
                label=phase.replace("_", " ") if phase not in seen else "_nolegend_")
        seen.add(phase)
    rows = _event_rows(flight)
    levels = stagger([row["altitude_agl_m"] for _, row in rows], max(float(np.nanmax(z)) * 1e3, 1.0), 0.05)
    for (ev, row), level in zip(rows, levels):
        ax.scatter([row["east_m"] / 1e3], [row["north_m"] / 1e3], [row["altitude_agl_m"] / 1e3], color="k", s=10)
        # Events at nearly one height (apogee and deployment) take alternate sides.
        ax.text(row["east_m"] / 1e3, row["north_m"] / 1e3, row["altitude_agl_m"] / 1e3,
                (" " + str(ev["name"]).replace("_", " ")) if level % 2 == 0 else
                (str(ev["name"]).replace("_", " ") + " "), fontsize=7, ha="left" if level % 2 == 0 else "right")
    ax.scatter([0], [0], [0], marker="^", color="k", s=40, label="pad")
    _draw_bodies(ax, flight, three_d=True)
    ax.set_xlabel("east, km")
    ax.set_ylabel("north, km")
    exag = f" (× {vertical_exaggeration:g})" if vertical_exaggeration != 1 else ""
    ax.set_zlabel(f"altitude above pad, km{exag}")
    xlim, ylim = _limits(*_track_extent_km(flight), min_half_km=0.5, pad=0.05)
    top = max(float(np.nanmax(z)), 0.1) * 1.05
    ax.set_xlim(*xlim)
    ax.set_ylim(*ylim)
    ax.set_zlim(0, top)
    ax.set_proj_type("ortho")
    ax.set_box_aspect((xlim[1] - xlim[0], ylim[1] - ylim[0], top * vertical_exaggeration))
    ax.legend(fontsize=7, loc="upper left")
    ax.set_title(_title(flight, "Trajectory (true scale)" if not exag else f"Trajectory, vertical{exag}"),
                 fontsize=10)
    if fig is not None:
        fig.tight_layout()
    return fig if fig is not None else ax.figure


def trajectory_views(flight):
    """The trajectory in two orthogonal elevations at true scale: altitude against east (seen
    from the south) and against north (seen from the east), each with the events, the pad and
    the landing point; heights and drifts read directly off the equal axes."""
    import matplotlib.pyplot as plt

    _require_history(flight)
    h = flight.history
    e, n, z = (h[c].to_numpy() / 1e3 for c in ("east_m", "north_m", "altitude_agl_m"))
    top = max(float(np.nanmax(z)), 0.1) * 1.05
    fig, axes = plt.subplots(1, 2, figsize=(11.0, 6.0), sharey=True)
    for ax, x, label, key in ((axes[0], e, "east of pad, km", "east_m"), (axes[1], n, "north of pad, km", "north_m")):
        seen = set()
        for phase, sl in _phase_segments(h):
            ax.plot(x[sl], z[sl], color=_PHASE_COLORS.get(phase, "k"), linewidth=1.6,
                    label=phase.replace("_", " ") if phase not in seen else "_nolegend_")
            seen.add(phase)
        rows = _event_rows(flight)
        levels = stagger([row["altitude_agl_m"] for _, row in rows], top * 1e3, 0.04)
        for (ev, row), level in zip(rows, levels):
            ax.plot(row[key] / 1e3, row["altitude_agl_m"] / 1e3, marker="o", markersize=3.5, color="k")
            ax.annotate(str(ev["name"]).replace("_", " "), (row[key] / 1e3, row["altitude_agl_m"] / 1e3),
                        xytext=(5 if level % 2 == 0 else -5, -3 - 8 * (level // 2)), textcoords="offset points",
                        fontsize=7, ha="left" if level % 2 == 0 else "right",
                        bbox=dict(facecolor="white", alpha=0.7, edgecolor="none", pad=0.5))
        for b_k, b in enumerate(_bodies(flight)):
            ax.plot(b.history[key] / 1e3, b.history["altitude_agl_m"] / 1e3, linestyle="--", linewidth=1.2,
                    color=_BODY_COLORS[b_k % len(_BODY_COLORS)], label=f"{_body_name(b)} (dropped)")
        ax.plot(0, 0, marker="^", color="k", markersize=8, linestyle="none", label="pad")
        s = flight.summary
        if s.get("impact_north_m") is not None:
            ax.plot(s["impact_" + key.split("_")[0] + "_m"] / 1e3, 0.0, marker="X", color="#c01c28", markersize=9,
                    linestyle="none", label="landing")
        ax.set_xlabel(label)
        ax.set_aspect("equal", adjustable="datalim")
        ax.set_ylim(0, top)
        ax.grid(True, linewidth=0.3)
    axes[0].set_ylabel("altitude above pad, km")
    axes[0].set_title("seen from the south", fontsize=9)
    axes[1].set_title("seen from the east", fontsize=9)
    axes[1].legend(fontsize=7, loc="upper right")
    fig.suptitle(_title(flight, "Trajectory, two elevations at true scale").replace("\n", ": "), fontsize=11)
    fig.tight_layout()
    return fig


def _fmt(v, unit, digits=1, scale=1.0):
    return "-" if v is None else f"{v * scale:,.{digits}f} {unit}"


def summary_figure(flight, map: bool = True):
    """A one-page summary: altitude, speed and Mach, acceleration, angle of attack, ground track, key numbers."""
    import matplotlib.pyplot as plt

    _require_history(flight)
    h, s = flight.history, flight.summary
    t = h["time_s"].to_numpy()
    fig = plt.figure(figsize=(11.0, 8.5))
    grid = fig.add_gridspec(3, 3)
    panels = [
        (grid[0, 0], [("altitude_agl_m", "altitude AGL", 1e-3)], "altitude, km"),
        (grid[0, 1], [("speed_m_s", "speed", 1.0)], "speed, m/s"),
        (grid[1, 0], [("mach", "Mach", 1.0)], "Mach"),
        (grid[1, 1], [("acceleration_m_s2", "acceleration", 1.0)], "acceleration, m/s²"),
        (grid[2, 0], [("alpha_deg", "α", 1.0), ("beta_deg", "β", 1.0)], "angle, deg"),
        (grid[2, 1], [("thrust_n", "thrust", 1.0)], "thrust, N"),
    ]
    ascent_end = _ascent_end_s(flight)
    for i, (spec, series, ylabel) in enumerate(panels):
        ax = fig.add_subplot(spec)
        rows = slice(None) if i == 0 or ascent_end is None else t <= ascent_end
        for column, label, scale in series:
            ax.plot(t[rows], h[column].to_numpy(dtype=float)[rows] * scale, linewidth=1.0, label=label)
        if i == 0:
            # Each dropped stage's altitude from its separation.
            for k, b in enumerate(_bodies(flight)):
                ax.plot(b.history["time_s"], b.history["altitude_agl_m"] / 1e3, linewidth=1.0, linestyle="--",
                        color=_BODY_COLORS[k % len(_BODY_COLORS)], label=f"{_body_name(b)} (dropped)")
        if len(series) > 1 or (i == 0 and _bodies(flight)):
            ax.legend(fontsize=7)
        ax.set_ylabel(ylabel, fontsize=8)
        ax.set_xlabel("time, s", fontsize=8)
        ax.tick_params(labelsize=7)
        ax.grid(True, linewidth=0.3)
        _mark_events(ax, flight, label=False, t_max_s=None if i == 0 else ascent_end)
    track = fig.add_subplot(grid[0:2, 2])
    xlim, ylim = _limits(*_track_extent_km(flight))
    site_axes(track, pad_frame(flight), xlim, ylim, map=map)
    _draw_track(track, flight)
    track.tick_params(labelsize=7)
    track.set_title("ground track", fontsize=9)
    text = fig.add_subplot(grid[2, 2])
    text.axis("off")
    lines = [
        f"Apogee: {_fmt(s.get('apogee_agl_m'), 'm AGL', 0)} at {_fmt(s.get('apogee_time_s'), 's', 1)}",
        f"Max Mach: {_fmt(s.get('max_mach'), '', 3)}   max speed {_fmt(s.get('max_speed_m_s'), 'm/s', 0)}",
        f"Max q: {_fmt(s.get('max_dynamic_pressure_pa'), 'kPa', 1, 1e-3)}",
        f"Max accel.: {_fmt(s.get('max_acceleration_m_s2'), 'g', 2, 1 / 9.80665)}",
        f"Rail exit: {_fmt(s.get('rail_exit_speed_m_s'), 'm/s', 1)}",
        f"Burnout: {_fmt(s.get('burnout_time_s'), 's', 1)}, Mach {_fmt(s.get('burnout_mach'), '', 2)}",
        f"Impact: {_fmt(s.get('impact_distance_m'), 'km', 2, 1e-3)} at {_fmt(s.get('impact_bearing_deg'), '°', 0)}",
        f"Impact speed: {_fmt(s.get('impact_speed_m_s'), 'm/s', 1)}",
        f"Flight time: {_fmt(s.get('flight_time_s'), 's', 1)}",
        f"End: {s.get('end_reason', getattr(flight, 'end_reason', ''))}",
    ]
    text.text(0.0, 1.0, "\n".join(lines), va="top", ha="left", fontsize=8.5, family="monospace",
              transform=text.transAxes)
    fig.suptitle(_title(flight, "Flight summary").replace("\n", ": "), fontsize=11)
    fig.tight_layout()
    return fig


def save_flight_plots(flight, outdir, formats: Iterable[str] = ("png", "svg"), dpi: int = 100,
                      map: bool = True, tiles: bool = False) -> list[Path]:
    """Writes every flight figure to ``outdir`` as ``<name>.<format>``; returns the paths."""
    _require_history(flight)
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    formats = [f.lower().lstrip(".") for f in formats]
    for f in formats:
        if f not in ("png", "svg", "pdf"):
            raise _core.InputError(f"figure format {f!r}: expected png, svg or pdf")
    figures = [(name, lambda name=name: time_plot(flight, name)) for name in TIME_PLOTS]
    figures += [("summary", lambda: summary_figure(flight, map=map)), ("trajectory_3d", lambda: trajectory_3d(flight)),
                ("trajectory_views", lambda: trajectory_views(flight)),
                ("ground_track", lambda: ground_track(flight, map=map, tiles=tiles))]
    return save_figures(figures, outdir, formats, dpi)


def save_figures(makers, outdir: Path, formats: Iterable[str], dpi: int) -> list[Path]:
    """Makes each ``(name, make)`` figure, writes ``outdir/name.<format>`` and closes it.

    SVG text stays text (``svg.fonttype = none``): smaller, searchable and editable files.
    """
    import matplotlib
    import matplotlib.pyplot as plt

    paths = []
    with matplotlib.rc_context({"svg.fonttype": "none"}):
        for name, make in makers:
            fig = make()
            try:
                for f in formats:
                    path = Path(outdir) / f"{name}.{f}"
                    fig.savefig(path, dpi=dpi)
                    paths.append(path)
            finally:
                plt.close(fig)
    return paths
