"""Gridded pressure-level files through xarray: ERA5 (old and new download
layouts), GFS / NOAA forecasts (netCDF or GRIB), in netCDF3, netCDF4/HDF5 or GRIB.

A file is recognised by its variables, whatever its layout:

===============  ===============================================================
quantity         variable names (first found)
===============  ===============================================================
geopotential     ``z`` (m^2/s^2, ERA5); or geopotential height ``gh``, ``hgtprs``,
                 ``hgt``, ``HGT`` (gpm, GFS)
temperature      ``t``, ``tmpprs``, ``tmp``, ``air``, ``TMP`` (K)
wind east        ``u``, ``ugrdprs``, ``ugrd``, ``uwnd``, ``UGRD`` (m/s)
wind north       ``v``, ``vgrdprs``, ``vgrd``, ``vwnd``, ``VGRD`` (m/s)
===============  ===============================================================

with dimensions ``time`` or ``valid_time`` (or a forecast ``step`` with a
``valid_time`` coordinate), ``level``, ``pressure_level``, ``isobaricInhPa``,
``lev`` or ``plev`` (hPa or Pa, by its units), ``latitude``/``lat``,
``longitude``/``lon`` (either -180..180 or 0..360), and an optional ensemble
dimension ``number``, ``member`` or ``ens``.

Interpolation to the site: bilinear in latitude and longitude between the four
surrounding grid points, then linear in time between the two times around the
launch (both exact for fields linear in each coordinate). Each pressure level
gives one row: its geopotential, converted to geometric altitude (US 1976 Eq.
19), its temperature, its pressure and its wind.
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Sequence

import numpy as np

from sdps.errors import FileFormatError, InputError
from sdps.weather.profile import G0_M_S2, Profile, geometric_from_geopotential_height_m

__all__ = ["open_dataset", "GridFile", "file_kind"]

GEOPOTENTIAL = ("z",)
GEOPOTENTIAL_HEIGHT = ("gh", "hgtprs", "hgt", "HGT", "geopotential_height", "Geopotential_height_isobaric")
TEMPERATURE = ("t", "tmpprs", "tmp", "air", "TMP", "temperature", "Temperature_isobaric")
WIND_EAST = ("u", "ugrdprs", "ugrd", "uwnd", "UGRD", "u_component_of_wind", "u-component_of_wind_isobaric")
WIND_NORTH = ("v", "vgrdprs", "vgrd", "vwnd", "VGRD", "v_component_of_wind", "v-component_of_wind_isobaric")
TIME = ("valid_time", "time", "time1", "time2", "time3")
LEVEL = ("pressure_level", "level", "isobaricInhPa", "lev", "plev", "isobaric", "isobaric1", "isobaric2",
         "isobaric3")
LATITUDE = ("latitude", "lat")
LONGITUDE = ("longitude", "lon")
MEMBER = ("number", "member", "ens", "realization")

EXTRAS_HINT = "pip install 'sdps[weather]'"


def file_kind(path: Path) -> str:
    """'netcdf3', 'hdf5', 'grib' or 'text' from the file's first bytes."""
    try:
        with open(path, "rb") as f:
            head = f.read(8)
    except OSError as exc:
        raise InputError(f"weather file {str(path)!r} cannot be read: {exc}", path=str(path)) from exc
    if head.startswith(b"CDF\x01") or head.startswith(b"CDF\x02") or head.startswith(b"CDF\x05"):
        return "netcdf3"
    if head.startswith(b"\x89HDF"):
        return "hdf5"
    if head.startswith(b"GRIB"):
        return "grib"
    return "text"


def _import_xarray():
    try:
        import xarray as xr
    except ImportError as exc:
        raise InputError(f"reading weather files needs xarray: {EXTRAS_HINT}") from exc
    return xr


def _have(module: str) -> bool:
    import importlib.util

    return importlib.util.find_spec(module) is not None


def open_dataset(path) -> "xarray.Dataset":  # noqa: F821
    """Opens a netCDF3, netCDF4/HDF5 or GRIB file with the engine it needs; a
    missing optional dependency is a one-line error naming the extra to install."""
    path = Path(path)
    if not path.exists():
        raise InputError(f"weather file {str(path)!r} does not exist", path=str(path))
    kind = file_kind(path)
    xr = _import_xarray()
    if kind == "netcdf3":
        engines = [e for e in ("netcdf4", "scipy") if _have("netCDF4" if e == "netcdf4" else "scipy")]
        if not engines:
            raise InputError(f"{path}: a netCDF3 file needs scipy or netCDF4: {EXTRAS_HINT}", path=str(path))
    elif kind == "hdf5":
        engines = []
        if _have("netCDF4"):
            engines.append("netcdf4")
        if _have("h5netcdf") and _have("h5py"):
            engines.append("h5netcdf")
        if not engines:
            raise InputError(f"{path}: a netCDF4/HDF5 file needs h5netcdf with h5py, or netCDF4: {EXTRAS_HINT}",
                             path=str(path))
    elif kind == "grib":
        if not _have("cfgrib"):
            raise InputError(f"{path}: a GRIB file needs cfgrib (with ecCodes): pip install 'sdps[grib]'",
                             path=str(path))
        return _open_grib(xr, path)
    else:
        raise FileFormatError(f"{path}: not a netCDF or GRIB file (a radiosonde text file is read by "
                              "sdps.weather.read_profile)", path=str(path))
    last = None
    for engine in engines:
        try:
            return xr.open_dataset(path, engine=engine)
        except ValueError as exc:
            if "decode time" not in str(exc):
                last = exc
                continue
            # GrADS Data Server files (NOMADS GFS/GEFS over OPeNDAP) count "days since
            # 1-1-1 00:00:0.0" in the standard calendar, which xarray decodes only with
            # cftime: decode those axes here instead.
            try:
                return decode_time_axes(xr.open_dataset(path, engine=engine, decode_times=False))
            except Exception as exc2:  # try the next engine
                last = exc2
        except Exception as exc:  # try the next engine
            last = exc
    raise FileFormatError(f"{path}: cannot be read as netCDF ({last})", path=str(path))


_UNIT_SECONDS = {"day": 86400.0, "days": 86400.0, "hour": 3600.0, "hours": 3600.0, "minute": 60.0,
                 "minutes": 60.0, "second": 1.0, "seconds": 1.0}


def _julian_to_gregorian_days(year: int, month: int, day: int) -> np.datetime64:
    """The proleptic Gregorian date of a Julian-calendar date (through its Julian Day
    Number; Richards, "Mapping Time", 1998): the CF "standard" calendar is Julian
    before 1582-10-15, so its "1-1-1" is proleptic Gregorian 0000-12-30."""
    a = (14 - month) // 12
    y = year + 4800 - a
    m = month + 12 * a - 3
    jdn = day + (153 * m + 2) // 5 + 365 * y + y // 4 - 32083
    return np.datetime64("1970-01-01", "D") + np.timedelta64(jdn - 2440588, "D")


def decode_time(values, units: str, calendar: str | None = None) -> np.ndarray:
    """CF times ``<unit> since <reference>`` as datetime64[s], for the standard,
    gregorian and proleptic_gregorian calendars (any reference date)."""
    m = re.fullmatch(r"\s*(\w+)\s+since\s+(\d{1,4})-(\d{1,2})-(\d{1,2})(?:[ T](\d{1,2}):(\d{1,2})(?::([\d.]+))?)?"
                     r"\s*(Z|UTC|[+-]00:?00)?\s*", str(units))
    if not m or m.group(1).lower() not in _UNIT_SECONDS:
        raise FileFormatError(f"time units {units!r}: expected '<days|hours|minutes|seconds> since YYYY-MM-DD'")
    year, month, day = int(m.group(2)), int(m.group(3)), int(m.group(4))
    cal = (calendar or "standard").lower()
    if cal in ("standard", "gregorian") and (year, month, day) < (1582, 10, 15):
        ref = _julian_to_gregorian_days(year, month, day)
    elif cal in ("standard", "gregorian", "proleptic_gregorian"):
        ref = np.datetime64(f"{year:04d}-{month:02d}-{day:02d}", "D")
    else:
        raise FileFormatError(f"time calendar {calendar!r}: sdps reads the standard and proleptic_gregorian calendars")
    seconds = int(m.group(5) or 0) * 3600 + int(m.group(6) or 0) * 60 + float(m.group(7) or 0.0)
    offset = np.round(np.asarray(values, dtype=float) * _UNIT_SECONDS[m.group(1).lower()] + seconds)
    return ref.astype("datetime64[s]") + offset.astype("int64").astype("timedelta64[s]")


def decode_time_axes(ds):
    """Decodes the time coordinates of a dataset opened with ``decode_times=False``."""
    for name in list(ds.coords) + list(ds.data_vars):
        units = str(ds[name].attrs.get("units", ""))
        if " since " in units and (name in TIME or name in ("reftime", "step") or name.startswith("time")):
            decoded = decode_time(ds[name].values, units, ds[name].attrs.get("calendar"))
            ds = ds.assign_coords({name: (ds[name].dims, decoded)}) if name in ds.coords else ds.assign(
                {name: (ds[name].dims, decoded)})
    return ds


#: GRIB short names of the fields a profile needs (ecCodes parameter database).
GRIB_SHORT_NAMES = ("gh", "z", "t", "u", "v")


def _open_grib(xr, path: Path):
    """The pressure-level fields of a GRIB file. A GFS file holds other fields on other
    level sets (humidity, vertical velocity, ozone) that cfgrib cannot put in the same
    hypercube (it would skip whichever came second), so only the short names a profile
    needs are read: in one pass, else one short name at a time, merged on their
    common levels."""

    def one(names):
        return xr.open_dataset(path, engine="cfgrib", indexpath="",
                               backend_kwargs={"filter_by_keys": {"typeOfLevel": "isobaricInhPa", "shortName": names}})

    try:
        ds = one(list(GRIB_SHORT_NAMES))
        if all(any(n in ds.data_vars for n in group) for group in (("gh", "z"), ("t",), ("u",), ("v",))):
            return ds
    except Exception:  # cfgrib raises many kinds: read the fields one by one below
        pass
    parts = []
    for short in GRIB_SHORT_NAMES:
        try:
            ds = one(short)
        except Exception as exc:  # cfgrib raises many kinds
            if "ecCodes" in str(exc) or "eccodes" in str(exc):
                raise InputError(f"{path}: a GRIB file needs the ecCodes library ({exc}): pip install 'sdps[grib]'",
                                 path=str(path)) from exc
            raise FileFormatError(f"{path}: cannot be read as GRIB pressure levels ({exc})", path=str(path)) from exc
        if ds.data_vars:
            parts.append(ds)
    if not parts:
        raise FileFormatError(f"{path}: no GRIB pressure-level field ({', '.join(GRIB_SHORT_NAMES)} on "
                              "isobaricInhPa)", path=str(path))
    return xr.merge(parts, join="inner", compat="override", combine_attrs="override")


def _find(ds, names: Sequence[str], what: str, path) -> str:
    for n in names:
        if n in ds.variables:
            return n
    raise FileFormatError(f"{path}: no {what} variable (looked for {', '.join(names)}); "
                          f"the file has {', '.join(map(str, ds.variables))}", path=str(path))


def _optional(ds, names: Sequence[str]) -> str | None:
    return next((n for n in names if n in ds.dims or n in ds.coords), None)


def _to_utc(time) -> np.datetime64:
    """A launch time (ISO 8601 text, datetime or datetime64) as naive UTC datetime64[s]."""
    import pandas as pd

    try:
        ts = pd.Timestamp(time)
    except (TypeError, ValueError) as exc:
        raise InputError(f"time = {time!r}: expected an ISO 8601 time such as 2020-02-22T13:00:00Z",
                         key="time", value=str(time), expected="an ISO 8601 UTC time") from exc
    if ts.tzinfo is not None:
        ts = ts.tz_convert("UTC").tz_localize(None)
    return np.datetime64(ts.to_datetime64(), "s")


class GridFile:
    """A pressure-level file opened and mapped to its quantities."""

    def __init__(self, path) -> None:
        self.path = Path(path)
        ds = open_dataset(self.path)
        if "step" in ds.dims and "valid_time" in ds.coords and ds["valid_time"].dims == ("step",):
            ds = ds.swap_dims({"step": "valid_time"})
        self.ds = ds
        p = self.path
        self.lat = _find(ds, LATITUDE, "latitude", p)
        self.lon = _find(ds, LONGITUDE, "longitude", p)
        self.level = _find(ds, LEVEL, "pressure level", p)
        self.time = next((n for n in TIME if n in ds.dims), None)
        self.member = next((n for n in MEMBER if n in ds.dims), None)
        if "z" in ds.variables and ds["z"].ndim >= 3:
            self.geo, self.geo_scale = "z", 1.0 / G0_M_S2
        else:
            self.geo, self.geo_scale = _find(ds, GEOPOTENTIAL_HEIGHT, "geopotential", p), 1.0
        self.t = _find(ds, TEMPERATURE, "temperature", p)
        self.u = _find(ds, WIND_EAST, "eastward wind", p)
        self.v = _find(ds, WIND_NORTH, "northward wind", p)
        units = str(ds[self.level].attrs.get("units", "")).strip().lower()
        levels = np.asarray(ds[self.level].values, dtype=float)
        if units in ("pa", "pascal", "pascals"):
            self.level_to_pa = 1.0
        elif units in ("hpa", "mb", "mbar", "millibars", "millibar"):
            self.level_to_pa = 100.0
        else:
            self.level_to_pa = 1.0 if np.nanmax(levels) > 2000.0 else 100.0
        self.levels_pa = levels * self.level_to_pa

    # ------------------------------------------------------------------
    def times(self) -> np.ndarray:
        """The file's times (datetime64[s]); one NaT-free entry for a file without a time axis."""
        if self.time is None:
            scalar = next((n for n in TIME if n in self.ds.coords), None)
            return np.array([self.ds[scalar].values if scalar else np.datetime64("NaT")], dtype="datetime64[s]")
        return np.asarray(self.ds[self.time].values, dtype="datetime64[s]")

    def members(self) -> np.ndarray:
        if self.member is None:
            return np.array([0])
        return np.asarray(self.ds[self.member].values)

    def _site_longitude(self, lon: float) -> float:
        grid = np.asarray(self.ds[self.lon].values, dtype=float)
        if grid.min() >= 0.0 and lon < 0.0:
            return lon % 360.0
        if grid.max() <= 180.0 and lon > 180.0:
            return lon - 360.0
        return lon

    @staticmethod
    def _bracket(axis: np.ndarray, x: float, name: str, what: str, path) -> tuple[int, int, float]:
        """Indices i, j and weight w with x = (1 - w) axis[i] + w axis[j] (axis in any order)."""
        a = np.asarray(axis, dtype=float)
        lo, hi = float(np.nanmin(a)), float(np.nanmax(a))
        if not (lo - 1e-9 <= x <= hi + 1e-9):
            raise InputError(f"{path}: the {what} {x:g} is outside the file's {name} range [{lo:g}, {hi:g}]",
                             key=name, value=f"{x:g}", expected=f"from {lo:g} to {hi:g}")
        order = np.argsort(a)
        s = a[order]
        if s.size == 1:
            return int(order[0]), int(order[0]), 0.0
        k = int(np.clip(np.searchsorted(s, x, side="right") - 1, 0, s.size - 2))
        w = (x - s[k]) / (s[k + 1] - s[k])
        return int(order[k]), int(order[k + 1]), float(np.clip(w, 0.0, 1.0))

    def _bracket_longitude(self, lon: float) -> tuple[int, int, float]:
        """As :meth:`_bracket`, and across the seam of a global grid (0 to 360 - step, or
        -180 to 180 - step): a site between its last and first columns is between them."""
        grid = np.asarray(self.ds[self.lon].values, dtype=float)
        lo, hi = float(np.nanmin(grid)), float(np.nanmax(grid))
        if grid.size > 2 and not (lo - 1e-9 <= lon <= hi + 1e-9):
            step = float(np.median(np.abs(np.diff(np.sort(grid)))))
            if abs(hi - lo + step - 360.0) < 1e-6 * 360.0:
                x = (lon - hi) % 360.0                     # degrees east of the last column
                return int(np.argmax(grid)), int(np.argmin(grid)), float(x / step)
        return self._bracket(grid, lon, self.lon, "site longitude", self.path)

    def _at_site(self, name: str, lat: float, lon: float, itime: int | None, member_index: int | None):
        """A variable bilinearly interpolated to (lat, lon): an array by level."""
        da = self.ds[name]
        if self.time is not None and self.time in da.dims:
            da = da.isel({self.time: itime})
        if self.member is not None and self.member in da.dims:
            da = da.isel({self.member: member_index})
        i0, i1, wy = self._bracket(self.ds[self.lat].values, lat, self.lat, "site latitude", self.path)
        j0, j1, wx = self._bracket_longitude(lon)
        da = da.transpose(self.level, self.lat, self.lon)
        vals = np.asarray(da.isel({self.lat: [i0, i1], self.lon: [j0, j1]}).values, dtype=float)
        return ((1 - wy) * ((1 - wx) * vals[:, 0, 0] + wx * vals[:, 0, 1])
                + wy * ((1 - wx) * vals[:, 1, 0] + wx * vals[:, 1, 1]))

    def profile(self, latitude_deg: float, longitude_deg: float, time=None, member: int | None = None) -> Profile:
        """The profile at the site, interpolated in time to `time` (default: the
        file's only time); `member` is the ensemble member (by its value in the
        file's member coordinate; default the first)."""
        lat = float(latitude_deg)
        lon = self._site_longitude(float(longitude_deg))
        times = self.times()
        if time is None:
            if times.size != 1:
                raise InputError(f"{self.path}: the file has {times.size} times "
                                 f"({times[0]}Z to {times[-1]}Z): give the launch time",
                                 key="time", expected="an ISO 8601 UTC time")
            t = times[0]
            pairs = [(0, 1.0)]
        else:
            t = _to_utc(time)
            if times.size == 1:
                if np.isnat(times[0]) or times[0] == t:
                    pairs = [(0, 1.0)]
                else:
                    raise InputError(f"{self.path}: time {t}Z is not the file's only time {times[0]}Z",
                                     key="time", value=str(t), expected=f"{times[0]}Z")
            else:
                secs = (times - times[0]).astype("timedelta64[s]").astype(float)
                x = float((t - times[0]).astype("timedelta64[s]").astype(float))
                i0, i1, w = self._bracket(secs, x, "time", "launch time", self.path)
                pairs = [(i0, 1.0 - w), (i1, w)] if i0 != i1 else [(i0, 1.0)]
        member_index = None
        members = self.members()
        if self.member is not None:
            if member is None:
                member_index = 0
            else:
                hits = np.nonzero(members == member)[0]
                if hits.size == 0:
                    raise InputError(f"{self.path}: no ensemble member {member}; the file has "
                                     f"{members.min()} to {members.max()}", key="member", value=str(member))
                member_index = int(hits[0])
        fields = {}
        for key, name in (("geo", self.geo), ("t", self.t), ("u", self.u), ("v", self.v)):
            fields[key] = sum(w * self._at_site(name, lat, lon, i, member_index) for i, w in pairs if w > 0.0)
        altitude = geometric_from_geopotential_height_m(fields["geo"] * self.geo_scale)
        return Profile(altitude, fields["u"], fields["v"], fields["t"], self.levels_pa.copy(),
                       source=str(self.path), latitude_deg=lat, longitude_deg=float(longitude_deg), time=t,
                       member=None if member_index is None else int(members[member_index]))
