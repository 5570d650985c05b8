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


def print_warnings(summary: dict, codes: set[str] | None = None) -> None:
    """Prints the flight's sanity warnings (stderr), one line each (only `codes` when given)."""
    for w in summary.get("warnings", []):
        if codes is not None and w.get("code") not in codes:
            continue
        at = f" (t = {w['time_s']:.2f} s)" if w.get("time_s") is not None else ""
        print(f"sdps: warning: {w['message']}{at}", file=sys.stderr)


def warn_outside_table(summary: dict) -> None:
    """Warns (stderr) when the flight left its aerodynamic table and was clamped."""
    print_warnings(summary, {"outside_aero_table"})


def main(args: argparse.Namespace) -> int:
    if args.plots:
        plot.formats(args.format)  # a bad option is reported before the flight, not after
        if args.no_files:
            raise sdps.InputError("--plots writes files: it cannot go with --no-files")
    flight = sdps.simulate(args.case)
    print(summary_table(flight.summary, flight.events))
    print_warnings(flight.summary)
    if not args.no_files:
        outdir = output_dir(args.case, args.output)
        paths = write_results(flight, outdir)
        print("\nwrote " + ", ".join(str(p) for p in paths))
        if args.plots:
            extra = plot.write_outputs(flight, outdir, args)
            print(f"wrote {len(extra)} figure and map files in {outdir}")
    return 1 if flight.failed else 0
