"""Physical invariants and integrator orders (verification against closed forms).

- Energy: a drag-free body in J2 gravitation keeps its inertial energy (the J2 potential is
  symmetric about the Earth's axis, so it does not change as the Earth turns).
- Rotation: a torque-free rigid body keeps its rotational kinetic energy and the magnitude of
  its angular momentum (Euler's equations); NASA's Atmos_02 brick gives both values.
- Kepler: an orbit in central gravity reaches the apoapsis radius of the vis-viva equation and
  is back where it started after the period 2 pi sqrt(a^3 / mu).
- Orders: fixed-step RK4 and explicit Euler converge at orders 4 and 1 on the tumbling brick.
"""

from __future__ import annotations

import copy
import math
from pathlib import Path

import numpy as np
import pandas as pd

import sdps
from sdps.validate._toml import tomllib
from sdps.validate.registry import CaseResult, Context, case

MU = 3.986004418e14            # m^3/s^2, WGS 84 GM (NIMA TR8350.2), the check cases' value
A_WGS84 = 6378137.0
J2 = 1.08262982e-3             # the NASA check cases' J2 (docs/validation/nasa-check-cases.md)
OMEGA_EARTH = 7.292115e-5
R_SPHERE = 6371007.1809        # Atmos_05's sphere


def nasa_case(ctx: Context, name: str) -> dict:
    return tomllib.loads((ctx.root / "examples" / "nasa" / f"{name}.toml").read_text())


def fly(case_dict: dict, base: Path) -> sdps.Flight:
    return sdps.simulate(sdps.load_case(case_dict, base_dir=base))


def ned_to_ecef(lat_deg, lon_deg, v_ned: np.ndarray) -> np.ndarray:
    """Rotates north-east-down vectors at (lat, lon) into Earth-fixed axes (rows)."""
    lat, lon = np.radians(lat_deg), np.radians(lon_deg)
    sl, cl, so, co = np.sin(lat), np.cos(lat), np.sin(lon), np.cos(lon)
    n = np.column_stack([-sl * co, -sl * so, cl])
    e = np.column_stack([-so, co, np.zeros_like(so)])
    d = np.column_stack([-cl * co, -cl * so, -sl])
    return n * v_ned[:, [0]] + e * v_ned[:, [1]] + d * v_ned[:, [2]]


def inertial_state(h: pd.DataFrame, pad_radius_m: float, rotating: bool) -> tuple[np.ndarray, np.ndarray]:
    """Earth-fixed position and inertial velocity (in Earth-fixed axes) of a flight from the pad at
    lat 0, lon 0, sea level (its north-east-down axes are +Z, +Y, -X)."""
    r = np.column_stack([pad_radius_m - h["down_m"], h["east_m"], h["north_m"]])
    v = ned_to_ecef(h["latitude_deg"].to_numpy(), h["longitude_deg"].to_numpy(),
                    h[["v_north_m_s", "v_east_m_s", "v_down_m_s"]].to_numpy())
    if rotating:
        v = v + np.cross(np.array([0.0, 0.0, OMEGA_EARTH]), r)
    return r, v


@case("invariant-energy-j2", "invariants", "inertial energy of a drag-free body in J2 gravitation (Atmos_01)",
      quick=True, cost_s=1.0)
def energy(ctx: Context, r: CaseResult) -> None:
    flight = fly(nasa_case(ctx, "atmos_01_dragless_sphere"), ctx.root / "examples" / "nasa")
    pos, vel = inertial_state(flight.history, A_WGS84, rotating=True)
    rad = np.linalg.norm(pos, axis=1)
    sin_phi = pos[:, 2] / rad
    # The J2 potential (e.g. Vallado, Fundamentals of Astrodynamics, eq. 8-20, to J2).
    potential = -MU / rad * (1 - J2 * (A_WGS84 / rad) ** 2 * 0.5 * (3 * sin_phi ** 2 - 1))
    e = 0.5 * np.sum(vel ** 2, axis=1) + potential
    drift = float(np.max(np.abs(e - e[0])))
    r.data["energy_j_per_kg"] = {"initial": float(e[0]), "max_drift": drift}
    r.check("largest change of the inertial specific energy over 30 s", drift, 0.0,
            source="conservation of energy (a static, axisymmetric potential)", tolerance=9.8e-3,
            justification="1 mm of height (g x 1 mm), the position band of the NASA comparisons", unit="J/kg")
    kinetic = 0.5 * np.sum(vel[-1] ** 2)
    r.notes.append(f"Kinetic energy at 30 s {kinetic:,.1f} J/kg of a total {e[0]:,.1f} J/kg.")


@case("invariant-rotation", "invariants", "torque-free rotation keeps its energy and angular momentum (Atmos_02)",
      quick=True, cost_s=1.0)
def rotation(ctx: Context, r: CaseResult) -> None:
    c = nasa_case(ctx, "atmos_02_tumbling_brick")
    inertia = np.array(c["vehicle"]["mass"]["inertia_kg_m2"])
    h = fly(c, ctx.root / "examples" / "nasa").history
    w = np.radians(h[["p_deg_s", "q_deg_s", "r_deg_s"]].to_numpy())   # body rates relative to inertial space
    t_rot = 0.5 * np.sum(inertia * w ** 2, axis=1)
    h_mag = np.linalg.norm(inertia * w, axis=1)
    why = ("NASA TM-2015-218675 Atmos_02, as re-derived in docs/validation/nasa-check-cases.md "
           "(SIM 1 and 4 hold them to 1e-9)")
    r.check("rotational kinetic energy at t = 0", t_rot[0], 1.889301e-3, source=why, tolerance=1e-6,
            justification="the 7 digits printed", unit="J", relative=True)
    r.check("angular momentum at t = 0", h_mag[0], 5.910019e-3, source=why, tolerance=1e-6,
            justification="the 7 digits printed", unit="kg m^2/s", relative=True)
    r.check("largest relative change of the rotational kinetic energy",
            float(np.max(np.abs(t_rot / t_rot[0] - 1))), 0.0,
            source="Euler's equations: torque-free motion conserves it", tolerance=1e-8,
            justification="the case's rtol 1e-10 accumulated over its ~300 steps, with a margin of 30")
    r.check("largest relative change of |angular momentum|", float(np.max(np.abs(h_mag / h_mag[0] - 1))), 0.0,
            source="Euler's equations: torque-free motion conserves it", tolerance=1e-8,
            justification="the case's rtol 1e-10 accumulated over its ~300 steps, with a margin of 30")


@case("invariant-kepler", "invariants", "an elliptical orbit in central gravity (Kepler, vis-viva)", quick=True,
      cost_s=0.5)
def kepler(ctx: Context, r: CaseResult) -> None:
    altitude = 500e3
    r0 = R_SPHERE + altitude
    v0 = 1.05 * math.sqrt(MU / r0)                 # 5 % above circular: apoapsis 2,069 km up
    a = 1.0 / (2.0 / r0 - v0 ** 2 / MU)            # vis-viva
    period = 2 * math.pi * math.sqrt(a ** 3 / MU)
    c = {"name": "Kepler orbit", "launch": {"latitude_deg": 0.0, "longitude_deg": 0.0, "elevation_m": 0.0},
         "initial": {"altitude_m": altitude, "velocity_ned_m_s": [0.0, v0, 0.0], "euler_deg": [0.0, 0.0, 0.0],
                     "body_rates_deg_s": [0.0, 0.0, 0.0]},
         "environment": {"gravity": "spherical", "earth": "sphere", "sphere_radius_m": R_SPHERE,
                         "earth_rotation": False},
         "vehicle": {"reference_area_m2": 0.01, "mass": {"mass_kg": 10.0, "inertia_kg_m2": [1.0, 1.0, 1.0]}},
         "aerodynamics": {"cd": 0.0},
         "simulation": {"integrator": "dopri45", "rtol": 1e-10, "atol": 1e-9, "max_time_s": period,
                        "output_step_s": period / 2000, "stop": "max_time"}}
    h = fly(c, ctx.out).history
    pos, vel = inertial_state(h, R_SPHERE, rotating=False)
    rad = np.linalg.norm(pos, axis=1)
    why = "Kepler's laws with the vis-viva equation, a = 1 / (2/r0 - v0^2/mu)"
    r.check("apoapsis radius", float(rad.max()), 2 * a - r0, source=why, tolerance=1.0,
            justification="the highest of 2,000 output points lies within (pi/2000)^2 a e / 2 = 0.6 m of the true "
            "apoapsis; the integration adds far less", unit="m")
    r.check("distance from the start after one period", float(np.linalg.norm(pos[-1] - pos[0])), 0.0, source=why,
            tolerance=1.0, justification="1 m in 46,000 km of orbit (2e-8): rtol 1e-10 accumulated over the ~1,000 "
            "steps of the orbit, with a margin", unit="m")
    ang = np.linalg.norm(np.cross(pos, vel), axis=1)
    r.check("largest relative change of the specific angular momentum", float(np.max(np.abs(ang / ang[0] - 1))), 0.0,
            source="Kepler's second law (a central force)", tolerance=1e-8,
            justification="rtol 1e-10 accumulated over the orbit's steps")
    r.data["orbit"] = {"semi_major_axis_m": a, "period_s": period, "v0_m_s": v0}


@case("integrator-orders", "invariants", "fixed-step RK4 and Euler converge at orders 4 and 1 (tumbling brick)",
      quick=True, cost_s=1.0)
def orders(ctx: Context, r: CaseResult) -> None:
    base = nasa_case(ctx, "atmos_02_tumbling_brick")
    folder = ctx.root / "examples" / "nasa"

    def rates(integrator: str, step_s: float | None = None, rtol: float | None = None) -> np.ndarray:
        c = copy.deepcopy(base)
        sim = {k: v for k, v in c["simulation"].items() if k not in ("rtol", "atol", "max_step_s")}
        sim["integrator"] = integrator
        if step_s is not None:
            sim["step_s"] = step_s
        if rtol is not None:
            sim.update(rtol=rtol, atol=rtol * 0.1)
        c["simulation"] = sim
        last = fly(c, folder).history.iloc[-1]
        return np.array([last["p_deg_s"], last["q_deg_s"], last["r_deg_s"]])

    reference = rates("dopri45", rtol=1e-13)
    table = []
    for integrator, steps, order in (("rk4", (0.2, 0.1, 0.05), 4.0), ("euler", (0.004, 0.002, 0.001), 1.0)):
        errs = [float(np.linalg.norm(rates(integrator, step_s=h) - reference)) for h in steps]
        table += [{"integrator": integrator, "step_s": h, "rate_error_deg_s": e} for h, e in zip(steps, errs)]
        for k in range(len(steps) - 1):
            observed = math.log2(errs[k] / errs[k + 1])
            r.check(f"{integrator} observed order, step {steps[k]} -> {steps[k + 1]} s", observed, order,
                    source=f"the method's order ({'classic Runge-Kutta' if order == 4 else 'explicit Euler'})",
                    tolerance=0.1, justification="the next term of the error expansion at these steps: the orders "
                    "measured on a smooth problem approach the nominal one as h^1")
    r.data["convergence"] = table
    r.notes.append("Body-rate error at 30 s against Dormand-Prince 5(4) at rtol 1e-13, for Euler's equations of the "
                   "asymmetric brick with initial rates (10, 20, 30) deg/s.")
