"""``sdps plot OUTDIR``: figures, KML and GeoJSON of a results folder: a flight (``sdps run``), a
Monte Carlo or a sweep (``sdps montecarlo``, ``sdps sweep``: the landing points and ellipses), a
monthly study (each month's), a sensitivity study (its tornado and Sobol figures) or an optimisation
(its study figures and the best design's flight)."""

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
    p = sub.add_parser("plot", help="write figures, KML and GeoJSON of a results folder (sdps run, montecarlo "
                                    "or sweep)")
    p.add_argument("outdir", help="a results folder of `sdps run` (trajectory.parquet, summary.json), "
                                  "`sdps montecarlo` or `sdps sweep` (flights.parquet, summary.json)")
    p.add_argument("--case", default=None,
                   help="Monte Carlo and sweep folders written before sdps kept case.toml: the case, for the "
                        "nominal landing and the wind")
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


def wind_vector(wind: dict | None) -> tuple[float, float] | None:
    """(north, east) m/s the air moves toward, from a meteorological wind {speed_m_s, from_deg}."""
    import math

    if not wind:
        return None
    to = math.radians(wind["from_deg"])
    return -wind["speed_m_s"] * math.cos(to), -wind["speed_m_s"] * math.sin(to)


def write_run_plots(outdir: Path, formats=("png", "svg"), dpi: int = 100, map: bool = True, tiles: bool = False,
                    case=None) -> list[Path]:
    """The figures of a Monte Carlo or a sweep folder (histograms and the landing map, naming the
    case, with the nominal landing and the case's wind when the folder holds its case) into
    OUTDIR/plots/, and the landing points and ellipses as OUTDIR/landing.kml and landing.geojson."""
    import json

    import matplotlib

    matplotlib.use("Agg")  # files only; no display is needed or used
    from sdps import dispersion_plots
    from sdps.geo_export import dispersion_geojson, dispersion_kml
    from sdps.report.data import case_wind, load_result

    result = load_result(outdir, case=case, nominal=True)
    nominal = result.flight.summary if result.flight is not None else None
    wind = case_wind(json.loads(result.case.to_json())) if result.case is not None else None
    name = result.name
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        if result.kind == "montecarlo":
            paths = dispersion_plots.save_monte_carlo_plots(result.table, result.summary, outdir / "plots",
                                                            formats=formats, dpi=dpi, map=map, tiles=tiles,
                                                            nominal=nominal, wind_m_s=wind_vector(wind),
                                                            case_name=name)
            ellipses = None
        else:  # a sweep: its members' landing points (no ellipse: a sweep is not a random sample)
            from sdps.plots import save_figures

            (outdir / "plots").mkdir(parents=True, exist_ok=True)
            paths = save_figures([("landing_map", lambda: dispersion_plots.dispersion_map(
                [("members", result.table, result.summary)], map=map, tiles=tiles, ellipses=False,
                nominal=nominal, wind_m_s=wind_vector(wind), title=f"Landing points of the sweep\n{name}"))],
                outdir / "plots", formats, dpi)
            ellipses = []
        paths.append(dispersion_kml(result.table, result.summary, outdir / "landing.kml", ellipses=ellipses,
                                    name=name))
        paths.append(dispersion_geojson(result.table, result.summary, outdir / "landing.geojson",
                                        ellipses=ellipses, name=name))
    for w in {str(w.message) for w in caught if issubclass(w.category, UserWarning)}:
        print(f"sdps: note: {w}", file=sys.stderr)
    return paths


def main(args: argparse.Namespace) -> int:
    from sdps.report.data import folder_kind

    from sdps.report import studies

    outdir = Path(args.outdir)
    if args.dpi <= 0 or args.dpi > 1200:
        raise sdps.InputError(f"--dpi = {args.dpi}: expected 1 to 1200")
    if studies.is_monthly(outdir):
        # A monthly study: each month's Monte Carlo figures, KML and GeoJSON in its own folder.
        paths = []
        for month in sorted(d for d in outdir.glob("month-*") if (d / "flights.parquet").is_file()):
            paths += write_run_plots(month, formats=formats(args.format), dpi=args.dpi, map=not args.no_map,
                                     tiles=args.tiles, case=args.case)
    elif studies.is_sensitivity(outdir):
        paths = studies.save_sensitivity_plots(outdir, formats=formats(args.format), dpi=args.dpi)
    elif studies.is_optimisation(outdir):
        # An optimisation: its study figures, and the best design's flight in best/.
        paths = studies.save_optimisation_plots(outdir, formats=formats(args.format), dpi=args.dpi)
        best = outdir / "best-case.toml"
        if best.is_file():
            paths += write_outputs(sdps.simulate(best), outdir / "best", args)
    elif folder_kind(outdir) == "flight":
        flight = sdps.Flight.load(outdir)
        paths = write_outputs(flight, outdir, args)
    else:
        paths = write_run_plots(outdir, formats=formats(args.format), dpi=args.dpi, map=not args.no_map,
                                tiles=args.tiles, case=args.case)
    print(f"wrote {len(paths)} files in {outdir}: {', '.join(sorted({p.suffix[1:] for p in paths}))}")
    return 0
