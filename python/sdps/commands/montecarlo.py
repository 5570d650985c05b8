"""``sdps montecarlo CASE.toml``: the Monte Carlo dispersion of a case's ``[montecarlo]`` section."""

from __future__ import annotations

import argparse
import shlex
from pathlib import Path

from sdps.dispersion import format_summary


def add_run_options(p: argparse.ArgumentParser) -> None:
    """Options shared with ``sdps sweep``: output, resume, threads, scheduler."""
    p.add_argument("-o", "--output", default=None, help="output folder (default: out/<case>-<command>)")
    p.add_argument("--resume", action="store_true",
                   help="complete an interrupted run in the output folder without recomputing finished chunks")
    p.add_argument("--overwrite", action="store_true", help="discard a previous run in the output folder")
    p.add_argument("--threads", type=int, default=0, help="local threads (default 0: one per core)")
    p.add_argument("--chunk-size", type=int, default=None,
                   help="samples per output chunk / cluster task (default: montecarlo.chunk_size or 50)")
    p.add_argument("--scheduler", default=None, metavar="ADDRESS",
                   help="run the chunks on a Dask cluster at ADDRESS (tcp://host:8786), or 'local' "
                        "for a LocalCluster on this machine (default: local threads, no server)")
    p.add_argument("--workers", type=int, default=None, help="worker processes of --scheduler local")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.add_argument("--plots", action="store_true",
                   help="also write the dispersion figures (histograms, impact map with ellipses, the nominal "
                        "landing and the wind) to OUTDIR/plots, and the ellipses as KML and GeoJSON")
    from sdps.commands.report import add_report_options

    add_report_options(p)


def register(sub) -> None:
    p = sub.add_parser("montecarlo", help="Monte Carlo dispersion: perturbed inputs, injected failures, statistics")
    p.add_argument("case", help="the case file (TOML) with a [montecarlo] section")
    p.add_argument("-n", "--samples", type=int, default=None, help="number of flights (default: montecarlo.samples)")
    p.add_argument("--seed", type=int, default=None, help="random seed (default: montecarlo.seed)")
    p.add_argument("--months", nargs="?", const="all", default=None, metavar="MONTHS",
                   help="one run per month of the case's [environment.weather] file (e.g. 1-12 or 6,7,8; "
                        "alone: every month of the file), each sample flying a day of its month; writes the "
                        "per-month table and one map with every month's landing ellipse (docs/weather.md)")
    p.add_argument("--hour-utc", type=int, default=None, help="with --months: only the file's times at this hour")
    add_run_options(p)
    p.set_defaults(func=main)


def output_dir(case: str, output: str | None, command: str) -> Path:
    return Path(output) if output else Path("out") / f"{Path(case).stem}-{command}"


def resume_command(command: str, args: argparse.Namespace, *extra: str) -> str:
    """The command line that completes this run in its output folder."""
    words = ["sdps", command, args.case, *extra]
    if getattr(args, "samples", None) is not None:
        words += ["-n", str(args.samples)]
    if getattr(args, "seed", None) is not None:
        words += ["--seed", str(args.seed)]
    if args.chunk_size is not None:
        words += ["--chunk-size", str(args.chunk_size)]
    words += ["-o", str(output_dir(args.case, args.output, command)), "--resume"]
    return "`" + shlex.join(words) + "`"


def main(args: argparse.Namespace) -> int:
    from sdps.montecarlo import OutputWriteError

    try:
        return run(args)
    except OutputWriteError as exc:
        exc.command = resume_command("montecarlo", args)
        raise


def run(args: argparse.Namespace) -> int:
    import sdps

    if args.samples is not None and args.samples < 1:
        raise sdps.InputError(f"--samples = {args.samples}: expected at least 1")
    if args.seed is not None and args.seed < 0:
        raise sdps.InputError(f"--seed = {args.seed}: expected a seed >= 0")
    if getattr(args, "months", None) is not None:
        from sdps.weather.monthly import run_command

        return run_command(args, output_dir(args.case, args.output, "months"))
    result = sdps.monte_carlo(args.case, samples=args.samples, seed=args.seed, scheduler=args.scheduler,
                              threads=args.threads, output=output_dir(args.case, args.output, "montecarlo"),
                              resume=args.resume, overwrite=args.overwrite, chunk_size=args.chunk_size,
                              workers=args.workers, progress=not args.no_progress)
    print(format_summary(result.summary))
    return finish(args, result)


def finish(args: argparse.Namespace, result) -> int:
    """After a Monte Carlo or a sweep: the case beside the results, then the figures and the report asked for."""
    import sdps
    from sdps.report.data import save_case

    files = list(result.files)
    if result.output is not None:
        files += save_case(args.case, sdps.load_case(args.case), Path(result.output))
        if getattr(args, "plots", False):
            from sdps.commands.plot import write_run_plots

            files += write_run_plots(Path(result.output), formats=("png", "svg"), dpi=100)
    print("\nwrote " + ", ".join(str(p) for p in files))
    if getattr(args, "report", False) and result.output is not None:
        from sdps.commands import report

        report.write(Path(result.output), args)
    return 0
