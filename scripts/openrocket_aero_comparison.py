"""Compares the sdps aerodynamics estimator with OpenRocket's stored results.

For each OpenRocket example design that has stored time series in
../shared/validation/openrocket/timeseries/, this script

1. imports the design (`sdps.openrocket.import_ork`: the .ork is read at run
   time from ../shared/validation, never copied into this project: the designs
   are GPL) into the components that `sdps run DESIGN.ork` flies,
2. estimates their aerodynamics (`sdps.aero.estimate`) with the Reynolds number
   at the median altitude of the stored steps, interpolated to the Mach number
   of each stored step, and
3. compares OpenRocket's total drag coefficient, CP location and stability
   margin (with OpenRocket's CG) with ours, in Mach bins.

Run: .venv/bin/python scripts/openrocket_aero_comparison.py [--write docs/validation/aerodynamics-openrocket.md]
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import numpy as np
import pandas as pd

ROOT = Path(__file__).resolve().parent.parent
SHARED = ROOT.parent / "shared" / "validation" / "openrocket"

# OpenRocket's surface finishes (core ...rocketcomponent.ExternalComponent.Finish), roughness in m.
# Designs with stored time series: (design file, timeseries prefix, simulations to pool).
# A prefix of None: the series OpenRocket stored inside the design (its first <databranch>).
DESIGNS = [
    ("a-simple-model-rocket", "A_simple_model_rocket", "Sustainer", [1, 2, 3, 4, 5]),
    ("dual-parachute-deployment", "Dual_parachute_deployment", "Sustainer", [1, 2, 3, 4, 5, 6]),
    ("simulation-extensions", "Simulation_extensions", "Primary_stage", [1]),
    ("3d-printable-nose-cone-and-fins", None, None, [1, 2, 3, 4, 5]),
    ("base-drag-hack-short-wide", None, None, [1, 2, 3]),
    ("chute-release", None, None, [1, 2]),
    ("tube-fin-rocket", None, None, [1]),
    ("simulation-scripting", None, None, [1]),
]


def stored_series(design: str, simulation: int) -> pd.DataFrame:
    """The time series OpenRocket stored inside the design for one simulation (its first branch)."""
    from sdps.openrocket.document import read_document

    sim = list(read_document(SHARED / "ork" / f"{design}.ork").iter("simulation"))[simulation - 1]
    branch = sim.find("flightdata").find("databranch")
    rows = [[float(x) for x in p.text.split(",")] for p in branch.iter("datapoint")]
    return pd.DataFrame(rows, columns=branch.get("types").split(","))


def openrocket_rows(prefix: str | None, branch: str | None, sims: list[int], design: str = "") -> pd.DataFrame:
    """OpenRocket's stored steps in free flight at small incidence (alpha < 5 deg, Mach > 0.1)."""
    frames = []
    for n in sims:
        if prefix is None:
            df = stored_series(design, n)
        else:
            df = pd.read_csv(SHARED / "timeseries" / f"{prefix}__sim{n}__{branch}.csv")
        frames.append(df.assign(sim=n))
    df = pd.concat(frames, ignore_index=True)
    keep = (df["Mach number"] > 0.1) & (df["Angle of attack"] < math.radians(5.0)) & df["CP location"].notna() \
        & df["Drag coefficient"].notna() & (df["Vertical velocity"] > 0)
    return df[keep].reset_index(drop=True)


def compare(design: str, prefix: str, branch: str, sims: list[int]) -> tuple[pd.DataFrame, object, dict]:
    """OpenRocket's stored steps beside sdps's estimate of the imported design (its components, as
    `sdps run DESIGN.ork` flies them), at each step's Mach number, with OpenRocket's CG."""
    import sdps
    from sdps.openrocket import import_ork

    imported = import_ork(SHARED / "ork" / f"{design}.ork", simulation=sims[0])
    rows = openrocket_rows(prefix, branch, sims, design)
    altitude = float(rows["Altitude"].median())
    case = dict(imported.case, aerodynamics={"estimate_altitude_m": altitude})
    est = sdps.aero.estimate(case)
    ref_len = float(imported.case["vehicle"]["reference_diameter_m"])
    p = est.points
    mach = rows["Mach number"].to_numpy()
    # CP at each step's Mach number and angle of attack (OpenRocket evaluates it there: its body-lift
    # term moves the CP with the incidence), bilinear in the estimated table.
    import io

    table = pd.read_csv(io.StringIO(est.table_csv), comment="#")
    cp_grid = table.drop_duplicates(["mach", "alpha_deg"]).pivot(index="mach", columns="alpha_deg",
                                                                   values="cp_station_m")
    alpha = np.degrees(rows["Angle of attack"].to_numpy())
    by_alpha = np.array([np.interp(mach, cp_grid.index, cp_grid[a]) for a in cp_grid.columns])
    cp = np.array([np.interp(alpha[k], cp_grid.columns, by_alpha[:, k]) for k in range(len(mach))])
    rows = rows.assign(cd_ours=np.interp(mach, p["mach"], p["cd_power_off"]), cp_ours=cp)
    rows["margin_ours"] = (rows["cp_ours"] - rows["CG location"]) / ref_len
    info = {"reference_length_m": ref_len, "altitude_m": altitude, "steps": len(rows)}
    return rows, imported, info


def binned(rows: pd.DataFrame) -> pd.DataFrame:
    edges = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0, 1.1, 1.2]
    rows = rows.assign(bin=pd.cut(rows["Mach number"], edges))
    g = rows.groupby("bin", observed=True)
    out = pd.DataFrame({
        "mach": g["Mach number"].mean(),
        "steps": g.size(),
        "cd_or": g["Drag coefficient"].mean(),
        "cd_ours": g["cd_ours"].mean(),
        "cp_or": g["CP location"].mean(),
        "cp_ours": g["cp_ours"].mean(),
        "margin_or": g["Stability margin calibers"].mean(),
        "margin_ours": g["margin_ours"].mean(),
    })
    out["cd_dev_pct"] = 100 * (out["cd_ours"] / out["cd_or"] - 1)
    return out.reset_index(drop=True)


def summary(rows: pd.DataFrame, ref_len: float) -> dict:
    dcd = rows["cd_ours"] / rows["Drag coefficient"] - 1
    dcp = (rows["cp_ours"] - rows["CP location"]) / ref_len
    return {"cd_mean_pct": 100 * float(dcd.mean()), "cd_max_abs_pct": 100 * float(dcd.abs().max()),
            "cp_mean_cal": float(dcp.mean()), "cp_max_abs_cal": float(dcp.abs().max()),
            "margin_mean_cal": float((rows["margin_ours"] - rows["Stability margin calibers"]).mean())}


def run_all() -> list[dict]:
    results = []
    for design, prefix, branch, sims in DESIGNS:
        rows, ork, info = compare(design, prefix, branch, sims)
        results.append({"design": design, "sims": sims, "rows": rows, "bins": binned(rows), "ork": ork, "info": info,
                        "summary": summary(rows, info["reference_length_m"])})
    return results


def markdown(results: list[dict]) -> str:
    lines = []
    lines.append("| design | steps | CD: mean deviation | CD: max abs | CP: mean deviation (cal) | CP: max abs (cal) "
                 "| margin: mean deviation (cal) |")
    lines.append("|---|---|---|---|---|---|---|")
    for r in results:
        s = r["summary"]
        lines.append(f"| `{r['design']}.ork` | {r['info']['steps']} | {s['cd_mean_pct']:+.1f} % | "
                     f"{s['cd_max_abs_pct']:.1f} % | {s['cp_mean_cal']:+.2f} | {s['cp_max_abs_cal']:.2f} | "
                     f"{s['margin_mean_cal']:+.2f} |")
    for r in results:
        info = r["info"]
        lines.append("")
        lines.append(f"### `{r['design']}.ork` (simulations {', '.join(map(str, r['sims']))})")
        lines.append("")
        comps = r["ork"].case["vehicle"]["components"]
        shapes = pd.Series([c["shape"] for c in comps]).value_counts()
        lines.append(f"Imported: {len(comps)} components ({', '.join(f'{n} {k}' for k, n in shapes.items())}). "
                     f"Reference length {info['reference_length_m']:.6g} m; Reynolds number at "
                     f"{info['altitude_m']:.0f} m." + (f" Notes: {'; '.join(r['ork'].notes)}." if r["ork"].notes else ""))
        lines.append("")
        lines.append("| Mach | steps | CD OpenRocket | CD sdps | deviation | CP OpenRocket (m) | CP sdps (m) "
                     "| margin OpenRocket (cal) | margin sdps (cal) |")
        lines.append("|---|---|---|---|---|---|---|---|---|")
        for _, b in r["bins"].iterrows():
            lines.append(f"| {b['mach']:.2f} | {int(b['steps'])} | {b['cd_or']:.3f} | {b['cd_ours']:.3f} | "
                         f"{b['cd_dev_pct']:+.1f} % | {b['cp_or']:.3f} | {b['cp_ours']:.3f} | {b['margin_or']:.2f} | "
                         f"{b['margin_ours']:.2f} |")
    return "\n".join(lines) + "\n"


BEGIN, END = "<!-- BEGIN GENERATED -->", "<!-- END GENERATED -->"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--write", help="replace the generated part of this markdown file")
    args = ap.parse_args(argv)
    if not SHARED.exists():
        print(f"{SHARED} is absent: nothing to compare", file=sys.stderr)
        return 2
    text = markdown(run_all())
    if args.write:
        doc = Path(args.write)
        old = doc.read_text()
        head, rest = old.split(BEGIN, 1)
        _, tail = rest.split(END, 1)
        doc.write_text(head + BEGIN + "\n" + text + END + tail)
        print(f"wrote {doc}")
    else:
        print(text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
