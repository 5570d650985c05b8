"""The interactive figures of the HTML report, as plain plotly.js figure dicts.

Plain dicts (``{"data": [...], "layout": {...}}``) rather than plotly's Python
objects: the page needs only plotly.js (inlined by :mod:`sdps.report.html`), the
arrays are rounded to what a reader can see before they are written, and no
figure is validated twice. Every position is in the pad's local east-north-up
frame, km (the history's ``east_m``/``north_m``/``altitude_agl_m``), the frame
of :mod:`sdps.maps`, so the coastline, the trajectory and the impact points
share one set of axes.
"""

from __future__ import annotations

import math
from typing import Iterable, Sequence

import numpy as np

from sdps.geo import PadFrame
from sdps.plots import WRAPPED_ANGLES, stagger, unwrap_deg

PHASE_COLORS = {"rail": "#7f7f7f", "powered": "#d62728", "coast": "#ff7f0e", "under_canopy": "#1f77b4"}
RUN_COLORS = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#8c564b", "#e377c2"]
LAND, WATER, COAST, BORDER = "#efe6cf", "#d6e9f5", "#4d6a80", "#8a5a7a"
ELLIPSE_DASH = {0.5: "solid", 0.95: "dash", 0.997: "dot"}

#: Rows of a trajectory kept per trace: a 20-minute flight at 10 Hz is 12,000 rows, more
#: than a screen's width of pixels; 2,000 keep every visible feature (events are kept exactly).
MAX_ROWS = 2000

# name -> (panel title, unit, [(column, label, scale)]); the time plots of the report.
TIME_PANELS: list[tuple[str, str, list[tuple[str, str, float]]]] = [
    ("altitude", "km", [("altitude_agl_m", "above pad", 1e-3), ("altitude_msl_m", "above sea level", 1e-3)]),
    ("speed", "m/s", [("speed_m_s", "ground-relative", 1.0), ("airspeed_m_s", "airspeed", 1.0)]),
    ("Mach", "", [("mach", "Mach", 1.0)]),
    ("angle of attack", "deg", [("alpha_deg", "α", 1.0), ("beta_deg", "β", 1.0)]),
    ("body rates", "deg/s", [("p_deg_s", "p (roll)", 1.0), ("q_deg_s", "q (pitch)", 1.0),
                             ("r_deg_s", "r (yaw)", 1.0)]),
    ("Euler angles (yaw, roll unwrapped)", "deg", [("yaw_deg", "yaw ψ", 1.0), ("pitch_deg", "pitch θ", 1.0),
                                                   ("roll_deg", "roll φ", 1.0)]),
    ("aerodynamic force (body axes)", "N", [("aero_force_x_n", "X", 1.0), ("aero_force_y_n", "Y", 1.0),
                                            ("aero_force_z_n", "Z", 1.0)]),
    ("acceleration", "m/s²", [("acceleration_m_s2", "magnitude", 1.0)]),
    ("thrust", "N", [("thrust_n", "thrust", 1.0)]),
    ("mass", "kg", [("mass_kg", "mass", 1.0)]),
    ("CG and CP", "m aft of nose", [("cg_station_m", "CG", 1.0), ("cp_station_m", "CP", 1.0)]),
    ("static margin", "cal", [("static_margin_cal", "static margin", 1.0)]),
]

def rounded(values, digits: int = 5) -> list:
    """A float array as a JSON list with ``digits`` significant digits (NaN as null)."""
    a = np.asarray(values, dtype=float)
    out = []
    for v in a.tolist():
        if v != v or v in (math.inf, -math.inf):
            out.append(None)
        elif v == 0.0:
            out.append(0.0)
        else:
            out.append(float(f"{v:.{digits}g}"))
    return out


def thin_rows(time_s: np.ndarray, max_rows: int = MAX_ROWS, keep_times: Iterable[float] = (),
              keep_rows: Iterable[int] = ()) -> np.ndarray:
    """Row indices that keep at most about ``max_rows`` evenly spaced rows, the first and the last,
    the rows nearest ``keep_times`` (events) and ``keep_rows`` (phase changes)."""
    n = len(time_s)
    if n <= max_rows:
        return np.arange(n)
    picks = [np.linspace(0, n - 1, max_rows).round().astype(int), np.asarray(list(keep_rows), dtype=int)]
    t = np.asarray(time_s, dtype=float)
    for when in keep_times:
        k = int(np.searchsorted(t, when))
        picks.append(np.array([max(k - 1, 0), min(k, n - 1)]))
    rows = np.unique(np.concatenate(picks))
    return rows[(rows >= 0) & (rows < n)]


def phase_changes(phases: np.ndarray) -> np.ndarray:
    return np.flatnonzero(phases[1:] != phases[:-1]) + 1


def thinned(flight, max_rows: int = MAX_ROWS):
    """The flight's history thinned for the page (events and phase changes kept)."""
    h = flight.history
    t = h["time_s"].to_numpy(dtype=float)
    phases = h["phase"].astype(str).to_numpy()
    events = [e["time_s"] for e in (flight.events or []) if e.get("time_s") is not None]
    cuts = phase_changes(phases)
    rows = thin_rows(t, max_rows, events, np.concatenate([cuts, cuts - 1]))
    return h.iloc[rows].reset_index(drop=True)


# --- the site's coastline and borders in the pad frame ----------------------------------------

def site_outlines(frame: PadFrame, half_width_m: float, half_height_m: float):
    """Land and lake outlines and country borders around the pad, in km east/north of it.

    Returns ``(land, lakes, borders, resolution)``, each a list of (east_km, north_km)
    arrays, from the offline GSHHS and World Data Bank II data :mod:`sdps.maps` reads
    (the finest resolution installed that suits the span); empty lists when no map data is
    installed (``resolution`` is then ``"none"``).
    """
    from sdps import maps

    try:
        south, north, west, east = maps._latlon_box(frame, half_width_m, half_height_m)
        res = maps._pick_resolution(2.0 * max(half_width_m, half_height_m))
        coast = maps._clip(maps.boundaries("gshhs", south, north, west, east, res), west, south, east, north, True)
        maps.note_coarse_coast(coast, res, 2.0 * max(half_width_m, half_height_m), (west, south, east, north))
    except (maps.MapDataError, ImportError):
        return [], [], [], "none"
    land, lakes = [], []
    for typ, pts in coast:
        ne = frame.to_ned(pts[:, 1], pts[:, 0]) / 1e3
        (land if typ in (1, 3) else lakes).append((ne[:, 1], ne[:, 0]))
    borders = []
    try:
        lines = maps._clip(maps.boundaries("countries", south, north, west, east, res if res in "cli" else "i"),
                           west, south, east, north, False)
    except maps.MapDataError:
        lines = []
    for _typ, pts in lines:
        ne = frame.to_ned(pts[:, 1], pts[:, 0]) / 1e3
        borders.append((ne[:, 1], ne[:, 0]))
    return land, lakes, borders, res


def _joined(parts: Sequence[tuple[np.ndarray, np.ndarray]], digits: int = 6):
    """Several polylines as one trace's x and y, separated by nulls (plotly breaks the line there)."""
    xs, ys = [], []
    for x, y in parts:
        xs += rounded(x, digits) + [None]
        ys += rounded(y, digits) + [None]
    return xs, ys


def view_box_km(east_km: np.ndarray, north_km: np.ndarray, min_half_km: float = 1.0, pad: float = 0.15):
    """A square box (xlim, ylim) in km around the points and the pad."""
    e = np.concatenate([np.asarray(east_km, float).ravel(), [0.0]])
    n = np.concatenate([np.asarray(north_km, float).ravel(), [0.0]])
    e, n = e[np.isfinite(e)], n[np.isfinite(n)]
    cx, cy = 0.5 * (e.min() + e.max()), 0.5 * (n.min() + n.max())
    half = max(0.5 * (e.max() - e.min()), 0.5 * (n.max() - n.min()), min_half_km) * (1 + pad)
    return (cx - half, cx + half), (cy - half, cy + half)


def _box_half_m(xlim, ylim) -> tuple[float, float]:
    return 1e3 * max(abs(xlim[0]), abs(xlim[1])), 1e3 * max(abs(ylim[0]), abs(ylim[1]))


# --- the 3-D trajectory -----------------------------------------------------------------------

def _events_at(flight, h):
    t = h["time_s"].to_numpy(dtype=float)
    out = []
    for ev in flight.events or []:
        when = ev.get("time_s")
        if when is None or not t[0] <= when <= t[-1]:
            continue
        out.append((str(ev["name"]).replace("_", " "), float(when),
                    *(float(np.interp(when, t, h[c].to_numpy(dtype=float)))
                      for c in ("east_m", "north_m", "altitude_agl_m"))))
    return out


def trajectory_3d(flight, frame: PadFrame, impacts: tuple[np.ndarray, np.ndarray] | None = None,
                  max_rows: int = MAX_ROWS) -> tuple[dict, dict]:
    """The trajectory over the site in 3-D at true scale (km east, north, up of the pad).

    Returns ``(figure, ranges)``: ``ranges`` are the axes' spans in km, which the
    page's vertical-exaggeration control turns into the scene's aspect ratio
    (``aspectratio`` proportional to the spans = one km is as long on every axis).
    ``impacts`` = (east_m, north_m) of a Monte Carlo's landing points, drawn on the ground.
    """
    h = thinned(flight, max_rows)
    e, n, z = (h[c].to_numpy(dtype=float) / 1e3 for c in ("east_m", "north_m", "altitude_agl_m"))
    t = h["time_s"].to_numpy(dtype=float)
    es, ns = [e], [n]
    bodies = [b for b in getattr(flight, "bodies", []) or [] if len(getattr(b, "history", []))]
    for b in bodies:
        es.append(b.history["east_m"].to_numpy(dtype=float) / 1e3)
        ns.append(b.history["north_m"].to_numpy(dtype=float) / 1e3)
    if impacts is not None:
        es.append(np.asarray(impacts[0], float) / 1e3)
        ns.append(np.asarray(impacts[1], float) / 1e3)
    xlim, ylim = view_box_km(np.concatenate(es), np.concatenate(ns), min_half_km=1.0, pad=0.1)
    data = []
    land, lakes, borders, res = site_outlines(frame, *_box_half_m(xlim, ylim))
    if land or lakes:
        x, y = _joined(land + lakes)
        data.append({"type": "scatter3d", "mode": "lines", "x": x, "y": y, "z": [0.0 if v is not None else None
                                                                              for v in x],
                     "line": {"color": COAST, "width": 3}, "name": f"coastline (GSHHS {res})", "hoverinfo": "skip"})
    if borders:
        x, y = _joined(borders)
        data.append({"type": "scatter3d", "mode": "lines", "x": x, "y": y, "z": [0.0 if v is not None else None
                                                                              for v in x],
                     "line": {"color": BORDER, "width": 2, "dash": "dash"}, "name": "borders", "hoverinfo": "skip"})
    data.append({"type": "scatter3d", "mode": "lines", "x": rounded(e), "y": rounded(n), "z": [0.0] * len(e),
                 "line": {"color": "#999999", "width": 2}, "name": "ground track", "hoverinfo": "skip"})
    phases = h["phase"].astype(str).to_numpy()
    cuts = np.concatenate([[0], phase_changes(phases), [len(phases)]])
    seen = set()
    for s, f in zip(cuts[:-1], cuts[1:]):
        sl = slice(max(s - 1, 0), f)
        phase = phases[s]
        data.append({"type": "scatter3d", "mode": "lines", "x": rounded(e[sl]), "y": rounded(n[sl]),
                     "z": rounded(z[sl]), "customdata": rounded(t[sl]),
                     "line": {"color": PHASE_COLORS.get(phase, "#000000"), "width": 5},
                     "name": phase.replace("_", " "), "legendgroup": phase, "showlegend": phase not in seen,
                     "hovertemplate": "t = %{customdata:.2f} s<br>east %{x:.3f} km<br>north %{y:.3f} km"
                                      "<br>altitude %{z:.3f} km AGL<extra>" + phase.replace("_", " ") + "</extra>"})
        seen.add(phase)
    evs = _events_at(flight, flight.history)
    if evs:
        # Events at nearly one height (apogee and a deployment a second later) take alternate
        # sides and heights of their marker, so their labels do not overprint.
        levels = stagger([v[4] for v in evs], max(float(np.nanmax(z)) * 1e3, 1.0), 0.04)
        sides = ["middle right", "middle left", "top right", "bottom left", "top left", "bottom right"]
        data.append({"type": "scatter3d", "mode": "markers+text", "name": "events",
                     "x": [round(v[2] / 1e3, 5) for v in evs], "y": [round(v[3] / 1e3, 5) for v in evs],
                     "z": [round(v[4] / 1e3, 5) for v in evs], "text": [v[0] for v in evs],
                     "customdata": [round(v[1], 3) for v in evs],
                     "textposition": [sides[lv % len(sides)] for lv in levels],
                     "textfont": {"size": 10}, "marker": {"size": 4, "color": "#000000"},
                     "hovertemplate": "%{text}<br>t = %{customdata:.2f} s<br>altitude %{z:.3f} km AGL<extra></extra>"})
    data.append({"type": "scatter3d", "mode": "markers", "name": "pad", "x": [0.0], "y": [0.0], "z": [0.0],
                 "marker": {"size": 6, "color": "#000000", "symbol": "diamond"},
                 "hovertemplate": f"pad<br>{frame.latitude_deg:.5f}°, {frame.longitude_deg:.5f}°<extra></extra>"})
    s = flight.summary
    if s.get("impact_north_m") is not None:
        data.append({"type": "scatter3d", "mode": "markers", "name": "landing",
                     "x": [s["impact_east_m"] / 1e3], "y": [s["impact_north_m"] / 1e3], "z": [0.0],
                     "marker": {"size": 6, "color": "#c01c28", "symbol": "x"},
                     "hovertemplate": f"landing, {s.get('impact_distance_m', 0) / 1e3:.3f} km from the pad"
                                      f"<br>t = {s.get('impact_time_s') or 0:.1f} s<extra></extra>"})
    for k, b in enumerate(bodies):
        bh = b.history
        color = RUN_COLORS[(k + 2) % len(RUN_COLORS)]
        name = str(getattr(b, "case_name", "") or "stage")
        data.append({"type": "scatter3d", "mode": "lines", "name": f"{name} (dropped)",
                     "x": rounded(bh["east_m"] / 1e3), "y": rounded(bh["north_m"] / 1e3),
                     "z": rounded(bh["altitude_agl_m"] / 1e3), "line": {"color": color, "width": 4, "dash": "dash"},
                     "hovertemplate": "east %{x:.3f} km<br>north %{y:.3f} km<br>altitude %{z:.3f} km<extra>"
                                      + name + "</extra>"})
        bs = b.summary
        if bs.get("impact_north_m") is not None:
            data.append({"type": "scatter3d", "mode": "markers", "name": f"{name} landing",
                         "x": [bs["impact_east_m"] / 1e3], "y": [bs["impact_north_m"] / 1e3], "z": [0.0],
                         "marker": {"size": 5, "color": color, "symbol": "x"}})
    if impacts is not None and len(impacts[0]):
        data.append({"type": "scatter3d", "mode": "markers", "name": f"Monte Carlo landings ({len(impacts[0])})",
                     "x": rounded(np.asarray(impacts[0]) / 1e3, 4), "y": rounded(np.asarray(impacts[1]) / 1e3, 4),
                     "z": [0.0] * len(impacts[0]), "marker": {"size": 1.5, "color": "#1f77b4", "opacity": 0.6},
                     "hoverinfo": "skip"})
    top = max(float(np.nanmax(z)) if len(z) else 0.0, 0.05) * 1.05
    ranges = {"x": xlim[1] - xlim[0], "y": ylim[1] - ylim[0], "z": top}
    layout = {
        "title": {"text": "Trajectory over the site (true scale; vertical exaggeration below)"},
        "scene": {"xaxis": {"title": {"text": "east of pad, km"}, "range": list(xlim)},
                  "yaxis": {"title": {"text": "north of pad, km"}, "range": list(ylim)},
                  "zaxis": {"title": {"text": "altitude above pad, km"}, "range": [0.0, top]},
                  "aspectmode": "manual", "aspectratio": aspect_ratio(ranges, 1.0),
                  "camera": {"eye": {"x": -1.4, "y": -1.4, "z": 0.9}}},
        "legend": {"x": 0.0, "y": 1.0}, "margin": {"l": 0, "r": 0, "t": 40, "b": 0}, "height": 640,
    }
    return {"data": data, "layout": layout}, ranges


def aspect_ratio(ranges: dict, exaggeration: float) -> dict:
    """The scene's aspect ratio for true scale (``exaggeration`` = 1) or a stretched vertical:
    each axis as long as its span in km, the vertical times ``exaggeration``, the longest 1."""
    spans = {"x": ranges["x"], "y": ranges["y"], "z": ranges["z"] * exaggeration}
    big = max(spans.values())
    return {k: round(v / big, 6) for k, v in spans.items()}


# --- time plots with one shared time axis -----------------------------------------------------

def time_plots(flight, max_rows: int = MAX_ROWS, panels=TIME_PANELS) -> dict:
    """Every time plot of :data:`TIME_PANELS` stacked on ONE time axis: zooming one zooms all,
    and the hover shows every panel's values at the cursor's time (``hoversubplots="axis"``),
    each with its unit. Events are dashed vertical lines, their labels staggered in height
    where they would overprint."""
    h = thinned(flight, max_rows)
    t = rounded(h["time_s"].to_numpy(dtype=float), 7)
    present = []
    for title, unit, series in panels:
        cols = [(c, lab, sc) for c, lab, sc in series
                if c in h and np.isfinite(h[c].to_numpy(dtype=float)).any()]
        if cols:
            present.append((title, unit, cols))
    n = len(present)
    gap = 0.012
    height = 1.0 / max(n, 1)
    data, layout = [], {"hovermode": "x unified", "hoversubplots": "axis", "height": 170 * n + 120,
                        "margin": {"l": 70, "r": 20, "t": 50, "b": 50}, "showlegend": False,
                        "title": {"text": "Time plots (one time axis: drag to zoom, double-click to reset)"}}
    annotations, shapes = [], []
    for i, (title, unit, cols) in enumerate(present):
        axis = "y" if i == 0 else f"y{i + 1}"
        top = 1.0 - i * height
        layout["yaxis" if i == 0 else f"yaxis{i + 1}"] = {
            "domain": [max(top - height + gap, 0.0), top - gap], "title": {"text": unit, "font": {"size": 10}},
            "zeroline": False, "automargin": True}
        annotations.append({"text": f"<b>{title}</b>", "xref": "paper", "yref": "paper", "x": 0.0,
                            "y": top - gap, "xanchor": "left", "yanchor": "top", "showarrow": False,
                            "font": {"size": 11}, "bgcolor": "rgba(255,255,255,0.7)"})
        for k, (col, label, scale) in enumerate(cols):
            y = h[col].to_numpy(dtype=float)
            if col in WRAPPED_ANGLES:
                y = unwrap_deg(y)
            data.append({"type": "scatter", "mode": "lines", "x": t, "y": rounded(y * scale), "xaxis": "x",
                         "yaxis": axis, "name": label, "line": {"width": 1.4, "color": RUN_COLORS[k]},
                         "hovertemplate": f"{label}: %{{y:.4~g}} {unit}<extra></extra>"})
    bottom = "y" if n == 1 else f"y{n}"
    layout["xaxis"] = {"anchor": bottom, "title": {"text": "time, s"}, "showspikes": True, "spikemode": "across",
                       "spikesnap": "cursor", "spikethickness": 1, "spikecolor": "#555555", "spikedash": "solid",
                       "hoverformat": ".2f"}
    layout["annotations"], layout["shapes"] = annotations, shapes
    from sdps.plots import _ascent_end_s

    ascent = _ascent_end_s(flight)
    span = ((ascent if ascent is not None else float(t[-1])) - float(t[0])) if len(t) > 1 else 1.0
    evs = _events_at(flight, flight.history)
    # Labels closer than 8 % of the opening view step up one line each (stagger), above the panels.
    levels = stagger([e[1] for e in evs], span, 0.08)
    for (name, when, *_), level in zip(evs, levels):
        shapes.append({"type": "line", "xref": "x", "yref": "paper", "x0": when, "x1": when, "y0": 0, "y1": 1,
                       "line": {"color": "#777777", "width": 1, "dash": "dash"}})
        annotations.append({"text": name, "x": when, "xref": "x", "yref": "paper", "y": 1.0, "yanchor": "bottom",
                            "yshift": 2 + 13 * level, "showarrow": False, "font": {"size": 9, "color": "#444444"},
                            "xanchor": "left"})
    layout["margin"]["t"] = 40 + 13 * (max(levels) + 1 if levels else 0)
    layout["title"].update({"y": 0.995, "yref": "container", "yanchor": "top", "x": 0.0, "xanchor": "left"})
    if ascent is not None:
        # A long descent under canopy follows: open on the ascent (as the static plots do);
        # double-click shows the whole flight.
        layout["xaxis"]["range"] = [float(t[0]), ascent]
        layout["title"]["text"] = (f"Time plots: the ascent, to t = {ascent:.0f} s (double-click: the whole "
                                   f"flight; drag to zoom; one time axis)")
    return {"data": data, "layout": layout}


# --- the map ----------------------------------------------------------------------------------

def _wind_annotation(wind: dict | None) -> list[dict]:
    """An arrow pointing downwind in the map's top-left corner, labelled with the case's wind."""
    if not wind or not wind.get("speed_m_s"):
        return []
    to = math.radians(wind["from_deg"] + 180.0)
    dx, dy = 40 * math.sin(to), -40 * math.cos(to)  # pixels; screen y grows downward
    return [{"x": 0.1, "y": 0.88, "xref": "paper", "yref": "paper", "ax": -dx, "ay": -dy, "text": "",
             "showarrow": True, "arrowhead": 2, "arrowsize": 1.2, "arrowwidth": 2.5, "arrowcolor": "#1a5fb4"},
            {"x": 0.1, "y": 0.80, "xref": "paper", "yref": "paper", "showarrow": False, "yanchor": "top",
             "text": f"wind {wind['speed_m_s']:.1f} m/s<br>from {wind['from_deg'] % 360:.0f}°"
                     + (f"<br>{wind['label']}" if wind.get("label") else ""),
             "font": {"color": "#1a5fb4", "size": 11}, "bgcolor": "rgba(255,255,255,0.75)"}]


def site_map(frame: PadFrame, flight=None, impacts=None, ellipses: Sequence[dict] = (), nominal: dict | None = None,
             wind: dict | None = None, zones: Sequence[dict] = (), title: str = "Ground track",
             members: Sequence[dict] = (), max_rows: int = MAX_ROWS, stages: Sequence[tuple] = ()) -> dict:
    """The map around the pad (km east/north, equal scale): land, lakes, borders, the ground
    track by phase with its events, the landing point; for a Monte Carlo the ``impacts``
    ((east_m, north_m, hover text) arrays), their ``ellipses`` (:mod:`sdps.ellipses` form),
    the ``nominal`` landing (a summary), the case's ``wind`` and range-safety ``zones``
    (``{"name", "east_m", "north_m"}`` outlines); ``stages``: a staged vehicle's dropped stages
    as ``(name, (east_m, north_m), ellipses)``, each in a colour of its own."""
    from sdps.ellipses import ellipse_boundary

    es, ns, data = [np.zeros(1)], [np.zeros(1)], []
    h = None
    if flight is not None and len(flight.history):
        h = thinned(flight, max_rows)
        es.append(h["east_m"].to_numpy(dtype=float) / 1e3)
        ns.append(h["north_m"].to_numpy(dtype=float) / 1e3)
        for b in getattr(flight, "bodies", None) or []:
            if len(getattr(b, "history", [])):
                es.append(b.history["east_m"].to_numpy(dtype=float) / 1e3)
                ns.append(b.history["north_m"].to_numpy(dtype=float) / 1e3)
    if impacts is not None and len(impacts[0]):
        es.append(np.asarray(impacts[0], float) / 1e3)
        ns.append(np.asarray(impacts[1], float) / 1e3)
    bounds = []
    for el in ellipses:
        bn, be = ellipse_boundary(el)
        bounds.append((be / 1e3, bn / 1e3, el))
        es.append(be / 1e3)
        ns.append(bn / 1e3)
    for _name, (se, sn), sells in stages:
        es.append(np.asarray(se, float) / 1e3)
        ns.append(np.asarray(sn, float) / 1e3)
        for el in sells:
            bn, be = ellipse_boundary(el)
            es.append(be / 1e3)
            ns.append(bn / 1e3)
    for m in members:
        es.append(np.asarray([m["east_m"] / 1e3]))
        ns.append(np.asarray([m["north_m"] / 1e3]))
    xlim, ylim = view_box_km(np.concatenate(es), np.concatenate(ns), min_half_km=1.0, pad=0.15)
    land, lakes, borders, res = site_outlines(frame, *_box_half_m(xlim, ylim))
    if land:
        x, y = _joined(land)
        data.append({"type": "scatter", "mode": "lines", "x": x, "y": y, "fill": "toself", "fillcolor": LAND,
                     "line": {"color": COAST, "width": 1}, "name": f"land (GSHHS {res})", "hoverinfo": "skip"})
    if lakes:
        x, y = _joined(lakes)
        data.append({"type": "scatter", "mode": "lines", "x": x, "y": y, "fill": "toself", "fillcolor": WATER,
                     "line": {"color": COAST, "width": 1}, "name": "lakes", "hoverinfo": "skip"})
    if borders:
        x, y = _joined(borders)
        data.append({"type": "scatter", "mode": "lines", "x": x, "y": y, "line": {"color": BORDER, "dash": "dash"},
                     "name": "borders", "hoverinfo": "skip"})
    for z in zones:
        data.append({"type": "scatter", "mode": "lines", "x": rounded(np.asarray(z["east_m"]) / 1e3),
                     "y": rounded(np.asarray(z["north_m"]) / 1e3), "fill": "toself",
                     "fillcolor": "rgba(192,28,40,0.12)", "line": {"color": "#c01c28", "width": 2},
                     "name": f"range safety: {z['name']}",
                     "hovertemplate": f"{z['name']}<extra>range safety</extra>"})
    if h is not None:
        t = h["time_s"].to_numpy(dtype=float)
        e, n = es[1], ns[1]
        phases = h["phase"].astype(str).to_numpy()
        cuts = np.concatenate([[0], phase_changes(phases), [len(phases)]])
        seen = set()
        for s, f in zip(cuts[:-1], cuts[1:]):
            sl = slice(max(s - 1, 0), f)
            phase = phases[s]
            data.append({"type": "scatter", "mode": "lines", "x": rounded(e[sl]), "y": rounded(n[sl]),
                         "customdata": rounded(t[sl]), "line": {"color": PHASE_COLORS.get(phase, "#000"), "width": 2.5},
                         "name": ("nominal: " if impacts is not None else "") + phase.replace("_", " "),
                         "legendgroup": phase, "showlegend": phase not in seen,
                         "hovertemplate": "t = %{customdata:.1f} s<br>east %{x:.3f} km<br>north %{y:.3f} km"
                                          "<extra></extra>"})
            seen.add(phase)
        # The impact is the landing marker's; the other events are labelled on alternate sides.
        evs = [v for v in _events_at(flight, flight.history) if v[0] != "impact"]
        if evs:
            data.append({"type": "scatter", "mode": "markers+text", "name": "events",
                         "x": [round(v[2] / 1e3, 5) for v in evs], "y": [round(v[3] / 1e3, 5) for v in evs],
                         "text": [v[0] for v in evs], "textposition": _text_positions(len(evs)),
                         "marker": {"size": 6, "color": "#000"}, "textfont": {"size": 10},
                         "customdata": [round(v[1], 2) for v in evs],
                         "hovertemplate": "%{text} at t = %{customdata} s<extra></extra>"})
    for k, b in enumerate(b for b in (getattr(flight, "bodies", None) or []) if len(getattr(b, "history", []))):
        # A staged flight's dropped stages: each track from its separation, dashed, and its landing.
        bh, name = thinned(b, max_rows), str(getattr(b, "case_name", "") or "stage")
        color = RUN_COLORS[(k + 2) % len(RUN_COLORS)]
        data.append({"type": "scatter", "mode": "lines", "x": rounded(bh["east_m"] / 1e3),
                     "y": rounded(bh["north_m"] / 1e3), "line": {"color": color, "width": 2, "dash": "dash"},
                     "name": f"{name} (dropped)", "hovertemplate": f"east %{{x:.3f}} km<br>north %{{y:.3f}} km"
                                                                   f"<extra>{name}</extra>"})
        bs = b.summary
        if bs.get("impact_north_m") is not None:
            data.append({"type": "scatter", "mode": "markers", "x": [bs["impact_east_m"] / 1e3],
                         "y": [bs["impact_north_m"] / 1e3], "name": f"{name} landing, "
                                                                    f"{bs.get('impact_distance_m', 0) / 1e3:.2f} km",
                         "marker": {"symbol": "x", "size": 11, "color": color}})
    if impacts is not None and len(impacts[0]):
        kind = "scattergl" if len(impacts[0]) > 2000 else "scatter"
        trace = {"type": kind, "mode": "markers", "x": rounded(np.asarray(impacts[0]) / 1e3, 5),
                 "y": rounded(np.asarray(impacts[1]) / 1e3, 5), "name": f"landings ({len(impacts[0])})",
                 "marker": {"size": 5, "color": "#1f77b4", "opacity": 0.55},
                 "hovertemplate": "east %{x:.3f} km<br>north %{y:.3f} km<br>%{text}<extra>landing</extra>"}
        if len(impacts) > 2:
            trace["text"] = list(impacts[2])
        else:
            trace["hovertemplate"] = "east %{x:.3f} km<br>north %{y:.3f} km<extra>landing</extra>"
        data.append(trace)
    for be, bn, el in bounds:
        p = round(float(el["probability"]), 3)
        data.append({"type": "scatter", "mode": "lines", "x": rounded(be), "y": rounded(bn),
                     "line": {"color": "#000000", "width": 1.8, "dash": ELLIPSE_DASH.get(p, "dashdot")},
                     "name": f"{100 * p:g} % ellipse, {el['semi_major_m'] / 1e3:.2f} x {el['semi_minor_m'] / 1e3:.2f} km",
                     "hovertemplate": f"{100 * p:g} % ellipse: semi-axes {el['semi_major_m']:,.0f} x "
                                      f"{el['semi_minor_m']:,.0f} m<extra></extra>"})
    for k, (name, (se, sn), sells) in enumerate(stages):
        color = RUN_COLORS[(k + 1) % len(RUN_COLORS)]
        data.append({"type": "scattergl" if len(se) > 2000 else "scatter", "mode": "markers",
                     "x": rounded(np.asarray(se) / 1e3, 5), "y": rounded(np.asarray(sn) / 1e3, 5),
                     "name": f"{name} landings ({len(se)})", "marker": {"size": 5, "color": color, "opacity": 0.55},
                     "hovertemplate": f"east %{{x:.3f}} km<br>north %{{y:.3f}} km<extra>{name}</extra>"})
        for el in sells:
            bn, be = ellipse_boundary(el)
            p = round(float(el["probability"]), 3)
            data.append({"type": "scatter", "mode": "lines", "x": rounded(be / 1e3), "y": rounded(bn / 1e3),
                         "line": {"color": color, "width": 1.8, "dash": ELLIPSE_DASH.get(p, "dashdot")},
                         "name": f"{name}: {100 * p:g} % ellipse"})
    if members:
        data.append({"type": "scatter", "mode": "markers+text", "name": "sweep members",
                     "x": [round(m["east_m"] / 1e3, 5) for m in members],
                     "y": [round(m["north_m"] / 1e3, 5) for m in members],
                     "text": [m["label"] for m in members], "textposition": _text_positions(len(members)),
                     "marker": {"size": 8, "color": "#1f77b4"}, "textfont": {"size": 9},
                     "hovertemplate": "%{text}<br>east %{x:.3f} km<br>north %{y:.3f} km<extra></extra>"})
    data.append({"type": "scatter", "mode": "markers", "x": [0.0], "y": [0.0], "name": "pad",
                 "marker": {"symbol": "triangle-up", "size": 12, "color": "#000"},
                 "hovertemplate": f"pad {frame.latitude_deg:.5f}°, {frame.longitude_deg:.5f}°<extra></extra>"})
    landing = nominal if nominal is not None else (flight.summary if flight is not None else None)
    if landing and landing.get("impact_north_m") is not None:
        data.append({"type": "scatter", "mode": "markers", "x": [landing["impact_east_m"] / 1e3],
                     "y": [landing["impact_north_m"] / 1e3],
                     "name": f"{'nominal ' if impacts is not None else ''}landing, "
                             f"{landing.get('impact_distance_m', 0) / 1e3:.2f} km",
                     "marker": {"symbol": "x", "size": 13, "color": "#c01c28", "line": {"width": 1, "color": "#000"}},
                     "hovertemplate": "landing<br>east %{x:.3f} km<br>north %{y:.3f} km<extra></extra>"})
    layout = {"title": {"text": title}, "height": 700, "plot_bgcolor": WATER if (land or lakes) else "#ffffff",
              # Equal scale by shrinking the plot's box, not by widening a range past the outlines' box
              # (the land is drawn for that box only: beyond it the water colour would show).
              "xaxis": {"title": {"text": "east of pad, km"}, "range": list(xlim), "showgrid": True,
                        "gridcolor": "rgba(0,0,0,0.12)", "zeroline": False, "constrain": "domain"},
              "yaxis": {"title": {"text": "north of pad, km"}, "range": list(ylim), "scaleanchor": "x",
                        "scaleratio": 1, "showgrid": True, "gridcolor": "rgba(0,0,0,0.12)", "zeroline": False,
                        "constrain": "domain"},
              "legend": {"bgcolor": "rgba(255,255,255,0.8)", "x": 1.0, "xanchor": "right", "y": 0.0,
                         "yanchor": "bottom"},
              "annotations": _wind_annotation(wind), "hovermode": "closest",
              "margin": {"l": 60, "r": 20, "t": 50, "b": 50}}
    return {"data": data, "layout": layout}


def _text_positions(n: int) -> list[str]:
    """Alternating label sides so neighbouring labels of a track do not overprint."""
    sides = ["top right", "bottom left", "top left", "bottom right"]
    return [sides[i % len(sides)] for i in range(n)]


# --- Monte Carlo and sweep figures ------------------------------------------------------------

def histogram(values, title: str, xlabel: str, unit: str, scale: float, nominal: float | None = None) -> dict:
    """A histogram of one outcome (binned by plotly in the browser) with the nominal value marked."""
    v = np.asarray(values, dtype=float)
    v = v[np.isfinite(v)] * scale
    shapes, annotations = [], []
    if nominal is not None and np.isfinite(nominal):
        shapes.append({"type": "line", "xref": "x", "yref": "paper", "x0": nominal * scale, "x1": nominal * scale,
                       "y0": 0, "y1": 1, "line": {"color": "#c01c28", "width": 2}})
        annotations.append({"x": nominal * scale, "y": 1.0, "xref": "x", "yref": "paper", "text": "nominal",
                            "showarrow": False, "yanchor": "bottom", "font": {"color": "#c01c28"}})
    mean = float(np.mean(v)) if len(v) else float("nan")
    sd = float(np.std(v, ddof=1)) if len(v) > 1 else 0.0
    return {"data": [{"type": "histogram", "x": rounded(v, 6), "name": "samples", "marker": {"color": "#7aa6c2"},
                      "hovertemplate": f"%{{x}} {unit}<br>%{{y}} samples<extra></extra>"}],
            "layout": {"title": {"text": f"{title}: n = {len(v)}, mean {mean:,.3f} {unit}, σ {sd:,.3f} {unit}"},
                       "xaxis": {"title": {"text": xlabel}}, "yaxis": {"title": {"text": "samples"}},
                       "shapes": shapes, "annotations": annotations, "height": 380, "bargap": 0.04,
                       "margin": {"l": 60, "r": 20, "t": 50, "b": 50}}}


def sweep_outcomes(table, keys: Sequence[str], outcomes: Sequence[tuple[str, str, str, float]]) -> dict:
    """Outcomes of a sweep against its first swept key (one line per combination of the other keys)."""
    import pandas as pd

    t = table[table["status"].astype(str) == "ok"] if "status" in table else table
    x_key = keys[0]
    others = list(keys[1:])
    groups = [((), t)] if not others else list(t.groupby(others, sort=True))
    data, layout = [], {"height": 300 * len(outcomes) + 80, "hovermode": "closest",
                        "title": {"text": f"Outcomes against {x_key}"}, "margin": {"l": 70, "r": 20, "t": 50, "b": 50}}
    frac = 1.0 / len(outcomes)
    for i, (col, label, unit, scale) in enumerate(outcomes):
        axis = "" if i == 0 else str(i + 1)
        layout[f"yaxis{axis}"] = {"domain": [1 - (i + 1) * frac + 0.04, 1 - i * frac - 0.02],
                                  "title": {"text": f"{label}, {unit}"}}
        layout[f"xaxis{axis}"] = {"anchor": f"y{axis}", "title": {"text": x_key}, "matches": "x" if i else None}
        if not i:
            layout["xaxis"].pop("matches")
        for k, (values, g) in enumerate(groups):
            if col not in g:
                continue
            g = g.sort_values(x_key)
            if not isinstance(values, tuple):
                values = (values,)
            name = ", ".join(f"{kk} = {vv}" for kk, vv in zip(others, values)) or label
            x = g[x_key].tolist() if not pd.api.types.is_numeric_dtype(g[x_key]) else rounded(g[x_key], 8)
            data.append({"type": "scatter", "mode": "lines+markers", "x": x, "y": rounded(g[col] * scale),
                         "xaxis": f"x{axis}", "yaxis": f"y{axis}", "name": name, "legendgroup": name,
                         "showlegend": i == 0 and bool(others), "line": {"color": RUN_COLORS[k % len(RUN_COLORS)]},
                         "hovertemplate": f"{x_key} = %{{x}}<br>{label}: %{{y:.5~g}} {unit}<extra>{name}</extra>"})
    return {"data": data, "layout": layout}
