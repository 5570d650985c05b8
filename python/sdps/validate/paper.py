"""The paper's validation vehicle: Table 1, the time-step study (Fig. 14), the parachute drag sweep
(Fig. 13) and the two Monte Carlo studies.

The vehicle is examples/validation-vehicle.toml (docs/examples/validation-vehicle.md); the studies
reuse scripts/timestep_study.py and scripts/paper_montecarlo_studies.py. Where the paper's numbers
cannot be reproduced because it leaves inputs unstated, the check says so ("documented") and
docs/validation/montecarlo-paper-studies.md explains the difference.
"""

from __future__ import annotations

import copy
import math
from pathlib import Path

import numpy as np

import sdps
from sdps.validate._scripts import load_script
from sdps.validate._toml import tomllib
from sdps.validate.registry import CaseResult, Context, case

PAPER = ("the paper (An Integrated Six Degree-of-Freedom Trajectory Simulator for Hybrid Sounding Rockets), "
         "Table 1")


def example(ctx: Context, name: str) -> dict:
    return tomllib.loads((ctx.root / "examples" / f"{name}.toml").read_text())


def fly(ctx: Context, case_dict: dict, record: bool = False) -> sdps.Flight:
    return sdps.simulate(sdps.load_case(case_dict, base_dir=ctx.root / "examples"), record=record)


@case("paper-table1", "paper", "Table 1: the validation vehicle's nominal flight", quick=True, cost_s=0.5)
def table1(ctx: Context, r: CaseResult) -> None:
    base = example(ctx, "validation-vehicle")
    s = fly(ctx, base).summary
    more_drag = copy.deepcopy(base)
    more_drag.setdefault("aerodynamics", {}).setdefault("scale", {})["cd"] = 1.05
    sensitivity = fly(ctx, more_drag).summary["apogee_agl_m"] / s["apogee_agl_m"] - 1
    r.data["summary"] = {k: s.get(k) for k in ("apogee_agl_m", "apogee_time_s", "max_mach", "flight_time_s",
                                                "impact_distance_m")}
    r.data["apogee_change_for_5_percent_more_drag"] = sensitivity
    r.check("apogee AGL", s["apogee_agl_m"], 14800.0, source=PAPER, tolerance=0.03, unit="m", relative=True,
            justification=f"the paper's aerodynamic database (RASAero + CFD) is not published and ours is derived "
            f"(scripts/derive_validation_vehicle_aero.py); 5 % more drag moves the apogee {100 * sensitivity:+.1f} %, "
            "so 3 % is a drag table within ~4 % of the paper's")
    r.check("maximum Mach number", s["max_mach"], 1.75, source=PAPER, tolerance=0.03, relative=True, documented=True,
            justification="as the apogee", note="Our drag table has less transonic drag than the paper's: reaching "
            "only Mach 1.75 at burnout (25 s, 7.5 km) takes ~8 % more (docs/examples/validation-vehicle.md).")
    r.check("flight time without recovery", s["flight_time_s"], 99.0, source=PAPER, tolerance=0.03, unit="s",
            relative=True, documented=True, justification="as the apogee",
            note="A ballistic fall from 15 km alone takes over 60 s: the paper's 99 s is read as another definition "
            "(docs/examples/validation-vehicle.md).")


@case("paper-timestep", "paper", "Fig. 14: apogee against the time step of each integrator", quick=True, cost_s=2.0)
def timestep(ctx: Context, r: CaseResult) -> None:
    study = load_script(ctx.root, "timestep_study")
    reference = study.fly("dopri45", rtol=1e-12)[0]
    r.data["reference_apogee_m"] = reference
    sweeps = {"euler": [0.005, 0.002, 0.001] if ctx.quick else [0.02, 0.01, 0.005, 0.002, 0.001, 0.0005],
              "rk4": [0.2, 0.1, 0.01] if ctx.quick else [0.5, 0.2, 0.1, 0.05, 0.02, 0.01],
              "dopri45": [1e-6, 1e-8] if ctx.quick else [1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10],
              "ros34pw2": [1e-6] if ctx.quick else [1e-4, 1e-5, 1e-6, 1e-7, 1e-8]}
    rows = []
    for integrator, values in sweeps.items():
        for v in values:
            kw = {"rtol": v} if integrator in ("dopri45", "ros34pw2") else {"step_s": v}
            apogee, _, steps, _, wall = study.fly(integrator, **kw)
            rows.append({"integrator": integrator, **kw, "apogee_agl_m": apogee, "steps": steps, "wall_s": wall,
                         "error_rel": (apogee - reference) / reference if math.isfinite(apogee) else None})
    r.data["runs"] = rows
    why = ("'step-independent' read as within 1e-5 of the converged apogee (15 cm in 15 km), which the paper's Fig. 14 "
           "cannot resolve further; the reference is Dormand-Prince at rtol 1e-12")
    pick = {(row["integrator"], row.get("step_s", row.get("rtol"))): row for row in rows}
    for key, label, source in ((("euler", 0.002), "Euler at 2 ms",
                                "the paper: Euler is step-independent below 0.002 s"),
                               (("rk4", 0.1), "RK4 at 0.1 s", "the paper: RK4 is step-independent below 0.01 s "
                                "(sdps already at 0.1 s: its stability limit is ~0.15 s, "
                                "docs/validation/timestep-study.md)"),
                               (("dopri45", 1e-8), "Dormand-Prince 5(4) at rtol 1e-8 (the former default)",
                                "sdps's accuracy target for an adaptive integrator (0.1 % of apogee)"),
                               (("ros34pw2", 1e-6), "Rosenbrock-W ROS34PW2 at rtol 1e-6 (the default)",
                                "the convergence study behind the default (docs/validation/timestep-study.md): "
                                "apogee within 0.01 % of the converged answer")):
        row = pick[key]
        r.check(f"apogee, {label}", row["apogee_agl_m"], reference, source=source, tolerance=1e-5, unit="m",
                relative=True, justification=why)
    if ctx.plots:
        r.plots.append(plot_timestep(ctx.plot_path(r.name, "apogee-error"), rows))


def plot_timestep(path: Path, rows: list[dict]) -> Path:
    import matplotlib.pyplot as plt

    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 3.6), constrained_layout=True)
    for integrator in ("euler", "rk4"):  # fixed steps (the adaptive ones are on the tolerance panel)
        pts = [(row["step_s"], abs(row["error_rel"])) for row in rows
               if row["integrator"] == integrator and row["error_rel"] is not None]
        if pts:
            x, y = zip(*pts)
            a.loglog(x, np.maximum(y, 1e-12), "o-", label=integrator)
    a.axhline(1e-5, color="r", ls="--", lw=0.8, label="1e-5")
    a.set(xlabel="time step (s)", ylabel="|apogee error| / apogee", title="fixed-step integrators (Fig. 14)")
    a.legend(fontsize=8)
    for integrator, colour in (("dopri45", "k"), ("ros34pw2", "C2")):
        pts = [(row["rtol"], abs(row["error_rel"])) for row in rows
               if row["integrator"] == integrator and row["error_rel"] is not None]
        if pts:
            x, y = zip(*pts)
            b.loglog(x, np.maximum(y, 1e-12), "o-", color=colour, label=integrator)
    b.axhline(1e-5, color="r", ls="--", lw=0.8)
    b.set(xlabel="rtol", ylabel="|apogee error| / apogee", title="adaptive: Dormand-Prince 5(4), ROS34PW2")
    b.legend(fontsize=8)
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path


@case("paper-parachute-cd", "paper", "Fig. 13: descent under parachutes of several drag coefficients", quick=True,
      cost_s=3.0)
def parachute(ctx: Context, r: CaseResult) -> None:
    base = example(ctx, "validation-vehicle-parachute")
    chute = base["recovery"]["parachutes"][0]
    area = math.pi * chute["diameter_m"] ** 2 / 4
    flights = {}
    for cd in ((0.4, 1.6) if ctx.quick else (0.4, 0.6, 0.8, 1.2, 1.6)):
        c = copy.deepcopy(base)
        c["recovery"]["parachutes"][0]["cd"] = cd
        flight = fly(ctx, c, record=True)
        flights[f"cd = {cd:g}"] = flight
        h = flight.history
        row = h[(h["phase"] == "under_canopy") & (h["altitude_agl_m"] < 300.0)].iloc[0]
        terminal = math.sqrt(2 * row["mass_kg"] * row["gravity_m_s2"] / (row["density_kg_m3"] * cd * area))
        r.check(f"descent speed at 300 m AGL, cd = {cd:g}", row["speed_m_s"], terminal,
                source="terminal speed sqrt(2 m g / (rho cd A)) with that row's mass, gravitation and density",
                tolerance=0.003, unit="m/s", relative=True,
                justification="the history's gravitation leaves out the centrifugal term (0.23 % at 34.6 deg S, "
                "0.12 % in speed) and the quasi-steady lag into denser air is v^2 / (2 g H) = 6e-4")
        r.data[f"cd_{cd:g}"] = {"flight_time_s": flight.summary["flight_time_s"],
                                "impact_distance_m": flight.summary["impact_distance_m"]}
    if ctx.plots:
        import matplotlib.pyplot as plt

        from sdps.dispersion_plots import descent_overlay

        fig = descent_overlay(flights, title="Effect of parachute drag coefficient on descent time (Fig. 13)",
                              legend_title="main parachute")
        path = ctx.plot_path(r.name, "descent")
        fig.savefig(path, dpi=90)
        plt.close(fig)
        r.plots.append(path)


@case("paper-montecarlo", "paper", "the two Monte Carlo studies: aerodynamic coefficients and wind direction",
      cost_s=25.0)
def montecarlo(ctx: Context, r: CaseResult) -> None:
    studies = load_script(ctx.root, "paper_montecarlo_studies")
    setattr(studies, "OUT", ctx.out / "paper-montecarlo")   # the script's case files go to the report folder
    paper = studies.PAPER
    samples = 500
    source = "the paper, Monte Carlo study"

    def run(path: Path):
        return sdps.monte_carlo(path, samples=samples, threads=0)

    # Study 1: 10 % sd on the aerodynamic coefficient families, 28.3 m/s wind from the north.
    as_paper = run(studies.vehicle(0.0, 1.0, studies.AERO))
    nominal = sdps.simulate(studies.vehicle(0.0, 1.0), record=False).summary["apogee_agl_m"]
    late = run(studies.vehicle(0.0, 1.0, studies.AERO, suppress_wind_s=5.0))
    late_nominal = sdps.simulate(studies.vehicle(0.0, 1.0, suppress_wind_s=5.0), record=False).summary["apogee_agl_m"]
    sd_pct = 100 * as_paper.summary["outcomes"]["apogee_agl_m"]["sd"] / nominal
    late_pct = 100 * late.summary["outcomes"]["apogee_agl_m"]["sd"] / late_nominal
    why = ("twice the sampling error of the two sd's, added: an sd from 500 flights is uncertain by 1/sqrt(2 x 500) "
           "= 3.2 % of itself, 0.26 point for ours and for the paper's (if it flew as many): 2 x 0.37 = 0.7 point")
    r.check("study 1: apogee sd / nominal apogee, wind felt from 5 s", late_pct, paper["apogee_sd_pct"],
            source=source + " 1 (apogee sd 1,151 m of 14,800 m)", tolerance=0.7, unit="%", justification=why,
            note="The paper states neither the wind's direction (from the south the same study gives 7.5 %) nor when "
            "the wind is first felt; this variant is the one whose nominal flight is the paper's.")
    r.check("study 1: apogee sd / nominal apogee, as the paper states it (1 s start-up)", sd_pct,
            paper["apogee_sd_pct"], source=source + " 1", tolerance=0.7, unit="%", justification=why, documented=True,
            note="In a 28.3 m/s wind faster than the 22.5 m/s rail exit, the vehicle weathercocks at launch and "
            "reaches only 2.2 km: the paper's 14.8 km flight needs the wind felt once the vehicle is fast "
            "(docs/validation/montecarlo-paper-studies.md).")
    # Study 2: the wind's direction uniformly random, the wind felt from 5 s.
    calm = sdps.simulate(studies.vehicle(None, 1.0), record=False).summary
    ring = run(studies.vehicle(0.0, 1.0, studies.DIRECTION, suppress_wind_s=5.0)).table
    ok = ring[ring["status"] == "ok"]
    dev = np.hypot(ok["impact_east_m"] - calm["impact_east_m"], ok["impact_north_m"] - calm["impact_north_m"])
    ours_error = float(dev.std(ddof=1)) / math.sqrt(len(dev))
    theirs_error = paper["sd_dev_m"] / math.sqrt(samples)
    band = 2 * math.hypot(ours_error, theirs_error) / paper["mean_dev_m"]
    r.check("study 2: mean distance of the impacts from the calm-air impact", float(dev.mean()), paper["mean_dev_m"],
            source=source + " 2", tolerance=band, unit="m", relative=True,
            justification=f"twice the sampling error of the two means, added: ours {ours_error:.0f} m "
            f"({len(dev)} flights), the paper's {theirs_error:.0f} m (its sd of 5,520 m, if it flew as many)",
            note="The paper does not say about which point the deviation is measured: about the nominal impact "
            "in the wind from the north it is 9.7 km (docs/validation/montecarlo-paper-studies.md).")
    r.check("study 2: sd of that distance", float(dev.std(ddof=1)), paper["sd_dev_m"], source=source + " 2",
            tolerance=0.1, unit="m", relative=True, documented=True,
            justification="an sd from 500 flights is uncertain by 3.2 % of itself: 10 % is three times that",
            note="Our impacts form a ring about the calm impact (the displacement depends on the direction only "
            "through the up-wind/down-wind asymmetry), with a small radial spread; the paper's larger sd suggests "
            "impacts that also fill the ring.")
    r.data.update(samples=samples, nominal_apogee_m=nominal, late_nominal_apogee_m=late_nominal,
                  study1_sd_pct=sd_pct, study1_late_sd_pct=late_pct, study2_mean_dev_m=float(dev.mean()),
                  study2_sd_dev_m=float(dev.std(ddof=1)))
