"""Aerodynamics estimated from a case's components (or its ``[aerodynamics.geometry]``), and its plots.

>>> import sdps
>>> est = sdps.aero.estimate("examples/validation-vehicle-geometry.toml")   # doctest: +SKIP
>>> est.points[["mach", "cd_power_off", "cp_station_m"]]                     # doctest: +SKIP
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

import pandas as pd

from sdps import _core
from sdps.flight import CaseLike, load_case

__all__ = ["Estimate", "estimate", "estimate_geometry", "plot"]


@dataclass
class Estimate:
    """The estimated table (sdps CSV text), its per-Mach summary at zero incidence, and each
    component's share of CD (power off) and CN_alpha at each Mach number (``components``: one row
    per component and Mach number; the shares sum to the totals)."""

    table_csv: str
    points: pd.DataFrame
    notes: list
    components: pd.DataFrame
    #: The station the table's rate derivatives (cmq, cnr, cn_q, cy_r) are about: the dry CG, m aft of
    #: the nose tip. A case flying the written table gives it as ``[aerodynamics] damping_reference_m``.
    damping_reference_m: float = float("nan")

    def shares(self, mach: float) -> pd.DataFrame:
        """Each component's CD and CN_alpha at the tabulated Mach number nearest ``mach``, with its
        percentage of the total: what a change to one component does."""
        c = self.components
        node = c["mach"].iloc[(c["mach"] - mach).abs().argmin()]
        rows = c[c["mach"] == node].drop(columns="mach").reset_index(drop=True)
        for col in ("cd_power_off", "cn_alpha_per_rad"):
            total = rows[col].sum()
            rows[col.split("_")[0] + "_percent" if col == "cd_power_off" else "cn_alpha_percent"] = (
                100 * rows[col] / total if total else 0.0)
        return rows[["name", "cd_power_off", "cd_percent", "cn_alpha_per_rad", "cn_alpha_percent"]]

    def write_table(self, path: str | os.PathLike) -> Path:
        path = Path(path)
        path.write_text(self.table_csv)
        return path


def estimate(case: CaseLike) -> Estimate:
    """Estimates the aerodynamics of a case from its components (or its ``[aerodynamics.geometry]``)."""
    raw = _core.estimate_aero(load_case(case))
    return Estimate(raw["table_csv"], pd.DataFrame({k: v for k, v in raw["points"].items()}), list(raw["notes"]),
                    pd.DataFrame({k: v for k, v in raw["components"].items()}), float(raw["damping_reference_m"]))


def estimate_geometry(geometry: dict, reference_area_m2: float, reference_diameter_m: float,
                      cg_station_m: float, mach, altitude_m: float = 0.0) -> pd.DataFrame:
    """Per-Mach estimate (zero incidence) of a geometry dict in the ``[aerodynamics.geometry]`` schema."""
    import json

    raw = _core.estimate_aero_geometry(json.dumps(geometry), float(reference_area_m2), float(reference_diameter_m),
                                       float(cg_station_m), [float(m) for m in mach], float(altitude_m))
    return pd.DataFrame({k: v for k, v in raw.items()})


def plot(est: Estimate, outdir: str | os.PathLike, flight=None) -> list[Path]:
    """Writes aero_cd.png, aero_cn_alpha.png, aero_cp.png, aero_rates.png (Cmq, CN_q, Clp and the roll
    forcing; all against Mach), aero_alpha.png (CN, CA and
    CP against the angle of attack at several Mach numbers) and, given a flight,
    static_margin.png (static margin in calibres from rail exit to apogee)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    p = est.points
    paths = []

    def save(fig, name):
        path = outdir / name
        fig.tight_layout()
        fig.savefig(path, dpi=120)
        plt.close(fig)
        paths.append(path)

    fig, ax = plt.subplots(figsize=(7, 4))
    ax.plot(p["mach"], p["cd_power_off"], label="CD power off")
    ax.plot(p["mach"], p["cd_power_on"], "--", label="CD power on")
    ax.plot(p["mach"], p["cd_friction"], ":", label="skin friction")
    ax.set_xlabel("Mach")
    ax.set_ylabel("CD (zero incidence)")
    ax.grid(True, alpha=0.3)
    ax.legend()
    save(fig, "aero_cd.png")

    fig, ax = plt.subplots(figsize=(7, 4))
    ax.plot(p["mach"], p["cn_alpha_per_rad"], label="total")
    ax.plot(p["mach"], p["cn_alpha_fins_per_rad"], "--", label="fins (with body interference)")
    ax.set_xlabel("Mach")
    ax.set_ylabel("CN_alpha, per rad")
    ax.grid(True, alpha=0.3)
    ax.legend()
    save(fig, "aero_cn_alpha.png")

    fig, ax = plt.subplots(figsize=(7, 4))
    ax.plot(p["mach"], p["cp_station_m"])
    ax.set_xlabel("Mach")
    ax.set_ylabel("CP, m aft of the nose tip")
    ax.grid(True, alpha=0.3)
    save(fig, "aero_cp.png")

    # The rate derivatives and the roll forcing against Mach (about the dry CG; the flight moves
    # cmq and cn_q to the current CG).
    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    for col, label in (("cmq", "Cmq"), ("cn_q", "CN_q"), ("clp", "Clp")):
        if col in p:
            axes[0].plot(p["mach"], p[col], label=label)
    axes[0].set_ylabel("per unit rate x d / 2V")
    if "cl_forcing" in p:
        axes[1].plot(p["mach"], p["cl_forcing"])
    axes[1].set_ylabel("roll forcing Cl_f (fin cant)")
    for ax in axes:
        ax.set_xlabel("Mach")
        ax.grid(True, alpha=0.3)
    axes[0].legend()
    save(fig, "aero_rates.png")

    # Against the angle of attack (0-180 deg, the table the flight reads) at a few Mach numbers.
    import io

    table = pd.read_csv(io.StringIO(est.table_csv), comment="#")
    fig, axes = plt.subplots(1, 3, figsize=(13, 4))
    machs = sorted(set(table["mach"]))
    for m in [x for x in (0.3, 0.8, 1.2, 2.0, 3.0) if machs[0] <= x <= machs[-1]]:
        node = min(machs, key=lambda x: abs(x - m))
        rows = table[table["mach"] == node]
        label = f"Mach {node:g}"
        axes[0].plot(rows["alpha_deg"], rows["cn"], label=label)
        ca = rows["ca_power_off"] if "ca_power_off" in rows else rows.get("ca")
        if ca is not None:
            axes[1].plot(rows["alpha_deg"], ca, label=label)
        axes[2].plot(rows["alpha_deg"], rows["cp_station_m"], label=label)
    for ax, name in zip(axes, ("CN", "CA (power off)", "CP, m aft of the nose tip")):
        ax.set_xlabel("total angle of attack, deg")
        ax.set_ylabel(name)
        ax.grid(True, alpha=0.3)
    axes[0].legend()
    save(fig, "aero_alpha.png")

    if flight is not None:
        h = flight.history
        up = h[h["phase"].isin(["powered", "coast"])]
        apogee = flight.summary.get("apogee_time_s")
        if apogee is not None:
            up = up[up["time_s"] <= apogee]
        fig, ax = plt.subplots(figsize=(7, 4))
        ax.plot(up["time_s"], up["static_margin_cal"])
        ax.set_xlabel("time, s")
        ax.set_ylabel("static margin, calibres")
        ax.grid(True, alpha=0.3)
        save(fig, "static_margin.png")
    return paths
