"""``sdps sensitivity CASE.toml``: Sobol indices and a one-at-a-time screening of the
outcomes against the case's ``[[montecarlo.vary]]`` inputs."""

from __future__ import annotations

import argparse
from pathlib import Path


def register(sub) -> None:
    p = sub.add_parser("sensitivity", help="global sensitivity of the outcomes to the [montecarlo] inputs "
                                           "(Sobol indices, one-at-a-time screening, tornado plot)")
    p.add_argument("case", help="the case file (TOML) with [[montecarlo.vary]] inputs")
    p.add_argument("-n", "--samples", type=int, default=256,
                   help="base samples N of the Sobol design, a power of 2 (N (D + 2) flights; default 256)")
    p.add_argument("--seed", type=int, default=None, help="seed of the scrambled Sobol sequence and the bootstrap "
                                                          "(default: montecarlo.seed)")
    p.add_argument("--method", choices=("both", "sobol", "screening"), default="both")
    p.add_argument("--outcome", dest="outcomes", action="append", default=None, metavar="NAME",
                   help="a summary quantity (repeat; default: apogee_agl_m, impact_distance_m, impact_north_m, "
                        "impact_east_m, max_mach)")
    p.add_argument("--confidence", type=float, default=0.95, help="level of the intervals (default 0.95)")
    p.add_argument("-o", "--output", default=None, help="output folder (default: out/<case>-sensitivity)")
    p.add_argument("--threads", type=int, default=0, help="local threads (default 0: one per core)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.add_argument("--plots", action="store_true", help="also write the tornado and Sobol figures")
    p.set_defaults(func=main)


def main(args: argparse.Namespace) -> int:
    import sdps
    from sdps.sensitivity import DEFAULT_OUTCOMES, sensitivity

    if args.seed is not None and args.seed < 0:
        raise sdps.InputError(f"--seed = {args.seed}: expected a seed >= 0")
    output = Path(args.output) if args.output else Path("out") / f"{Path(args.case).stem}-sensitivity"
    result = sensitivity(args.case, outcomes=args.outcomes or DEFAULT_OUTCOMES, samples=args.samples,
                         seed=args.seed, method=args.method, confidence=args.confidence, threads=args.threads,
                         output=output, progress=not args.no_progress, plots=args.plots)
    print(f"{result.settings['flights']} flights; inputs: "
          + "; ".join(f"{i.key} ({i.describe()})" for i in result.inputs) + "\n")
    print(result.table_text())
    print("wrote " + ", ".join(str(p) for p in result.files))
    return 0
