"""``sdps validate [--quick] [-o OUT]``: run the verification and validation suite and write its report."""

from __future__ import annotations

import argparse
import sys


def register(sub) -> None:
    p = sub.add_parser("validate", help="run the verification and validation suite and write its report "
                                        "(report.md, report.json, plots/)")
    p.add_argument("-o", "--output", default=None,
                   help="report folder (default: out/validate, or out/validate-quick with --quick)")
    p.add_argument("--quick", action="store_true",
                   help="the quick set (under a minute: one case or more of every family), as `make test` runs it")
    p.add_argument("--case", action="append", default=None, metavar="NAME",
                   help="run only this case or family (nasa, flights, openrocket, paper, invariants); repeatable")
    p.add_argument("--list", action="store_true", help="list the cases and exit")
    p.add_argument("--no-plots", action="store_true", help="write the report without figures")
    p.set_defaults(func=main)


def main(args: argparse.Namespace) -> int:
    from sdps.validate import cases, run_suite
    from sdps.validate.registry import ERROR, FAILED, OK, SKIPPED

    if args.list:
        for c in cases():
            print(f"{c.family:<11} {c.name:<32} {'quick' if c.quick else '':<6}~{c.cost_s:>4.1f} s  {c.title}")
        return 0
    out = args.output or ("out/validate-quick" if args.quick else "out/validate")
    mark = {OK: "pass", FAILED: "FAIL", ERROR: "ERROR", SKIPPED: "skip"}

    def progress(r) -> None:
        why = f": {r.skipped}" if r.skipped else (f": {r.error}" if r.error else "")
        print(f"{mark[r.status]:<5} {r.name:<32} {r.elapsed_s:6.1f} s{why}", flush=True)

    suite = run_suite(out, quick=args.quick, only=args.case, plots=not args.no_plots, progress=progress)
    print(f"\n{'PASS' if suite.passed else 'FAIL'}: {suite.count(OK)} pass, {suite.count(FAILED)} fail, "
          f"{suite.count(ERROR)} could not run, {suite.count(SKIPPED)} skipped in {suite.elapsed_s:.0f} s")
    print("wrote " + ", ".join(str(f) for f in suite.files), file=sys.stdout)
    return 0 if suite.passed else 1
