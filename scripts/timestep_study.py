"""Time-step study of the validation vehicle (the paper's Fig. 14).

Flies examples/validation-vehicle.toml with explicit Euler and classic RK4 at
fixed steps, and with the adaptive Dormand-Prince 5(4) and the Rosenbrock-W
method ROS34PW2 (the default) at several tolerances,
and reports the apogee error against a converged reference (RK4 at 0.25 ms,
checked against Dormand-Prince at rtol 1e-12). Writes
docs/validation/timestep-study.csv and prints a table.

Run: .venv/bin/python scripts/timestep_study.py
"""

from __future__ import annotations

import csv
import time
import tomllib
from pathlib import Path

import sdps

ROOT = Path(__file__).resolve().parent.parent
CASE = ROOT / "examples" / "validation-vehicle.toml"


def fly(integrator: str, step_s: float | None = None, rtol: float | None = None):
    case = tomllib.loads(CASE.read_text())
    sim = case.setdefault("simulation", {})
    sim["integrator"] = integrator
    if step_s is not None:
        sim["step_s"] = step_s
    if rtol is not None:
        sim["rtol"] = rtol
        sim["atol"] = rtol * 100.0
    start = time.perf_counter()
    flight = sdps.simulate(sdps.load_case(case, base_dir=CASE.parent), record=False)
    elapsed = time.perf_counter() - start
    s = flight.summary
    if flight.failed:  # a step beyond the stability limit of the pitch oscillation
        return float("nan"), float("nan"), s["steps"], s["evaluations"], elapsed
    return s["apogee_agl_m"], s["impact_distance_m"], s["steps"], s["evaluations"], elapsed


def main() -> None:
    reference, ref_range, *_ = fly("rk4", step_s=0.00025)
    check, *_ = fly("dopri45", rtol=1e-12)
    print(f"reference apogee {reference:.4f} m (RK4 0.25 ms); DOPRI rtol 1e-12: {check:.4f} m "
          f"(differ by {abs(check - reference):.2e} m)")
    rows = []
    for dt in [0.2, 0.1, 0.05, 0.02, 0.01, 0.005, 0.002, 0.001, 0.0005, 0.0002]:
        rows.append(("euler", dt, None, *fly("euler", step_s=dt)))
    for dt in [0.5, 0.2, 0.1, 0.05, 0.02, 0.01, 0.005, 0.002, 0.001]:
        rows.append(("rk4", dt, None, *fly("rk4", step_s=dt)))
    for rtol in [1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10]:
        rows.append(("dopri45", None, rtol, *fly("dopri45", rtol=rtol)))
    for rtol in [1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9]:
        rows.append(("ros34pw2", None, rtol, *fly("ros34pw2", rtol=rtol)))
    out = ROOT / "docs" / "validation" / "timestep-study.csv"
    with out.open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["integrator", "step_s", "rtol", "apogee_agl_m", "apogee_error_m", "apogee_error_rel",
                    "impact_distance_m", "steps", "evaluations", "wall_time_s"])
        for name, dt, rtol, apogee, rng, steps, evals, wall in rows:
            w.writerow([name, dt if dt else "", rtol if rtol else "", f"{apogee:.4f}", f"{apogee - reference:.4f}",
                        f"{(apogee - reference) / reference:.3e}", f"{rng:.2f}", steps, evals, f"{wall:.4f}"])
    print(f"{'integrator':>10} {'step_s':>8} {'rtol':>7} {'apogee_m':>12} {'error_m':>10} {'rel':>10} {'steps':>7} {'ms':>8}")
    for name, dt, rtol, apogee, rng, steps, evals, wall in rows:
        print(f"{name:>10} {dt or '':>8} {rtol or '':>7} {apogee:12.3f} {apogee - reference:10.3f} "
              f"{(apogee - reference) / reference:10.2e} {steps:7d} {wall * 1e3:8.2f}")
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
