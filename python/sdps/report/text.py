"""Readable text of a flight summary."""

from __future__ import annotations


def _fmt(value, unit="", digits=1):
    if value is None:
        return "-"
    return f"{value:,.{digits}f}{(' ' + unit) if unit else ''}"


def aerodynamics_text(aero: dict | None) -> str:
    """One line naming the aerodynamics flown and where each coefficient came from."""
    if not aero:
        return "-"
    what = aero.get("kind", "")
    if aero.get("table"):
        what += f" {aero['table']}"
    parts = [f"drag: {aero.get('drag')}", f"normal force: {aero.get('normal_force')}",
             f"CP: {aero.get('centre_of_pressure')}", f"damping: {aero.get('damping')}"]
    return f"{what} ({'; '.join(parts)})"


def stability_text(s: dict) -> str:
    """Static margins at rail exit and over the powered ascent, in calibres."""
    exit_cal = s.get("static_margin_at_rail_exit_cal")
    lo, hi = s.get("static_margin_min_powered_cal"), s.get("static_margin_max_powered_cal")
    text = f"{_fmt(exit_cal, 'cal', 2)} at rail exit" if exit_cal is not None else "no CP at rail exit"
    if lo is not None:
        text += f", {lo:.2f} to {hi:.2f} cal powered"
    return text


def summary_table(summary: dict, events: list | None = None) -> str:
    """The summary as an aligned two-column table."""
    s = summary
    rows = [
        ("Case", s.get("name", "")),
        ("Rail exit", f"t = {_fmt(s.get('rail_exit_time_s'), 's', 2)}, speed {_fmt(s.get('rail_exit_speed_m_s'), 'm/s')}"
         if s.get("rail_exit_time_s") is not None else "-"),
        # With rail guides (lugs, buttons): the forward guide leaves first, then the tip-off about the aft one.
        ("Tip-off", f"forward guide free at t = {_fmt(s.get('fore_guide_exit_time_s'), 's', 2)}, "
                    f"{_fmt(s.get('fore_guide_exit_speed_m_s'), 'm/s')}; {_fmt(s.get('tip_off_rate_deg_s'), 'deg/s', 2)}, "
                    f"turned {_fmt(s.get('tip_off_attitude_change_deg'), 'deg', 3)} at rail exit")
        if s.get("fore_guide_exit_time_s") is not None else None,
        ("Burnout", f"t = {_fmt(s.get('burnout_time_s'), 's', 2)}, {_fmt(s.get('burnout_altitude_agl_m'), 'm AGL', 0)}, "
                    f"{_fmt(s.get('burnout_speed_m_s'), 'm/s')}, Mach {_fmt(s.get('burnout_mach'), '', 2)}"
         if s.get("burnout_time_s") is not None else "-"),
        ("Liquid runout", f"t = {_fmt(s.get('liquid_runout_time_s'), 's', 2)}")
        if s.get("liquid_runout_time_s") is not None else None,
        ("Motor impulse", _fmt(s.get("total_impulse_ns"), "N s", 0))
        if s.get("total_impulse_ns") is not None else None,
        ("Max Mach", f"{_fmt(s.get('max_mach'), '', 3)} at t = {_fmt(s.get('max_mach_time_s'), 's', 2)}"),
        ("Max speed", _fmt(s.get("max_speed_m_s"), "m/s")),
        ("Max dynamic pressure", _fmt(s.get("max_dynamic_pressure_pa", 0) / 1000.0, "kPa", 2)),
        ("Max acceleration", f"{_fmt(s.get('max_acceleration_m_s2'), 'm/s^2')} "
                             f"({_fmt(s.get('max_acceleration_m_s2', 0) / 9.80665, 'g', 2)})"),
        ("Apogee", f"{_fmt(s.get('apogee_agl_m'), 'm AGL', 1)} ({_fmt(s.get('apogee_msl_m'), 'm MSL', 1)}) "
                   f"at t = {_fmt(s.get('apogee_time_s'), 's', 2)}" if s.get("apogee_agl_m") is not None else "-"),
    ]
    rows.insert(1, ("Aerodynamics", aerodynamics_text(s.get("aerodynamics"))))
    rows.insert(2, ("Static margin", stability_text(s)))
    rows = [r for r in rows if r is not None]
    for d in s.get("deployments", []):
        rows.append((f"Deploy {d['name']}", f"t = {d['time_s']:.2f} s, {d['altitude_agl_m']:,.0f} m AGL, "
                                            f"{d['speed_m_s']:.1f} m/s"))
    if s.get("impact_time_s") is not None:
        rows.append(("Impact", f"t = {_fmt(s['impact_time_s'], 's', 2)}, {_fmt(s.get('impact_speed_m_s'), 'm/s')}"
                               f"{' under canopy' if s.get('under_canopy_at_end') else ''}"))
        rows.append(("Impact point", f"{s['impact_latitude_deg']:.5f} deg, {s['impact_longitude_deg']:.5f} deg: "
                                     f"{_fmt(s.get('impact_distance_m'), 'm', 0)} from the pad, bearing "
                                     f"{_fmt(s.get('impact_bearing_deg'), 'deg', 1)}"))
    rows.append(("Flight time", _fmt(s.get("flight_time_s"), "s", 2)))
    if s.get("time_outside_aero_table_s", 0) > 0:
        rows.append(("Outside aero table", _fmt(s["time_outside_aero_table_s"], "s", 2)))
    rows.append(("End", s.get("end_reason", "")))
    rows.append(("Integrator", f"{s.get('steps', 0)} steps, {s.get('evaluations', 0)} evaluations"))
    for i, line in enumerate(s.get("assumed_defaults", [])):
        rows.append(("Assumed" if i == 0 else "", line))
    width = max(len(r[0]) for r in rows)
    return "\n".join(f"{k:<{width}}  {v}" for k, v in rows)
