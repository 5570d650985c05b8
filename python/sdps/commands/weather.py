"""``sdps weather FILE --site LAT,LON --time T [-o profile.csv]``: the profile
of a weather file at a site and time, printed, plotted and written as CSV."""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

import sdps


def register(sub) -> None:
    p = sub.add_parser("weather", help="interpolate a weather file (ERA5, GFS, radiosonde) to a site and time: "
                                       "print, plot and write the profile")
    p.add_argument("file", help="netCDF/GRIB reanalysis or forecast, or University of Wyoming / IGRA 2 text")
    p.add_argument("--site", required=True, metavar="LAT,LON", help="launch site, deg (e.g. 47.2135,9.0033)")
    p.add_argument("--time", default=None, help="launch time, ISO 8601 UTC (default: the file's only time)")
    p.add_argument("--member", type=int, default=None, help="ensemble member (default: the first)")
    p.add_argument("-o", "--output", default=None, metavar="CSV",
                   help="write the profile here, and its figure beside it (.png)")
    p.add_argument("--no-plot", action="store_true", help="do not write the figure")
    p.add_argument("--top-m", type=float, default=None, help="print levels up to this altitude MSL, m")
    p.set_defaults(func=main)


def parse_site(text: str) -> tuple[float, float]:
    try:
        lat, lon = (float(x) for x in text.split(","))
    except ValueError as exc:
        raise sdps.InputError(f"--site = {text!r}: expected LAT,LON in degrees, e.g. 47.2135,9.0033",
                              key="--site", value=text, expected="LAT,LON") from exc
    return lat, lon


def plot_profile(profile, path: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    z = profile.altitude_m / 1000.0
    fig, axes = plt.subplots(1, 4, figsize=(12, 5), sharey=True)
    axes[0].plot(profile.wind_east_m_s, z, label="east")
    axes[0].plot(profile.wind_north_m_s, z, label="north")
    axes[0].plot(profile.speed_m_s, z, "k--", label="speed")
    axes[0].set_xlabel("wind, m/s")
    axes[0].legend()
    axes[1].plot(profile.from_deg, z, ".")
    axes[1].set_xlabel("from, deg")
    axes[1].set_xlim(0, 360)
    axes[2].plot(profile.temperature_k, z)
    axes[2].set_xlabel("temperature, K")
    axes[3].semilogx(profile.pressure_pa, z)
    axes[3].set_xlabel("pressure, Pa")
    axes[0].set_ylabel("altitude MSL, km")
    for ax in axes:
        ax.grid(True, alpha=0.3)
    fig.suptitle(profile.describe(), fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


def main(args: argparse.Namespace) -> int:
    from sdps import weather

    site = parse_site(args.site)
    profile = weather.read_profile(args.file, site, args.time, args.member)
    print(profile.describe())
    for note in profile.notes:
        print(f"note: {note}")
    header = (f"{'altitude_m':>11} {'east_m_s':>9} {'north_m_s':>9} {'speed_m_s':>9} {'from_deg':>8} "
              f"{'T_K':>8} {'p_Pa':>10} {'rho_kg_m3':>10}")
    print(header)
    print("-" * len(header))
    rho = profile.density_kg_m3
    for i, z in enumerate(profile.altitude_m):
        if args.top_m is not None and z > args.top_m:
            break
        print(f"{z:11.1f} {profile.wind_east_m_s[i]:9.2f} {profile.wind_north_m_s[i]:9.2f} "
              f"{profile.speed_m_s[i]:9.2f} {profile.from_deg[i]:8.1f} {profile.temperature_k[i]:8.2f} "
              f"{profile.pressure_pa[i]:10.1f} {rho[i]:10.5f}")
    print(f"above {np.max(profile.altitude_m):.0f} m the US 1976 atmosphere continues from the top level")
    if args.output:
        out = profile.to_csv(args.output)
        written = [str(out)]
        if not args.no_plot:
            written.append(str(plot_profile(profile, out.with_suffix(".png"))))
        print("wrote " + ", ".join(written))
    return 0
