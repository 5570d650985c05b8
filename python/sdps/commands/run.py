"""``sdps run CASE.toml [-o OUTDIR]``: fly a case, print the summary, write the results."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import sdps
from sdps.commands import plot
from sdps.report import summary_table


def register(sub) -> None:
    p = sub.add_parser("run", help="simulate a case file and write trajectory.csv/.parquet and summary.json")
    p.add_argument("case", help="the case file (TOML)")
    p.add_argument("-o", "--output", default=None,
                   help="output folder (default: out/<case file name>)")
    p.add_argument("--no-files", action="store_true", help="print the summary only")
    p.add_argument("--plots", action="store_true",
                   help="also write figures (OUTDIR/plots/), trajectory.kml and trajectory.geojson")
    plot.add_figure_options(p)
    p.set_defaults(func=main)


def output_dir(case_path: str, output: str | None) -> Path:
    return Path(output) if output else Path("out") / Path(case_path).stem


def write_results(flight: sdps.Flight, outdir: Path) -> list[Path]:
    """Writes trajectory.csv, trajectory.parquet and summary.json; returns the paths."""
    outdir.mkdir(parents=True, exist_ok=True)
    paths = [flight.to_csv(outdir / "trajectory.csv"), flight.to_parquet(outdir / "trajectory.parquet")]
    summary = outdir / "summary.json"
    summary.write_text(flight.summary_json() + "\n")
    paths.append(summary)
    return paths


def warn_outside_table(summary: dict) -> None:
    """Warns (stderr) when the flight left its aerodynamic table and was clamped."""
    outside = summary.get("time_outside_aero_table_s") or 0.0
    if outside > 0.0:
        print(f"sdps: warning: the flight spent {outside:.2f} s outside its aerodynamic table "
              "(coefficients held at the table's edge); extend the table's Mach or alpha range",
              file=sys.stderr)


#: Below this static margin (calibres) a vehicle is called marginally stable.
MARGINAL_STABILITY_CAL = 1.0


def warn_stability(summary: dict) -> None:
    """Warns (stderr) when the static margin off the rail or in the powered ascent is doubtful."""
    for key, when in (("static_margin_at_rail_exit_cal", "at rail exit"),
                      ("static_margin_min_powered_cal", "during the powered ascent")):
        margin = summary.get(key)
        if margin is None:
            continue
        if margin < 0.0:
            print(f"sdps: warning: the vehicle is statically unstable {when} "
                  f"(static margin {margin:.2f} cal: the CP is ahead of the CG)", file=sys.stderr)
            return
        if margin < MARGINAL_STABILITY_CAL:
            print(f"sdps: warning: the vehicle is marginally stable {when} "
                  f"(static margin {margin:.2f} cal, below {MARGINAL_STABILITY_CAL:.1f})", file=sys.stderr)
            return


def main(args: argparse.Namespace) -> int:
    if args.plots:
        plot.formats(args.format)  # a bad option is reported before the flight, not after
        if args.no_files:
            raise sdps.InputError("--plots writes files: it cannot go with --no-files")
    flight = sdps.simulate(args.case)
    print(summary_table(flight.summary, flight.events))
    warn_outside_table(flight.summary)
    warn_stability(flight.summary)
    if not args.no_files:
        outdir = output_dir(args.case, args.output)
        paths = write_results(flight, outdir)
        print("\nwrote " + ", ".join(str(p) for p in paths))
        if args.plots:
            extra = plot.write_outputs(flight, outdir, args)
            print(f"wrote {len(extra)} figure and map files in {outdir}")
    return 1 if flight.failed else 0
