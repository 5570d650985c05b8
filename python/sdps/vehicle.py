"""The vehicle's mass budget and a side-view drawing of it.

>>> import sdps
>>> report = sdps.vehicle.budget("examples/validation-vehicle.toml")
>>> report["burnout"]["mass_kg"]                     # doctest: +SKIP
36.0
>>> print(sdps.vehicle.budget_table(report))         # doctest: +SKIP
>>> sdps.vehicle.draw(report, "out/vehicle")          # doctest: +SKIP

The numbers come from the Rust core (the same mass model the flight uses):
each component's mass and CG at ignition, and the totals at ignition and at
burnout (mass, CG, inertia tensor about the CG, static margin). The drawing is
the x-y plane: stations aft of the nose tip to the right, starboard (+y) up;
fins are projected (a fin rolled by phi shows (r_b + h) cos phi).
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from sdps import _core
from sdps.flight import CaseLike, load_case

__all__ = ["budget", "budget_table", "draw"]


def budget(case: CaseLike) -> dict[str, Any]:
    """The mass budget, totals and outline of a case's vehicle, as a dict."""
    return json.loads(_core.vehicle_report(load_case(case)))


def _f(value, digits=3) -> str:
    if value is None:
        return "-"
    if abs(value) < 0.5 * 10.0 ** -digits:
        value = 0.0  # no "-0.000" for rounding noise
    return f"{value:.{digits}f}"


def budget_table(report: dict[str, Any]) -> str:
    """The budget as aligned text: one line per component, then the totals."""
    items = report["components"]
    w = max([len("component")] + [len(c["name"]) for c in items])
    s = max([len("shape")] + [len(c["shape"]) for c in items])
    lines = [f"Mass budget: {report['name']}", ""]
    lines.append(f"{'component':<{w}}  {'shape':<{s}}  {'mass kg':>9}  {'CG m':>7}  {'burnout kg':>10}")
    lines.append("-" * len(lines[-1]))
    for c in items:
        lines.append(f"{c['name']:<{w}}  {c['shape']:<{s}}  {c['mass_kg']:9.3f}  {c['cg_station_m']:7.3f}  "
                     f"{c['burnout_mass_kg']:10.3f}")
    ign, out = report["ignition"], report["burnout"]
    lines += ["", f"{'':<26}{'ignition':>12}{'burnout':>12}"]

    def row(label, a, b, digits=3):
        lines.append(f"{label:<26}{_f(a, digits):>12}{_f(b, digits):>12}")

    row("mass (kg)", ign["mass_kg"], out["mass_kg"])
    row("CG (m aft of the tip)", ign["cg_station_m"], out["cg_station_m"])
    for i, name in enumerate(["Ixx", "Iyy", "Izz"]):
        row(f"{name} about CG (kg m^2)", ign["inertia_kg_m2"][i], out["inertia_kg_m2"][i], 4)
    for i, name in enumerate(["Ixy", "Ixz", "Iyz"]):
        row(f"{name} about CG (kg m^2)", ign["products_of_inertia_kg_m2"][i], out["products_of_inertia_kg_m2"][i], 4)
    if report.get("cp_station_m") is not None:
        row("static margin (calibers)", ign["static_margin_cal"], out["static_margin_cal"], 2)
        mach = report.get("cp_mach")
        at = f" at Mach {mach:g}" if mach is not None else ""
        lines.append(f"  (CP {report['cp_station_m']:.3f} m{at}, reference diameter "
                     f"{report['reference_diameter_m']:.3f} m)")
    else:
        lines.append(f"{'static margin (calibers)':<26}{'-':>12}{'-':>12}")
        lines.append("  (no centre of pressure: the aerodynamics gives no normal force; see the notes)")
    lines.append("")
    lines.append(f"propellant: {report['propellant_mass_kg']:.3f} kg (oxidizer {report['oxidizer_mass_kg']:.3f} kg, "
                 f"fuel {report['fuel_mass_kg']:.3f} kg)")
    for note in report.get("notes", []):
        lines.append(f"note: {note}")
    return "\n".join(lines)


# Drawing style per outline role: (face colour, edge colour, z-order, legend label).
_STYLE = {
    "body": ("#d9d9d9", "#333333", 1, "structure"),
    "fins": ("#9fb4c7", "#2b4a66", 2, "fins"),
    "parachute": ("#f4b183", "#a0522d", 3, "parachute (packed)"),
    "tank": ("#ffffff", "#1f5fa8", 3, "oxidizer tank"),
    "liquid": ("#8ec5ff", "#1f5fa8", 4, "liquid oxidizer at ignition"),
    "grain": ("#e8c36a", "#8a6d1d", 4, "fuel grain"),
    "port": ("#ffffff", "#8a6d1d", 5, None),
    "motor": ("#7f7f7f", "#404040", 3, "motor hardware"),
}


def _cg_marker(ax, x: float, r: float, color: str, label: str, z: int = 10) -> None:
    """The usual CG symbol: a circle of radius ``r`` with two filled quadrants."""
    from matplotlib.patches import Circle, Wedge

    ax.add_patch(Circle((x, 0.0), r, facecolor="white", edgecolor=color, linewidth=1.2, zorder=z))
    for start in (0, 180):
        ax.add_patch(Wedge((x, 0.0), r, start, start + 90, facecolor=color, edgecolor=color, zorder=z + 1))
    ax.plot([], [], marker="o", linestyle="none", markerfacecolor="white", markeredgecolor=color, label=label)


def draw(report: dict[str, Any], path: str | Path) -> list[Path]:
    """Draws the side view with the CG (ignition, burnout) and the CP; writes
    ``path`` with the suffixes .png and .svg and returns both paths."""
    import matplotlib

    matplotlib.use("Agg", force=True)
    from matplotlib.figure import Figure
    from matplotlib.patches import Polygon

    length = max(report["length_m"], 1e-3)
    fig = Figure(figsize=(12, 3.0), dpi=150, layout="constrained")
    ax = fig.add_subplot()
    labelled = set()
    points = []
    ymax = 0.5 * report["reference_diameter_m"]
    for outline in report["outlines"]:
        role = outline["role"]
        if role == "point":
            for poly in outline["polygons"]:
                points.append((outline["name"], poly[0][0], poly[0][1]))
            continue
        face, edge, z, label = _STYLE.get(role, _STYLE["body"])
        alpha = 0.35 if role == "body" else 0.9
        for poly in outline["polygons"]:
            if len(poly) < 3:
                continue
            use_label = label if label and label not in labelled else None
            labelled.add(label)
            ax.add_patch(Polygon(poly, closed=True, facecolor=face, edgecolor=edge, linewidth=0.8, alpha=alpha,
                                 zorder=z, label=use_label))
            ymax = max(ymax, max(abs(p[1]) for p in poly))
    for i, (name, x, y) in enumerate(points):
        ax.plot([x], [y], marker="D", markersize=4, color="#444444", zorder=8,
                label="point masses" if i == 0 else None)
        dy = 0.045 if i % 2 == 0 else -0.06
        ax.annotate(name, (x, y), (x, y + dy), fontsize=6, ha="center", color="#444444", zorder=8)
    ign, out = report["ignition"], report["burnout"]
    r = 0.12 * report["reference_diameter_m"]
    _cg_marker(ax, ign["cg_station_m"], r, "#000000", f"CG at ignition {ign['cg_station_m']:.3f} m")
    _cg_marker(ax, out["cg_station_m"], r, "#2e7d32", f"CG at burnout {out['cg_station_m']:.3f} m")
    if report.get("cp_station_m") is not None:
        mach = report.get("cp_mach")
        at = f" (Mach {mach:g})" if mach is not None else ""
        ax.plot([report["cp_station_m"]], [0.0], marker="o", markersize=7, color="#c62828", linestyle="none",
                zorder=12, label=f"CP{at} {report['cp_station_m']:.3f} m")
    ax.set_xlim(-0.03 * length, 1.03 * length)
    ax.set_ylim(-1.35 * ymax, 1.35 * ymax)
    ax.set_aspect("equal")
    ax.set_xlabel("station aft of the nose tip (m)")
    ax.set_ylabel("y, starboard (m)")
    margin = ign.get("static_margin_cal")
    extra = f", static margin {margin:.2f} cal at ignition" if margin is not None else ""
    ax.set_title(f"{report['name']}: {ign['mass_kg']:.2f} kg at ignition, {out['mass_kg']:.2f} kg empty{extra}",
                 fontsize=9)
    ax.grid(True, linewidth=0.3, alpha=0.5)
    ax.legend(fontsize=6, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)
    base = Path(path)
    base.parent.mkdir(parents=True, exist_ok=True)
    written = []
    for suffix in (".png", ".svg"):
        target = base.with_suffix(suffix)
        fig.savefig(target)
        written.append(target)
    return written
