"""``sdps plot OUTDIR``: figures, KML and GeoJSON of a saved flight (the output of ``sdps run``)."""

from __future__ import annotations

import argparse
import sys
import warnings
from pathlib import Path

import sdps


def add_figure_options(p: argparse.ArgumentParser) -> None:
    """Options shared by ``sdps plot`` and ``sdps run --plots``."""
    p.add_argument("--format", default="png,svg",
                   help="figure formats, comma-separated: png, svg, pdf (default png,svg)")
    p.add_argument("--dpi", type=int, default=100, help="PNG resolution, dots per inch (default 100)")
    p.add_argument("--no-map", action="store_true", help="draw the ground track without the coastline map")
    p.add_argument("--tiles", action="store_true",
                   help="draw online map tiles under the ground track (needs contextily and the network; "
                        "falls back to the offline map)")


def register(sub) -> None:
    p = sub.add_parser("plot", help="write figures, KML and GeoJSON of a saved flight (sdps run output folder)")
    p.add_argument("outdir", help="the results folder written by `sdps run` (trajectory.parquet/.csv, summary.json)")
    add_figure_options(p)
    p.set_defaults(func=main)


def formats(text: str) -> list[str]:
    out = [f.strip().lower().lstrip(".") for f in text.split(",") if f.strip()]
    bad = [f for f in out if f not in ("png", "svg", "pdf")]
    if bad or not out:
        raise sdps.InputError(f"--format = {text!r}: expected a comma-separated list of png, svg, pdf")
    return out


def write_outputs(flight: sdps.Flight, outdir: Path, args: argparse.Namespace) -> list[Path]:
    """Figures into OUTDIR/plots/, trajectory.kml and trajectory.geojson into OUTDIR."""
    import matplotlib

    matplotlib.use("Agg")  # files only; no display is needed or used
    from sdps.geo_export import write_flight_geo
    from sdps.plots import _require_history, save_flight_plots

    if args.dpi <= 0 or args.dpi > 1200:
        raise sdps.InputError(f"--dpi = {args.dpi}: expected 1 to 1200")
    fmts = formats(args.format)
    _require_history(flight)
    if flight.failed:
        print(f"sdps: note: the flight failed ({flight.end_reason}); plotting the partial trajectory",
              file=sys.stderr)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        paths = save_flight_plots(flight, outdir / "plots", formats=fmts, dpi=args.dpi, map=not args.no_map,
                                  tiles=args.tiles)
        paths += write_flight_geo(flight, outdir)
        # A staged flight's dropped stages: their trajectories and landing points, each in its folder.
        for body in getattr(flight, "bodies", []):
            if len(body.history):
                paths += write_flight_geo(body, outdir / "bodies" / body.case_name)
    for w in {str(w.message) for w in caught if issubclass(w.category, UserWarning)}:
        print(f"sdps: note: {w}", file=sys.stderr)
    return paths


def main(args: argparse.Namespace) -> int:
    outdir = Path(args.outdir)
    flight = sdps.Flight.load(outdir)
    paths = write_outputs(flight, outdir, args)
    print(f"wrote {len(paths)} files in {outdir}: {', '.join(sorted({p.suffix[1:] for p in paths}))}")
    return 0
