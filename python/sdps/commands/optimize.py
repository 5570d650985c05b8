"""``sdps optimize CASE.toml``: the design study of a case's ``[optimize]`` section."""

from __future__ import annotations

import argparse
from pathlib import Path


def register(sub) -> None:
    p = sub.add_parser("optimize", help="design optimisation: the [optimize] section's variables, objectives and "
                                        "constraints")
    p.add_argument("case", help="the case file (TOML) with an [optimize] section")
    p.add_argument("--trials", type=int, default=None, help="evaluations in all (default: optimize.trials)")
    p.add_argument("--seed", type=int, default=None, help="sampler seed (default: optimize.seed)")
    p.add_argument("-o", "--output", default=None, help="output folder (default: out/<case>-optimize)")
    p.add_argument("--resume", action="store_true", help="continue the study in the output folder (after a kill, "
                                                         "or with more --trials)")
    p.add_argument("--overwrite", action="store_true", help="discard a previous study in the output folder")
    p.add_argument("--threads", type=int, default=0, help="local threads flying a batch (default 0: one per core)")
    p.add_argument("--scheduler", default=None, metavar="ADDRESS",
                   help="fly the candidates on a Dask cluster at ADDRESS, or 'local' for a LocalCluster")
    p.add_argument("--workers", type=int, default=None, help="worker processes of --scheduler local")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.add_argument("--plots", action="store_true", help="also write the convergence (and Pareto) figures")
    p.set_defaults(func=main)


def _output(args: argparse.Namespace) -> Path:
    return Path(args.output) if args.output else Path("out") / f"{Path(args.case).stem}-optimize"


def main(args: argparse.Namespace) -> int:
    import sdps
    from sdps.optimize import optimize

    if args.trials is not None and args.trials < 1:
        raise sdps.InputError(f"--trials = {args.trials}: expected at least 1")
    if args.seed is not None and args.seed < 0:
        raise sdps.InputError(f"--seed = {args.seed}: expected a seed >= 0")
    result = optimize(args.case, output=_output(args), resume=args.resume, overwrite=args.overwrite,
                      trials=args.trials, seed=args.seed, threads=args.threads, scheduler=args.scheduler,
                      workers=args.workers, progress=not args.no_progress, plots=args.plots)
    print(format_result(result))
    print("\nwrote " + ", ".join(str(p) for p in result.files))
    return 0


def format_result(result) -> str:
    h = result.history
    counts = h["status"].value_counts().to_dict() if len(h) else {}
    lines = [f"{len(h)} trials ({', '.join(f'{v} {k}' for k, v in counts.items())}), "
             f"{int(h['feasible'].sum()) if len(h) else 0} feasible"]
    if result.best is not None:
        b = result.best
        lines.append(f"best: trial {b['trial']}")
        lines += [f"  {k} = {v!r}" for k, v in b["params"].items()]
        lines += [f"  {k}: {v:,.6g}" for k, v in b["objectives"].items()]
        lines += [f"  {k}: {v:,.6g}" for k, v in b["constraints"].items()]
    elif result.pareto is not None and len(result.pareto):
        cols = [v.key for v in result.study.variables] + [f"objective_{i}" for i in range(len(result.study.objectives))]
        front = result.pareto[["trial", *cols]].rename(columns={f"objective_{i}": t.label for i, t in
                                                                enumerate(result.study.objectives)})
        lines.append(f"Pareto front ({len(front)} designs):")
        lines.append(front.to_string(index=False, float_format=lambda v: f"{v:,.5g}"))
    else:
        lines.append("no feasible design: every trial misses a constraint (see history.parquet: violation_i > 0)")
    return "\n".join(lines)
