"""NASA TM-2015-218675 atmospheric check cases Atmos_01, 02, 03, 05, 06, 07 (verification).

Each case flies its example file (examples/nasa/) and compares the state at t = 30 s with SIM 4,
the study's reference solution, whose last second is committed in
crates/sdps-core/tests/data/nasa-sim4/ (a U.S. Government work), so the comparison runs on any
clone. Where ../shared/validation/nasa-eom holds SIM 4's whole solution, the state error over the
30 s is also plotted, beside the spread of the other NASA simulators.

Tolerances are the ones of crates/sdps-core/tests/suite/nasa_check_cases.rs, from the spread of the six
NASA simulators themselves (docs/validation/nasa-spread.md).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pandas as pd

import sdps
from sdps.validate.registry import CaseResult, Context, case

FT = 0.3048
OMEGA_EARTH = 7.292115e-5          # rad/s, the check cases' Earth rate (NIMA TR8350.2)
SOURCE = "NASA TM-2015-218675 SIM 4"

DRAG_FREE = ("NASA's drag-free solutions agree to ~1 mm and 3.5e-5 m/s (SIM 1/3 vs 4, "
             "docs/validation/nasa-spread.md)")
DRAG = ("SIM 4 and SIM 6, both with the exact US 1976 atmosphere as sdps, agree to 3.3 mm and 3.8e-4 m/s "
        "(docs/validation/nasa-spread.md)")

#: (example file, NASA case, position m, velocity m/s, attitude deg or None, rates deg/s or None, why)
CASES = [
    ("atmos_01_dragless_sphere", "Atmos_01", "dragless sphere: J2 gravitation, rotating WGS 84",
     1e-3, 1e-4, 1e-4, None, DRAG_FREE),
    ("atmos_02_tumbling_brick", "Atmos_02", "tumbling brick: torque-free rotation, Euler angles",
     1e-3, 1e-4, 5e-3, 5e-3, DRAG_FREE + "; attitude SIM 4 vs SIM 6: 2.3e-3 deg, rates 2.9e-3 deg/s"),
    ("atmos_03_damped_brick", "Atmos_03", "damped brick: rate-damping moments",
     1e-3, 1e-4, 0.02, 5e-3, DRAG_FREE + "; attitude: the family spreads 0.05-0.56 deg (SIM 6 damps "
     "Earth-relative rates), sdps damps inertial rates as SIM 4 and holds 0.02 deg"),
    ("atmos_05_sphere_round_earth", "Atmos_05", "sphere with drag over a rotating spherical Earth",
     5e-3, 1e-3, 1e-3, 1e-6, DRAG),
    ("atmos_06_sphere_wgs84", "Atmos_06", "sphere with drag, WGS 84 and J2",
     5e-3, 1e-3, 1e-4, None, DRAG),
    ("atmos_07_sphere_wgs84_wind", "Atmos_07", "sphere with drag in a steady 20 ft/s west wind",
     5e-3, 1e-3, 1e-4, None, DRAG),
]
#: In --quick: all six (about a second each).
QUICK = {"Atmos_01", "Atmos_02", "Atmos_03", "Atmos_05", "Atmos_06", "Atmos_07"}


def reference_ecef_m(ref: pd.DataFrame) -> np.ndarray:
    """SIM 4's ECI position turned into the Earth-fixed frame (ECI = ECEF at t = 0, Earth rate about +Z)."""
    t = ref["time"].to_numpy()
    x, y, z = (ref[f"eiPosition_ft_{a}"].to_numpy() * FT for a in "XYZ")
    c, s = np.cos(OMEGA_EARTH * t), np.sin(OMEGA_EARTH * t)
    return np.column_stack([c * x + s * y, -s * x + c * y, z])


def flown_ecef_m(h: pd.DataFrame, pad_radius_m: float) -> np.ndarray:
    """The flight's Earth-fixed position: the pad at (R, 0, 0) (lat 0, lon 0, sea level), whose
    north-east-down axes are +Z, +Y and -X."""
    return np.column_stack([pad_radius_m - h["down_m"], h["east_m"], h["north_m"]])


def wrap_deg(d):
    return (np.asarray(d) + 180.0) % 360.0 - 180.0


def errors(h: pd.DataFrame, ref: pd.DataFrame, pad_radius_m: float) -> pd.DataFrame:
    """sdps minus SIM 4 at SIM 4's times (sdps's history interpolated; both at 0.1 s)."""
    t = ref["time"].to_numpy()
    at = lambda col: np.interp(t, h["time_s"], h[col])  # noqa: E731
    hist = pd.DataFrame({c: at(c) for c in ("north_m", "east_m", "down_m", "altitude_msl_m", "v_north_m_s",
                                             "v_east_m_s", "v_down_m_s", "p_deg_s", "q_deg_s", "r_deg_s")})
    ours = flown_ecef_m(hist, pad_radius_m)
    out = pd.DataFrame({"time_s": t})
    out["position_m"] = np.linalg.norm(ours - reference_ecef_m(ref), axis=1)
    out["altitude_m"] = hist["altitude_msl_m"] - ref["altitudeMsl_ft"].to_numpy() * FT
    dv = np.column_stack([hist[f"v_{a}_m_s"] - ref[f"feVelocity_ft_s_{b}"].to_numpy() * FT
                          for a, b in (("north", "X"), ("east", "Y"), ("down", "Z"))])
    out["velocity_m_s"] = np.linalg.norm(dv, axis=1)
    return out


def read_final(root: Path, nasa: str) -> pd.DataFrame:
    return pd.read_csv(root / "crates" / "sdps-core" / "tests" / "data" / "nasa-sim4" / f"{nasa}_sim_04_final.csv",
                       skipinitialspace=True)


def fly_and_compare(ctx: Context, r: CaseResult, example: str, nasa: str, pos_tol: float, vel_tol: float,
                    att_tol: float | None, rate_tol: float | None, why: str) -> None:
    path = ctx.root / "examples" / "nasa" / f"{example}.toml"
    flight = sdps.simulate(path)
    h = flight.history
    r.check("flight time", flight.summary["flight_time_s"], 30.0, source="the check case's end time", tolerance=1e-9,
            justification="the case stops at 30 s whatever the altitude", unit="s")
    pad_radius_m = 6371007.1809 if nasa == "Atmos_05" else 6378137.0
    ref = read_final(ctx.root, nasa)
    final = ref.iloc[[int(np.argmin(np.abs(ref["time"] - 30.0)))]].reset_index(drop=True)
    last = h.iloc[-1]
    ours = flown_ecef_m(h.iloc[[-1]], pad_radius_m)[0]
    theirs = reference_ecef_m(final)[0]
    for i, axis in enumerate("XYZ"):
        r.check(f"Earth-fixed position {axis} at 30 s", ours[i], theirs[i], source=SOURCE, tolerance=pos_tol,
                justification=why, unit="m")
    r.check("altitude at 30 s", last["altitude_msl_m"], final["altitudeMsl_ft"][0] * FT, source=SOURCE,
            tolerance=pos_tol, justification=why, unit="m")
    for a, b in (("north", "X"), ("east", "Y"), ("down", "Z")):
        r.check(f"v_{a} at 30 s", last[f"v_{a}_m_s"], final[f"feVelocity_ft_s_{b}"][0] * FT, source=SOURCE,
                tolerance=vel_tol, justification=why, unit="m/s")
    if att_tol is not None:
        for ours_col, theirs_col in (("yaw_deg", "Yaw"), ("pitch_deg", "Pitch"), ("roll_deg", "Roll")):
            want = final[f"eulerAngle_deg_{theirs_col}"][0]
            got = want + float(wrap_deg(last[ours_col] - want))
            r.check(f"{ours_col.split('_')[0]} angle at 30 s", got, want, source=SOURCE, tolerance=att_tol,
                    justification=why, unit="deg")
    if rate_tol is not None:
        for ours_col, theirs_col in (("p_deg_s", "Roll"), ("q_deg_s", "Pitch"), ("r_deg_s", "Yaw")):
            r.check(f"{ours_col.split('_')[0]} body rate at 30 s", last[ours_col],
                    final[f"bodyAngularRateWrtEi_deg_s_{theirs_col}"][0], source=SOURCE, tolerance=rate_tol,
                    justification=why, unit="deg/s")
    full_dir = (ctx.shared / "nasa-eom" / example) if ctx.shared else None
    if full_dir is None or not (full_dir / f"{nasa}_sim_04.csv").is_file():
        r.notes.append("The error over time needs SIM 4's whole solution (../shared/validation/nasa-eom): absent, so "
                       "only the state at 30 s is compared.")
        return
    sim4 = pd.read_csv(full_dir / f"{nasa}_sim_04.csv", skipinitialspace=True)
    err = errors(h, sim4, pad_radius_m)
    peers = {}
    for other in sorted(full_dir.glob(f"{nasa}_sim_0[1-9].csv")):
        if other.name.endswith("_sim_04.csv"):
            continue
        sim = pd.read_csv(other, skipinitialspace=True)
        if "eiPosition_ft_X" not in sim or "feVelocity_ft_s_X" not in sim:
            continue
        t = sim4["time"].to_numpy()
        pos = np.column_stack([np.interp(t, sim["time"], sim[f"eiPosition_ft_{a}"]) * FT for a in "XYZ"])
        ref_pos = np.column_stack([sim4[f"eiPosition_ft_{a}"] * FT for a in "XYZ"])
        peers[other.stem.split("_")[-1]] = pd.DataFrame({"time_s": t,
                                                         "position_m": np.linalg.norm(pos - ref_pos, axis=1)})
    r.data["max_error_over_30_s"] = {"position_m": float(err["position_m"].max()),
                                     "velocity_m_s": float(err["velocity_m_s"].max())}
    r.check("largest position error over the 30 s", float(err["position_m"].max()), 0.0,
            source=SOURCE + " (whole solution)",
            tolerance=math.sqrt(3) * pos_tol, justification=why + "; the vector of three components each within "
            "the band", unit="m")
    if ctx.plots:
        r.plots.append(plot_errors(ctx.plot_path(r.name, "state-error"), nasa, err, peers, pos_tol, vel_tol))


def plot_errors(path: Path, nasa: str, err: pd.DataFrame, peers: dict, pos_tol: float, vel_tol: float) -> Path:
    import matplotlib.pyplot as plt

    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 3.6), constrained_layout=True)
    floor = 1e-9
    a.semilogy(err["time_s"], np.maximum(err["position_m"], floor), label="sdps - SIM 4", color="k")
    for name, p in peers.items():
        a.semilogy(p["time_s"], np.maximum(p["position_m"], floor), lw=0.8, alpha=0.7, label=f"SIM {name[-1]} - SIM 4")
    a.axhline(pos_tol, color="r", ls="--", lw=0.8, label="tolerance (per axis)")
    a.set(xlabel="time (s)", ylabel="position error (m)", title=f"{nasa}: position")
    a.legend(fontsize=7)
    b.semilogy(err["time_s"], np.maximum(err["velocity_m_s"], floor), color="k", label="sdps - SIM 4")
    b.axhline(vel_tol, color="r", ls="--", lw=0.8, label="tolerance (per axis)")
    b.set(xlabel="time (s)", ylabel="Earth-relative velocity error (m/s)", title=f"{nasa}: velocity")
    b.legend(fontsize=7)
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path


def _register(example, nasa, title, pos, vel, att, rate, why):
    @case(f"nasa-{nasa.lower().replace('_', '')}", "nasa", f"{nasa}, {title}", quick=nasa in QUICK, cost_s=1.5)
    def run(ctx: Context, r: CaseResult) -> None:
        fly_and_compare(ctx, r, example, nasa, pos, vel, att, rate, why)


for _args in CASES:
    _register(*_args)
