"""``sdps aero CASE.toml [-o OUTDIR]``: estimate the aerodynamic table from the
case's components (or its ``[aerodynamics.geometry]``), write it (sdps CSV), plot
CD, CN_alpha and CP against Mach, CN, CA and CP against the angle of attack, and
the static margin through the flight."""

from __future__ import annotations

import argparse
from pathlib import Path

import sdps
from sdps import aero
from sdps.commands.run import warn_outside_table


def register(sub) -> None:
    p = sub.add_parser("aero", help="estimate the aerodynamic table from the case's components "
                                    "(or [aerodynamics.geometry]) and plot it")
    p.add_argument("case", help="the case file (TOML) or an OpenRocket design (.ork)")
    p.add_argument("-o", "--output", default=None, help="output folder (default: out/<case file name>)")
    p.add_argument("--no-flight", action="store_true", help="skip the flight (and the static-margin plot)")
    p.set_defaults(func=main)


def main(args: argparse.Namespace) -> int:
    case = sdps.load_case(args.case)
    est = aero.estimate(case)
    outdir = Path(args.output) if args.output else Path("out") / Path(args.case).stem
    outdir.mkdir(parents=True, exist_ok=True)
    table = est.write_table(outdir / "aero_table.csv")
    shares_csv = outdir / "aero_components.csv"
    est.components.to_csv(shares_csv, index=False, float_format="%.8g")
    flight = None if args.no_flight else sdps.simulate(case)
    paths = [table, shares_csv] + aero.plot(est, outdir, flight)
    p = est.points
    print(f"{'Mach':>6} {'CD off':>7} {'CD on':>7} {'CNa/rad':>8} {'CP m':>7}")
    for m in (0.1, 0.5, 0.8, 1.0, 1.2, 2.0, 3.0):
        row = p.iloc[(p["mach"] - m).abs().argmin()]
        print(f"{row['mach']:6.2f} {row['cd_power_off']:7.3f} {row['cd_power_on']:7.3f} "
              f"{row['cn_alpha_per_rad']:8.2f} {row['cp_station_m']:7.3f}")
    for m in (0.3, 1.5):
        if p["mach"].min() <= m <= p["mach"].max():
            shares = est.shares(m)
            node = est.components["mach"].iloc[(est.components["mach"] - m).abs().argmin()]
            print(f"\neach component at Mach {node:g}:")
            print(f"{'component':<28} {'CD':>7} {'% CD':>6} {'CNa/rad':>8} {'% CNa':>6}")
            for r in shares.itertuples():
                print(f"{r.name[:28]:<28} {r.cd_power_off:7.4f} {r.cd_percent:6.1f} {r.cn_alpha_per_rad:8.3f} "
                      f"{r.cn_alpha_percent:6.1f}")
    if flight is not None:
        h = flight.history
        boost = h[h["phase"].isin(["powered", "coast"])]["static_margin_cal"].dropna()
        if len(boost):
            print(f"static margin from rail exit to apogee: {boost.min():.2f} .. {boost.max():.2f} cal")
        warn_outside_table(flight.summary)
    print(f"\nto fly {table} in a case: [aerodynamics] table = \"{table.name}\", "
          f"damping_reference_m = {est.damping_reference_m:.6g} (its rate derivatives are about the dry CG)")
    print("wrote " + ", ".join(str(x) for x in paths))
    return 0
