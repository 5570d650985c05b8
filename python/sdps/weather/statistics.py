"""Monthly wind statistics of a site from a multi-year (or multi-day) gridded file:
for each month, the mean and standard deviation of the east and north wind at
heights above the ground, over every time of that month (at `hour_utc` when
given) — the monthly wind models of the paper's dispersion studies.

Each profile is interpolated to the site (bilinear) and to the heights
(linearly in altitude, the way the core flies it). Heights below the file's
lowest level take that level's wind.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from sdps.errors import InputError

__all__ = ["monthly_statistics"]

DEFAULT_HEIGHTS_AGL_M = (0.0, 100.0, 250.0, 500.0, 1000.0, 2000.0, 3000.0, 5000.0, 8000.0, 10000.0, 12000.0)


def monthly_statistics(path, site, altitudes_agl_m=None, ground_m: float | None = None,
                       hour_utc: int | None = None) -> pd.DataFrame:
    """One row per (month, height): ``month``, ``height_agl_m``, ``samples``,
    ``east_mean_m_s``, ``north_mean_m_s``, ``east_sd_m_s``, ``north_sd_m_s``,
    ``speed_mean_m_s``. `ground_m` is the site's elevation MSL (default: the
    lowest level of the file at the site)."""
    from sdps.weather import _site
    from sdps.weather.grid import GridFile

    lat, lon = _site(site)
    grid = GridFile(path)
    heights = np.asarray(altitudes_agl_m if altitudes_agl_m is not None else DEFAULT_HEIGHTS_AGL_M, dtype=float)
    times = grid.times()
    if hour_utc is not None:
        times = times[(times - times.astype("datetime64[D]")).astype("timedelta64[h]").astype(int) == int(hour_utc)]
    if times.size == 0:
        raise InputError(f"{path}: no time at hour_utc = {hour_utc}", key="hour_utc", value=str(hour_utc))
    rows = []
    for t in times:
        p = grid.profile(lat, lon, t)
        base = p.altitude_m[0] if ground_m is None else float(ground_m)
        z = base + heights
        rows.append((int(t.astype("datetime64[M]").astype(int) % 12 + 1),
                     np.interp(z, p.altitude_m, p.wind_east_m_s), np.interp(z, p.altitude_m, p.wind_north_m_s)))
    out = []
    for month in sorted({r[0] for r in rows}):
        east = np.array([r[1] for r in rows if r[0] == month])
        north = np.array([r[2] for r in rows if r[0] == month])
        ddof = 1 if east.shape[0] > 1 else 0
        for k, h in enumerate(heights):
            out.append({"month": month, "height_agl_m": h, "samples": east.shape[0],
                        "east_mean_m_s": east[:, k].mean(), "north_mean_m_s": north[:, k].mean(),
                        "east_sd_m_s": east[:, k].std(ddof=ddof), "north_sd_m_s": north[:, k].std(ddof=ddof),
                        "speed_mean_m_s": np.hypot(east[:, k], north[:, k]).mean()})
    return pd.DataFrame(out)
