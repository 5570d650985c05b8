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
    p.add_argument("case", help="the case file (TOML), or an OpenRocket design (.ork) to import and fly")
    p.add_argument("-o", "--output", default=None,
                   help="output folder (default: out/<case file name>)")
    p.add_argument("--no-files", action="store_true", help="print the summary only")
    p.add_argument("--plots", action="store_true",
                   help="also write figures (OUTDIR/plots/), trajectory.kml and trajectory.geojson")
    add_import_options(p)
    plot.add_figure_options(p)
    from sdps.commands.report import add_report_options

    add_report_options(p)
    p.set_defaults(func=main)


def add_import_options(p) -> None:
    """The options that choose what of an OpenRocket design is flown."""
    g = p.add_argument_group("OpenRocket designs (.ork)")
    g.add_argument("--simulation", default=None,
                   help="the stored simulation whose launch conditions and motor to fly (number from 1, or name; "
                        "default: the one of the default motor configuration)")
    g.add_argument("--motor", default=None, metavar="FILE",
                   help="a thrust curve (.eng, .rse, CSV) that supplies or replaces the design's motor")


def load(args: argparse.Namespace):
    """The case to fly: a case file as it is, or an OpenRocket design imported (its notes on stderr)."""
    if Path(args.case).suffix.lower() != ".ork":
        if args.simulation is not None or args.motor is not None:
            raise sdps.InputError("--simulation and --motor apply to OpenRocket designs (.ork) only")
        return args.case
    from sdps.openrocket import import_ork

    imported = import_ork(args.case, simulation=args.simulation, motor=args.motor)
    for note in imported.notes:
        print(f"sdps: note: {note}", file=sys.stderr)
    return sdps.load_case(imported.case, base_dir=Path(args.case).parent)


def output_dir(case_path: str, output: str | None) -> Path:
    return Path(output) if output else Path("out") / Path(case_path).stem


def write_results(flight: sdps.Flight, outdir: Path) -> list[Path]:
    """Writes trajectory.csv, trajectory.parquet and summary.json; returns the paths."""
    outdir.mkdir(parents=True, exist_ok=True)
    paths = [flight.to_csv(outdir / "trajectory.csv"), flight.to_parquet(outdir / "trajectory.parquet")]
    summary = outdir / "summary.json"
    summary.write_text(flight.summary_json() + "\n")
    paths.append(summary)
    # A staged flight's dropped stages, each in a folder of its own (Flight.load reads them back).
    for body in getattr(flight, "bodies", []):
        paths += write_results(body, outdir / "bodies" / body.case_name)
    return paths


def body_lines(flight: sdps.Flight) -> list[str]:
    """One line per dropped stage: separation, apogee, landing point (a staged flight)."""
    out = []
    for body in flight.bodies:
        s = body.summary
        start = body.history["time_s"].iloc[0] if len(body.history) else float("nan")
        line = f"{body.case_name:<21} separated at t = {start:.2f} s"
        if s.get("apogee_agl_m") is not None:
            line += f", apogee {s['apogee_agl_m']:,.1f} m AGL at t = {s['apogee_time_s']:.2f} s"
        if s.get("impact_distance_m") is not None:
            line += (f", lands {s['impact_distance_m']:,.0f} m from the pad, bearing {s['impact_bearing_deg']:.1f} deg"
                     f" ({s['impact_latitude_deg']:.5f}, {s['impact_longitude_deg']:.5f}) at "
                     f"{s['impact_speed_m_s']:.1f} m/s{' under canopy' if s.get('under_canopy_at_end') else ''}")
        else:
            line += f"; {s.get('end_reason', '')}"
        out.append(line)
    return out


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
    if getattr(args, "report", False) and args.no_files:
        raise sdps.InputError("--report writes a file: it cannot go with --no-files")
    case = sdps.load_case(load(args))
    flight = sdps.simulate(case)
    print(summary_table(flight.summary, flight.events))
    for line in body_lines(flight):
        print(line)
    print_warnings(flight.summary)
    for body in flight.bodies:
        print_warnings(body.summary)
    if not args.no_files:
        outdir = output_dir(args.case, args.output)
        paths = write_results(flight, outdir)
        # The case beside its results: the report shows it, and the folder documents the run.
        from sdps.report.data import save_case

        paths += save_case(args.case, case, outdir)
        print("\nwrote " + ", ".join(str(p) for p in paths))
        if args.plots:
            extra = plot.write_outputs(flight, outdir, args)
            print(f"wrote {len(extra)} figure and map files in {outdir}")
        if getattr(args, "report", False):
            from sdps.commands import report

            report.write(outdir, args)
    return 1 if flight.failed else 0
