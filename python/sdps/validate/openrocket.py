"""OpenRocket 24.12's example designs (code-to-code): imported with sdps.openrocket and flown.

The designs and OpenRocket's stored results are GPL and stay in ../shared/validation/openrocket;
these cases skip with a message where it is absent. They reuse scripts/openrocket_flights.py (every
stored simulation of the 17 designs) and scripts/openrocket_aero_comparison.py (CD and CP at every
stored step), and fly the staged designs stage by stage.

OpenRocket flew its stored simulations with 10 % turbulence from an unsaved seed, worth about 1 % of
apogee, which no code reproduces: the bands below sit above that noise.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

import sdps
from sdps.validate._scripts import load_script
from sdps.validate.registry import CaseResult, Context, case

SOURCE = "OpenRocket 24.12 stored <flightdata>"


def flight_checks(r: CaseResult, script, rows) -> None:
    comparable = [row for row in rows if row.comparable]
    for row in comparable:
        label = f"{row.design} #{row.simulation} ({row.motor})"
        r.check(f"{label}: apogee", row.sdps["maxaltitude"], row.openrocket["maxaltitude"], source=SOURCE,
                tolerance=0.02, unit="m", relative=True,
                justification="the aerodynamics issue's bar: 2 %, above OpenRocket's unseeded 10 % turbulence (~1 %)")
        r.check(f"{label}: maximum speed", row.sdps["maxvelocity"], row.openrocket["maxvelocity"], source=SOURCE,
                tolerance=0.05, unit="m/s", relative=True,
                justification="5 %, as tests/test_openrocket_flights.py: the two estimators' transonic drag "
                "differs most")
    failed = [f"{row.design} #{row.simulation}: {row.error}" for row in rows if row.error]
    r.check("stored simulations that fail to import or fly", len(failed), 0, source="every stored simulation",
            tolerance=0, justification="every design imports and flies; what sdps cannot fly as OpenRocket does is "
            "named in a note, never an error", note="; ".join(failed))
    skipped = [f"{row.design} #{row.simulation}" for row in rows if not row.comparable and not row.error]
    r.notes.append(f"{len(comparable)} stored simulations compared. Not compared (sdps does not fly them as OpenRocket "
                   "does yet: clusters, pods, simulation extensions; staged designs are compared in openrocket-staged, "
                   f"docs/validation/openrocket-flights.md gives each reason): {', '.join(skipped) or 'none'}.")
    r.data["rows"] = [{"design": row.design, "simulation": row.simulation, "motor": row.motor,
                       "comparable": row.comparable, "error": row.error, "openrocket": row.openrocket, "sdps": row.sdps}
                      for row in rows]


@case("openrocket-simple-model-rocket", "openrocket", "a-simple-model-rocket.ork, its five stored simulations",
      quick=True, cost_s=1.0)
def simple(ctx: Context, r: CaseResult) -> None:
    script = load_script(ctx.root, "openrocket_flights")
    folder = ctx.need_shared("openrocket", "ork")
    n = len(script.stored(folder / "a-simple-model-rocket.ork"))
    flight_checks(r, script, [script.fly("a-simple-model-rocket", i) for i in range(1, n + 1)])


@case("openrocket-flights", "openrocket", "every stored simulation of the 17 example designs", cost_s=6.0)
def flights(ctx: Context, r: CaseResult) -> None:
    ctx.need_shared("openrocket", "ork")
    script = load_script(ctx.root, "openrocket_flights")
    flight_checks(r, script, script.all_rows())


@case("openrocket-aerodynamics", "openrocket", "CD and CP at every stored step of eight single-stage designs",
      quick=True, cost_s=2.0)
def aerodynamics(ctx: Context, r: CaseResult) -> None:
    ctx.need_shared("openrocket", "ork")
    comparison = load_script(ctx.root, "openrocket_aero_comparison")
    results = comparison.run_all()
    for res in results:
        s = res["summary"]
        d = res["design"]
        source = f"OpenRocket 24.12 stored steps ({res['info']['steps']}, Mach > 0.1, alpha < 5 deg)"
        r.check(f"{d}: mean CD", 1 + s["cd_mean_pct"] / 100, 1.0, source=source, tolerance=0.05, relative=True,
                justification="the aerodynamics issue's bar (5 %): both codes use the Barrowman/Niskanen build-up, "
                "docs/validation/aerodynamics-openrocket.md explains the rest", unit="sdps / OpenRocket")
        r.check(f"{d}: mean CP", s["cp_mean_cal"], 0.0, source=source, tolerance=0.1, unit="cal (sdps - OpenRocket)",
                justification="the aerodynamics issue's bar: 0.1 calibre")
        r.check(f"{d}: mean static margin with OpenRocket's CG", s["margin_mean_cal"], 0.0, source=source,
                tolerance=0.1, unit="cal (sdps - OpenRocket)",
                justification="the aerodynamics issue's bar: 0.1 calibre")
    r.data["bins"] = {res["design"]: res["bins"].to_dict(orient="list") for res in results}
    if ctx.plots:
        r.plots.append(plot_aero(ctx.plot_path(r.name, "cd-cp"), results))


def plot_aero(path: Path, results: list[dict]) -> Path:
    import matplotlib.pyplot as plt

    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.2), constrained_layout=True)
    for k, res in enumerate(results):
        bins = res["bins"]
        color = f"C{k % 10}"
        a.plot(bins["mach"], bins["cd_or"], "o", color=color, ms=4)
        a.plot(bins["mach"], bins["cd_ours"], "-", color=color, label=res["design"])
        ref = res["info"]["reference_length_m"]
        b.plot(bins["mach"], (bins["cp_ours"] - bins["cp_or"]) / ref, "-o", color=color, ms=3, label=res["design"])
    a.set(xlabel="Mach", ylabel="CD (power off)", title="CD: OpenRocket (dots) and sdps (lines)")
    a.legend(fontsize=6)
    b.axhspan(-0.1, 0.1, color="0.9", label="+-0.1 cal")
    b.set(xlabel="Mach", ylabel="CP, sdps - OpenRocket (calibres)", title="centre of pressure")
    b.legend(fontsize=6)
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path


def stored_apogees(design_path: Path, simulation: int) -> list[tuple[str, float, float]]:
    """(branch, apogee m, last separation time s or 0) of each branch OpenRocket stored."""
    from sdps.openrocket.document import read_document

    sim = list(read_document(design_path).iter("simulation"))[simulation - 1]
    out = []
    data = sim.find("flightdata")
    for br in data.findall("databranch") if data is not None else []:
        rows = [[float(x) for x in (p.text or "").split(",")] for p in br.iter("datapoint")]
        df = pd.DataFrame(rows, columns=br.get("types", "").split(","))
        sep = [float(e.get("time", "0")) for e in br.iter("event") if e.get("type") == "stageseparation"]
        out.append((br.get("name", ""), float(df["Altitude"].max()), max(sep) if sep else 0.0))
    return out


@case("openrocket-staged", "openrocket", "staged designs: each stage's apogee against OpenRocket's branches",
      quick=True, cost_s=1.0)
def staged(ctx: Context, r: CaseResult) -> None:
    from sdps.openrocket import import_ork

    folder = ctx.need_shared("openrocket", "ork")
    bar = "the staging issue's bar, 3 %, above OpenRocket's unseeded turbulence (~1 % of apogee)"
    for design, sims in (("two-stage-high-power-rocket", (1, 2)), ("three-stage-low-power-rocket", (1, 2, 3))):
        for sim in sims:
            imported = import_ork(folder / f"{design}.ork", simulation=sim)
            flight = sdps.simulate(imported.case, record=False)
            stored = stored_apogees(folder / f"{design}.ork", sim)
            tol = 0.03 if design.startswith("two") else 0.04
            why = bar if tol == 0.03 else ("4 %: the three-stage sustainer and middle stage "
                                           "(tests/test_openrocket_staged.py)")
            r.check(f"{design} #{sim}: sustainer apogee", flight.summary["apogee_agl_m"], stored[0][1],
                    source="OpenRocket 24.12 stored branch", tolerance=tol, unit="m", relative=True, justification=why)
            separated = {e["name"].removeprefix("separation_"): e["time_s"] for e in flight.events
                         if e["name"].startswith("separation_")}
            ours = sorted((separated.get(b.case_name, np.nan), b.summary["apogee_agl_m"]) for b in flight.bodies)
            theirs = sorted((t, a) for _, a, t in stored[1:])
            for k, ((_, a_ours), (_, a_theirs)) in enumerate(zip(ours, theirs)):
                first = k == 0 and len(theirs) > 1
                r.check(f"{design} #{sim}: dropped stage {k + 1} apogee", a_ours, a_theirs,
                        source="OpenRocket 24.12 stored branch", tolerance=tol, unit="m", relative=True,
                        justification=why, documented=first,
                        note="The three-stage design's bottom stage flies 13-15 % low in all three simulations: "
                        "an open "
                        "difference (docs/validation/openrocket-import.md)." if first else "")
