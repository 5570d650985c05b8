"""``sdps.compare([flight_a, flight_b])``: several flights (designs, cases) overlaid on the same axes."""

from __future__ import annotations

from typing import Sequence

from sdps.errors import InputError

#: column -> (axis label, scale) of the panels compare draws by default.
DEFAULT_COLUMNS = ("altitude_agl_m", "speed_m_s", "mach", "static_margin_cal")
_LABELS = {"altitude_agl_m": ("altitude above pad, km", 1e-3), "altitude_msl_m": ("altitude MSL, km", 1e-3),
           "speed_m_s": ("speed, m/s", 1.0), "airspeed_m_s": ("airspeed, m/s", 1.0), "mach": ("Mach", 1.0),
           "static_margin_cal": ("static margin, cal", 1.0), "thrust_n": ("thrust, N", 1.0),
           "mass_kg": ("mass, kg", 1.0), "alpha_deg": ("angle of attack α, deg", 1.0),
           "acceleration_m_s2": ("acceleration, m/s²", 1.0), "dynamic_pressure_pa": ("dynamic pressure, kPa", 1e-3)}


def compare(flights: Sequence, columns: Sequence[str] = DEFAULT_COLUMNS, labels: Sequence[str] | None = None,
            ground_track: bool = True, t_max_s: float | None = None):
    """One matplotlib figure overlaying ``flights`` (each a :class:`sdps.Flight`): a panel per
    history column against time, and (``ground_track``) their ground tracks on one plan view
    with each landing point. ``labels`` name the flights (default: their case names)."""
    import matplotlib.pyplot as plt

    flights = list(flights)
    if not flights:
        raise InputError("sdps.compare: expected at least one flight")
    if labels is not None and len(labels) != len(flights):
        raise InputError(f"sdps.compare: labels has {len(labels)} names for {len(flights)} flights")
    names = list(labels) if labels is not None else [f.case_name or f"flight {i + 1}" for i, f in enumerate(flights)]
    if len(set(names)) < len(names):
        names = [f"{n} ({i + 1})" for i, n in enumerate(names)]
    columns = list(columns)
    for c in columns:
        if not any(c in f.history for f in flights):
            raise InputError(f"sdps.compare: column {c!r} is in no flight's history")
    panels = len(columns) + (1 if ground_track else 0)
    ncols = 2 if panels > 1 else 1
    nrows = (panels + ncols - 1) // ncols
    fig, axes = plt.subplots(nrows, ncols, figsize=(6.0 * ncols, 3.6 * nrows), squeeze=False)
    flat = list(axes.ravel())
    for ax, column in zip(flat, columns):
        label, scale = _LABELS.get(column, (column, 1.0))
        for k, (flight, name) in enumerate(zip(flights, names)):
            h = flight.history
            if column not in h:
                continue
            rows = h if t_max_s is None else h[h["time_s"] <= t_max_s]
            ax.plot(rows["time_s"], rows[column].to_numpy(dtype=float) * scale, linewidth=1.2, label=name,
                    color=f"C{k}")
        ax.set_xlabel("time, s")
        ax.set_ylabel(label)
        ax.grid(True, linewidth=0.3)
    if ground_track:
        ax = flat[len(columns)]
        for k, (flight, name) in enumerate(zip(flights, names)):
            h = flight.history
            ax.plot(h["east_m"] / 1e3, h["north_m"] / 1e3, color=f"C{k}", linewidth=1.2, label=name)
            s = flight.summary
            if s.get("impact_north_m") is not None:
                ax.plot(s["impact_east_m"] / 1e3, s["impact_north_m"] / 1e3, marker="X", color=f"C{k}",
                        markersize=8, linestyle="none")
        ax.plot(0, 0, marker="^", color="k", linestyle="none", label="pad")
        ax.set_aspect("equal", adjustable="datalim")
        ax.set_xlabel("east of pad, km")
        ax.set_ylabel("north of pad, km")
        ax.grid(True, linewidth=0.3)
        ax.set_title("ground tracks (X: landing)", fontsize=9)
    for ax in flat[panels:]:
        ax.axis("off")
    flat[0].legend(fontsize=8)
    fig.suptitle("Compared: " + " / ".join(names), fontsize=10)
    fig.tight_layout()
    return fig
