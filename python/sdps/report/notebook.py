"""Rich display of results in Jupyter: ``Flight._repr_html_`` and ``MonteCarloResult._repr_html_``
show these tables; ``Flight.info()`` prints the full text summary (:func:`sdps.report.summary_table`)."""

from __future__ import annotations

import html as _html

import numpy as np


def _num(value, unit: str = "", digits: int = 1, scale: float = 1.0) -> str:
    if value is None or (isinstance(value, float) and not np.isfinite(value)):
        return "-"
    return f"{value * scale:,.{digits}f}{(' ' + unit) if unit else ''}"


def _table(rows, title: str, note: str = "") -> str:
    body = "".join(f"<tr><th style='text-align:left;padding-right:1em'>{_html.escape(k)}</th>"
                   f"<td style='text-align:left'>{_html.escape(v)}</td></tr>" for k, v in rows)
    extra = f"<div style='font-size:90%;color:#555'>{_html.escape(note)}</div>" if note else ""
    return f"<div class='sdps-summary'><b>{_html.escape(title)}</b><table>{body}</table>{extra}</div>"


def flight_html_summary(flight) -> str:
    """The key numbers of a flight as an HTML table (apogee, Mach, burnout, landing, end)."""
    s = flight.summary
    rows = [
        ("Apogee", f"{_num(s.get('apogee_agl_m'), 'm AGL')} at t = {_num(s.get('apogee_time_s'), 's', 2)}"),
        ("Max Mach", f"{_num(s.get('max_mach'), '', 3)} ({_num(s.get('max_speed_m_s'), 'm/s')})"),
        ("Max dynamic pressure", _num(s.get("max_dynamic_pressure_pa"), "kPa", 2, 1e-3)),
        ("Rail exit", f"{_num(s.get('rail_exit_speed_m_s'), 'm/s')} at t = {_num(s.get('rail_exit_time_s'), 's', 2)}"),
        ("Static margin at rail exit", _num(s.get("static_margin_at_rail_exit_cal"), "cal", 2)),
        ("Burnout", f"t = {_num(s.get('burnout_time_s'), 's', 2)}, Mach {_num(s.get('burnout_mach'), '', 2)}"),
    ]
    for d in s.get("deployments", []):
        rows.append((f"Deploy {d['name']}", f"t = {d['time_s']:.2f} s, {d['altitude_agl_m']:,.0f} m AGL, "
                                            f"{d['speed_m_s']:.1f} m/s"))
    if s.get("impact_distance_m") is not None:
        rows.append(("Landing", f"{_num(s['impact_distance_m'], 'm', 0)} from the pad, bearing "
                                f"{_num(s.get('impact_bearing_deg'), 'deg')}, {_num(s.get('impact_speed_m_s'), 'm/s')}"))
    rows.append(("Flight time", _num(s.get("flight_time_s"), "s", 2)))
    rows.append(("End", str(getattr(flight, "end_reason", "") or s.get("end_reason", ""))))
    for b in getattr(flight, "bodies", []) or []:
        bs = b.summary
        rows.append((f"Stage {b.case_name}", f"apogee {_num(bs.get('apogee_agl_m'), 'm AGL')}, lands "
                                             f"{_num(bs.get('impact_distance_m'), 'm', 0)} from the pad"))
    warnings = s.get("warnings", [])
    note = f"{len(flight.history):,} history rows; {len(warnings)} warning(s)" + (
        ": " + "; ".join(w["message"] for w in warnings[:3]) if warnings else "") + "; flight.info() prints all"
    return _table(rows, f"Flight: {flight.case_name}", note)


def monte_carlo_html_summary(result) -> str:
    """The statistics of a Monte Carlo (or a sweep) as an HTML table."""
    s, t = result.summary, result.table
    status = s.get("status", {})
    rows = [("Flights", f"{len(t):,}" + (f" ({', '.join(f'{k}: {v}' for k, v in status.items())})"
                                         if isinstance(status, dict) and status else ""))]
    outcomes = s.get("outcomes", {})
    for key, label, unit, scale, digits in (("apogee_agl_m", "Apogee", "m AGL", 1.0, 0),
                                            ("max_mach", "Max Mach", "", 1.0, 3),
                                            ("impact_distance_m", "Landing distance", "m", 1.0, 0),
                                            ("flight_time_s", "Flight time", "s", 1.0, 1)):
        o = outcomes.get(key)
        if isinstance(o, dict) and o.get("mean") is not None:
            rows.append((label, f"mean {_num(o['mean'], unit, digits, scale)}, σ {_num(o.get('sd'), unit, digits, scale)}"
                                f", {_num(o.get('min'), '', digits, scale)} to {_num(o.get('max'), '', digits, scale)}"))
    for e in (s.get("landing") or {}).get("ellipses", []):
        rows.append((f"{100 * e['coverage']:g} % ellipse", f"{_num(e['semi_major_m'], 'm', 0)} x "
                                                           f"{_num(e['semi_minor_m'], 'm', 0)}, major axis "
                                                           f"{_num(e.get('major_axis_bearing_deg'), 'deg')}"))
    kind = "Sweep" if "sets" in s else "Monte Carlo"
    where = f"; results in {result.output}" if getattr(result, "output", None) else ""
    return _table(rows, f"{kind}: {s.get('case', '')}", f"table: result.table ({len(t.columns)} columns){where}")
