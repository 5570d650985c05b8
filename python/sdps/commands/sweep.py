"""``sdps sweep CASE.toml --set KEY=v1,v2 [--set ...]``: fly every combination of the values."""

from __future__ import annotations

import argparse

from sdps.commands.montecarlo import add_run_options, finish, output_dir, resume_command
from sdps.dispersion import format_summary


def register(sub) -> None:
    p = sub.add_parser("sweep", help="deterministic design sweep: every combination of --set values")
    p.add_argument("case", help="the case file (TOML)")
    p.add_argument("--set", dest="sets", action="append", required=True, metavar="KEY=v1,v2,...",
                   help="a key path of the case and its values; several --set fly the product")
    add_run_options(p)
    p.set_defaults(func=main)


def main(args: argparse.Namespace) -> int:
    from sdps.montecarlo import OutputWriteError

    try:
        return run(args)
    except OutputWriteError as exc:
        exc.command = resume_command("sweep", args, *[w for s in args.sets for w in ("--set", s)])
        raise


def run(args: argparse.Namespace) -> int:
    import sdps
    from sdps.montecarlo import parse_set

    sets = [parse_set(s) for s in args.sets]
    result = sdps.sweep(args.case, sets, threads=args.threads, output=output_dir(args.case, args.output, "sweep"),
                        resume=args.resume, overwrite=args.overwrite, chunk_size=args.chunk_size,
                        scheduler=args.scheduler, workers=args.workers, progress=not args.no_progress)
    keys = [k for k, _ in sets]
    cols = keys + [c for c in ("status", "apogee_agl_m", "max_mach", "impact_distance_m", "impact_bearing_deg",
                               "flight_time_s") if c in result.table]
    print(result.table[cols].to_string(index=False, float_format=lambda v: f"{v:,.2f}"))
    print()
    print(format_summary(result.summary))
    return finish(args, result)
