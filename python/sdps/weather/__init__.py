"""Real weather: reanalysis and forecast files, radiosondes, ensembles and
monthly wind statistics (docs/weather.md).

>>> from sdps import weather
>>> p = weather.read_profile("bella_lui_weather_data_ERA5.nc", site=(47.213476, 9.003336),
...                          time="2020-02-22T13:00Z")                       # doctest: +SKIP
>>> p.to_csv("profile.csv")                                                   # doctest: +SKIP

Gridded files (ERA5, GFS; netCDF3, netCDF4/HDF5, GRIB) are read through xarray
(:mod:`sdps.weather.grid`, the ``weather`` extra; GRIB needs the ``grib`` extra);
radiosonde text (University of Wyoming, IGRA 2) by :mod:`sdps.weather.radiosonde`.
A case names a file in ``[environment.weather]``; :func:`prepare_case` writes
its profiles and the core flies them (:mod:`sdps.weather.case`).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from sdps.errors import InputError
from sdps.weather.profile import COLUMNS, Profile

__all__ = [
    "Profile",
    "COLUMNS",
    "read_profile",
    "ensemble_profiles",
    "file_times",
    "prepare_case",
    "monthly_statistics",
    "monthly_dispersion",
]


def _site(site) -> tuple[float, float]:
    try:
        lat, lon = (float(x) for x in site)
    except (TypeError, ValueError) as exc:
        raise InputError(f"site = {site!r}: expected (latitude_deg, longitude_deg)", key="site",
                         value=str(site), expected="(latitude_deg, longitude_deg)") from exc
    if not (-90.0 <= lat <= 90.0 and -360.0 <= lon <= 360.0):
        raise InputError(f"site = ({lat}, {lon}): expected a latitude from -90 to 90 deg and a longitude "
                         "from -180 to 360 deg", key="site", value=f"({lat}, {lon})")
    return lat, lon


def _text_reader(path: Path):
    from sdps.weather import radiosonde

    head = path.read_text(errors="replace")[:20000]
    if radiosonde.is_igra(head):
        return radiosonde.read_igra
    if radiosonde.is_wyoming(head):
        return radiosonde.read_wyoming
    from sdps.errors import FileFormatError

    raise FileFormatError(f"{path}: not a weather file sdps reads (netCDF, GRIB, a University of Wyoming "
                          "listing or an IGRA 2 station file)", path=str(path))


def read_profile(path, site, time=None, member: int | None = None) -> Profile:
    """The profile of a weather file at a site (lat, lon in deg) and launch time
    (ISO 8601 UTC text, datetime or datetime64; default the file's only time)."""
    from sdps.weather.grid import GridFile, file_kind

    path = Path(path)
    if not path.exists():
        raise InputError(f"weather file {str(path)!r} does not exist", path=str(path))
    lat, lon = _site(site)
    if file_kind(path) == "text":
        profile = _text_reader(path)(path, time)
        if profile.latitude_deg is not None and profile.longitude_deg is not None:
            d = _great_circle_m(lat, lon, profile.latitude_deg, profile.longitude_deg)
            profile.notes.append(f"radiosonde station {d / 1000:.1f} km from the site")
        return profile
    return GridFile(path).profile(lat, lon, time, member)


def _great_circle_m(lat1, lon1, lat2, lon2) -> float:
    """Haversine distance on the mean sphere (IUGG R1), m: enough for a note."""
    p1, p2 = np.radians(lat1), np.radians(lat2)
    dp, dl = p2 - p1, np.radians(lon2 - lon1)
    a = np.sin(dp / 2) ** 2 + np.cos(p1) * np.cos(p2) * np.sin(dl / 2) ** 2
    return float(2 * 6_371_008.8 * np.arcsin(np.sqrt(a)))


def file_times(path) -> np.ndarray:
    """The times of a gridded weather file (datetime64[s])."""
    from sdps.weather.grid import GridFile

    return GridFile(path).times()


#: Profiles drawn from a statistical wind model (``ensemble = "statistical"``).
STATISTICAL_MEMBERS = 256


def ensemble_profiles(path, site, kind: str, time=None, month: int | None = None,
                      hour_utc: int | None = None) -> list[Profile]:
    """An ensemble of profiles for Monte Carlo: ``kind = "members"``, every
    ensemble member at `time`; ``kind = "times"``, every time of the file (of
    `month`, at `hour_utc`, when given), e.g. all days of a month of a reanalysis;
    ``kind = "statistical"``, 256 profiles drawn from the joint normal model of the
    winds of those times (:mod:`sdps.weather.wind_model`), seeded by the site and
    the selection so the same case draws the same profiles."""
    from sdps.weather.grid import GridFile

    if kind == "statistical":
        import zlib

        from sdps.weather.wind_model import draw_profiles, wind_model

        observed = ensemble_profiles(path, site, "times", time=time, month=month, hour_utc=hour_utc)
        seed = zlib.crc32(repr((_site(site), month, hour_utc, len(observed))).encode())
        return draw_profiles(wind_model(observed), STATISTICAL_MEMBERS, seed)
    lat, lon = _site(site)
    grid = GridFile(path)
    if kind == "members":
        return [grid.profile(lat, lon, time, int(m)) for m in grid.members()]
    if kind != "times":
        raise InputError(f"ensemble = {kind!r}: expected \"members\", \"times\" or \"statistical\"",
                         key="environment.weather.ensemble", value=kind,
                         expected='"members", "times" or "statistical"')
    times = grid.times()
    keep = np.ones(times.size, dtype=bool)
    if month is not None:
        keep &= times.astype("datetime64[M]").astype(int) % 12 + 1 == int(month)
    if hour_utc is not None:
        keep &= (times - times.astype("datetime64[D]")).astype("timedelta64[h]").astype(int) == int(hour_utc)
    if not keep.any():
        raise InputError(f"{path}: no time of the file matches month = {month}, hour_utc = {hour_utc}",
                         key="environment.weather.month")
    out = []
    for t in times[keep]:
        for m in (grid.members() if grid.member is not None else [None]):
            out.append(grid.profile(lat, lon, t, None if m is None else int(m)))
    return out


def prepare_case(case, base_dir=None):
    """A case whose ``[environment.weather]`` file is read and its profiles
    written (see :mod:`sdps.weather.case`)."""
    from sdps.weather.case import prepare_case as _prepare

    return _prepare(case, base_dir)


def monthly_statistics(path, site, altitudes_agl_m=None, ground_m: float | None = None, hour_utc=None):
    """Monthly wind statistics of a site from a multi-year file (see :mod:`sdps.weather.statistics`)."""
    from sdps.weather.statistics import monthly_statistics as _stats

    return _stats(path, site, altitudes_agl_m=altitudes_agl_m, ground_m=ground_m, hour_utc=hour_utc)


def monthly_dispersion(case, months=None, **options):
    """One Monte Carlo per month of the case's multi-year weather file, the landing
    ellipse of each month on one map (see :mod:`sdps.weather.monthly`)."""
    from sdps.weather.monthly import monthly_dispersion as _monthly

    return _monthly(case, months=months, **options)
