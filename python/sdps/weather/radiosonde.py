"""Radiosonde ascents in text: the University of Wyoming "TEXT:LIST" listing
and IGRA version 2 station files (NOAA NCEI, "igra2-data-format.txt").

A radiosonde is a point measurement: the profile is the station's, not
interpolated to the launch site (the distance is reported in the profile's notes).

University of Wyoming listing (the page weather.uwyo.edu serves for TEXT:LIST,
saved as HTML or as text): fixed columns 7 characters wide under the header
``PRES HGHT TEMP DWPT RELH MIXR DRCT SKNT THTA THTE THTV`` (hPa, m, degC, ..., deg,
knot), between dashed lines and inside ``<PRE>`` ... ``</PRE>``; the newer server
writes ``SPED`` (m/s) instead of ``SKNT`` and may add ``FRPT`` and ``RELI``
columns (read by name). Heights are geopotential; a blank cell is missing (the
mandatory levels below the ground have only PRES and HGHT). The title line
"... Observations at 12Z 23 Feb 2020" gives the time, the "Station latitude:" /
"Station longitude:" lines the place.

IGRA 2 ("igra2-data-format.txt", NOAA NCEI): per sounding a header record
``#ID YEAR MONTH DAY HOUR RELTIME NUMLEV P_SRC NP_SRC LAT LON`` (LAT cols 56-62 and
LON 64-71 in 1e-4 deg), then NUMLEV data records: LVLTYP1 (col 1), LVLTYP2 (2),
ETIME (4-8), PRESS (10-15, Pa) and its flag (16), GPH (17-21, gpm) and flag (22),
TEMP (23-27, 0.1 degC) and flag (28), RH (29-33), DPDP (35-39), WDIR (41-45, deg),
WSPD (47-51, 0.1 m/s); -9999 is missing and -8888 removed by quality control. The
sounding nearest the launch time is used.

Both formats leave cells empty at some levels: variable-pressure levels without a
height, height-only wind levels without pressure, levels without temperature or
wind. Those are filled from the levels around them where the sounding brackets
them (height linear in ln p, ln p and temperature and wind linear in height), so
no measured wind is lost; a level outside the measured range of a quantity is
left out.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from sdps.errors import FileFormatError
from sdps.weather.profile import Profile, geometric_from_geopotential_height_m, wind_components_from

__all__ = ["read_wyoming", "read_igra", "is_wyoming", "is_igra"]

KNOT_M_S = 1852.0 / 3600.0
MONTHS = {m: i + 1 for i, m in enumerate(
    ["jan", "feb", "mar", "apr", "may", "jun", "jul", "aug", "sep", "oct", "nov", "dec"])}


def is_wyoming(text: str) -> bool:
    return bool(re.search(r"^\s*PRES\s+HGHT\s+TEMP", text, re.M))


def is_igra(text: str) -> bool:
    return bool(re.match(r"#[A-Z0-9]{11} \d{4} \d\d \d\d \d\d", text.lstrip()))


def _float(cell: str) -> float:
    cell = cell.strip()
    if not cell:
        return float("nan")
    try:
        return float(cell)
    except ValueError:
        return float("nan")


def _fill_inside(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """y with its NaNs replaced by linear interpolation in x between finite neighbours
    (left NaN outside the finite range, or where x itself is NaN)."""
    y = np.array(y, dtype=float)
    ok = np.isfinite(x) & np.isfinite(y)
    if ok.sum() < 2:
        return y
    order = np.argsort(x[ok])
    xs, ys = x[ok][order], y[ok][order]
    fill = np.isfinite(x) & ~np.isfinite(y) & (x >= xs[0]) & (x <= xs[-1])
    y[fill] = np.interp(x[fill], xs, ys)
    return y


def _complete(pres_pa, gph_m, temp_k, east, north):
    """Fills the gaps of a sounding's levels (see the module's notes)."""
    pres_pa = np.asarray(pres_pa, dtype=float)
    lnp = np.log(np.where(pres_pa > 0, pres_pa, np.nan))
    gph = _fill_inside(-lnp, gph_m)                 # height from ln p (-ln p increases with height)
    lnp = _fill_inside(gph, lnp)                    # ln p from height at height-only levels
    pres_pa = np.where(np.isfinite(pres_pa), pres_pa, np.exp(lnp))   # measured pressures kept to the bit
    return (pres_pa, gph, _fill_inside(gph, temp_k), _fill_inside(gph, east), _fill_inside(gph, north))


def read_wyoming(path, time=None) -> Profile:
    """Reads a University of Wyoming TEXT:LIST sounding (the first in the file)."""
    path = Path(path)
    text = path.read_text(errors="replace")
    lines = text.splitlines()
    head = next((i for i, ln in enumerate(lines) if re.match(r"^\s*PRES\s+HGHT\s+TEMP", ln)), None)
    if head is None:
        raise FileFormatError(f"{path}: no 'PRES HGHT TEMP' header of a University of Wyoming listing",
                              path=str(path))
    names = lines[head].split()
    width = 7
    rows = []
    for ln in lines[head + 2:]:
        if ln.startswith("---"):
            if rows:
                break
            continue
        if not ln.strip() or re.match(r"^\s*[A-Za-z<]", ln):
            if rows:
                break
            continue
        cells = [ln[k * width:(k + 1) * width] for k in range(len(names))]
        rows.append([_float(c) for c in cells])
    if not rows:
        raise FileFormatError(f"{path}: the Wyoming listing has no data rows", path=str(path))
    data = np.array(rows)
    col = {n: i for i, n in enumerate(names)}
    for need in ("PRES", "HGHT", "TEMP", "DRCT"):
        if need not in col:
            raise FileFormatError(f"{path}: the listing has no {need} column", path=str(path))
    if "SKNT" in col:
        speed = data[:, col["SKNT"]] * KNOT_M_S
    elif "SPED" in col:
        speed = data[:, col["SPED"]]
    else:
        raise FileFormatError(f"{path}: the listing has no wind speed column (SKNT in knots or SPED in m/s)",
                              path=str(path))
    east, north = wind_components_from(speed, data[:, col["DRCT"]])
    pres, hght, temp, east, north = _complete(data[:, col["PRES"]] * 100.0, data[:, col["HGHT"]],
                                              data[:, col["TEMP"]] + 273.15, east, north)
    ok = np.isfinite(pres) & np.isfinite(hght) & np.isfinite(temp) & np.isfinite(east)
    lat = _after(text, r"Station latitude:\s*([-\d.]+)")
    lon = _after(text, r"Station longitude:\s*([-\d.]+)")
    when = None
    m = re.search(r"Observations at (\d\d)Z (\d\d) (\w{3}) (\d{4})", text)
    if m:
        when = np.datetime64(f"{m.group(4)}-{MONTHS[m.group(3).lower()]:02d}-{m.group(2)}T{m.group(1)}:00", "s")
    ok &= _first_of_each_height(np.where(ok, hght, np.nan))
    return Profile(geometric_from_geopotential_height_m(hght[ok]), east[ok], north[ok], temp[ok], pres[ok],
                   source=str(path), latitude_deg=lat, longitude_deg=lon, time=when)


def _first_of_each_height(h: np.ndarray) -> np.ndarray:
    """False at a level whose (whole-metre) height repeats an earlier level's: listings
    round heights to 1 m, so two close significant levels can share one."""
    keep = np.ones(h.size, dtype=bool)
    seen = set()
    for i, v in enumerate(h):
        if np.isfinite(v):
            if v in seen:
                keep[i] = False
            seen.add(v)
    return keep


def _after(text: str, pattern: str) -> float | None:
    m = re.search(pattern, text)
    return float(m.group(1)) if m else None


def _igra_int(line: str, a: int, b: int) -> float:
    """Columns a..b (1-based, inclusive) as a number; missing codes -9999/-8888 as NaN."""
    cell = line[a - 1:b].strip()
    if not cell:
        return float("nan")
    try:
        v = int(cell)
    except ValueError:
        return float("nan")
    return float("nan") if v in (-9999, -8888) else float(v)


def read_igra(path, time=None) -> Profile:
    """Reads the sounding nearest to `time` (default: the first) from an IGRA 2 station file."""
    from sdps.weather.grid import _to_utc

    path = Path(path)
    lines = Path(path).read_text(errors="replace").splitlines()
    soundings = []
    for i, ln in enumerate(lines):
        if ln.startswith("#"):
            try:
                year, month, day, hour = int(ln[13:17]), int(ln[18:20]), int(ln[21:23]), int(ln[24:26])
                nlev = int(ln[32:36])
            except ValueError as exc:
                raise FileFormatError(f"{path}, line {i + 1}: not an IGRA 2 header", path=str(path),
                                      line=i + 1) from exc
            hour = 0 if hour == 99 else hour
            when = np.datetime64(f"{year:04d}-{month:02d}-{day:02d}T{hour:02d}:00", "s")
            lat = _igra_int(ln, 56, 62) / 1e4
            lon = _igra_int(ln, 64, 71) / 1e4
            soundings.append((when, lat, lon, i + 1, nlev, ln[1:12].strip()))
    if not soundings:
        raise FileFormatError(f"{path}: no IGRA 2 sounding header ('#' lines)", path=str(path))
    if time is None:
        chosen = soundings[0]
    else:
        t = _to_utc(time)
        chosen = min(soundings, key=lambda s: abs((s[0] - t).astype("timedelta64[s]").astype(float)))
    when, lat, lon, start, nlev, station = chosen
    rows = []
    for ln in lines[start:start + nlev]:
        rows.append((_igra_int(ln, 10, 15), _igra_int(ln, 17, 21), _igra_int(ln, 23, 27),
                     _igra_int(ln, 41, 45), _igra_int(ln, 47, 51)))
    data = np.array(rows, dtype=float).reshape(-1, 5)
    east, north = wind_components_from(data[:, 4] / 10.0, data[:, 3])
    pres, gph, temp, east, north = _complete(data[:, 0], data[:, 1], data[:, 2] / 10.0 + 273.15, east, north)
    ok = np.isfinite(pres) & np.isfinite(gph) & np.isfinite(temp) & np.isfinite(east)
    ok &= _first_of_each_height(np.where(ok, gph, np.nan))
    notes = [] if time is None else [f"IGRA sounding of {when}Z, the nearest to the launch time"]
    return Profile(geometric_from_geopotential_height_m(gph[ok]), east[ok], north[ok], temp[ok], pres[ok],
                   source=f"{path} ({station})", latitude_deg=lat, longitude_deg=lon, time=when, notes=notes)
