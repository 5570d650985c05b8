"""``sdps report RESULT_DIR``: one self-contained HTML page of a flight, a Monte Carlo or a
sweep folder (3-D trajectory over the site, time plots, map with the landing ellipses, the
summary and the case), which opens offline by double-click."""

from __future__ import annotations

import argparse
from pathlib import Path


def add_report_options(p: argparse.ArgumentParser) -> None:
    """``--report`` and ``--range-safety`` for run, montecarlo and sweep."""
    p.add_argument("--report", action="store_true",
                   help="also write OUTDIR/report.html: the interactive page of the run (offline, self-contained)")
    p.add_argument("--range-safety", default=None, metavar="FILE.geojson",
                   help="range-safety polygons (GeoJSON) drawn on the report's map")


def register(sub) -> None:
    p = sub.add_parser("report", help="write the interactive HTML page of a results folder (flight, Monte Carlo "
                                      "or sweep): offline, self-contained")
    p.add_argument("outdir", help="a results folder of sdps run, sdps montecarlo or sdps sweep")
    p.add_argument("-o", "--output", default=None, help="the HTML file to write (default OUTDIR/report.html)")
    p.add_argument("--case", default=None,
                   help="the case file, for a folder that does not hold its case.toml (written before sdps kept it)")
    p.add_argument("--range-safety", default=None, metavar="FILE.geojson",
                   help="range-safety polygons (GeoJSON Polygon/MultiPolygon features) drawn on the map")
    p.add_argument("--no-nominal", action="store_true",
                   help="Monte Carlo and sweep: do not fly the nominal case for its trajectory")
    p.set_defaults(func=main)


def _written(outdir, **kwargs) -> Path:
    """write_report, its warnings (a coarse coastline) printed once each as notes."""
    import sys
    import warnings

    from sdps.report.html import write_report

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        path = write_report(outdir, **kwargs)
    for w in dict.fromkeys(str(w.message) for w in caught if issubclass(w.category, UserWarning)):
        print(f"sdps: note: {w}", file=sys.stderr)
    print(f"wrote {path} ({path.stat().st_size / 1e6:.1f} MB; open it in a browser)")
    return path


def write(outdir: Path, args: argparse.Namespace, case=None) -> Path:
    """Writes OUTDIR/report.html for a command that has just filled OUTDIR; prints where."""
    return _written(outdir, case=case, range_safety=getattr(args, "range_safety", None))


def main(args: argparse.Namespace) -> int:
    _written(args.outdir, output=args.output, case=args.case, range_safety=args.range_safety,
             nominal=not args.no_nominal)
    return 0
