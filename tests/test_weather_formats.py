"""Weather files in the layouts the real sources write them: a GFS 0.25 deg
pressure-level netCDF as NOMADS' GrADS Data Server serves it (and as Unidata's
THREDDS writes it), a GFS GRIB2 file (through cfgrib, when ecCodes is
installed), and University of Wyoming and IGRA 2 radiosonde text with their
exact headers, column widths and missing-value markers."""

from __future__ import annotations

import datetime as dt
import sys

import numpy as np
import pytest

xr = pytest.importorskip("xarray", reason="the weather extra (xarray) is not installed")

import sdps  # noqa: E402
from sdps import weather  # noqa: E402
from sdps.weather.grid import decode_time  # noqa: E402
from sdps.weather.profile import R0_GEOPOTENTIAL_M  # noqa: E402

# GFS 0.25 deg: the 41 levels of NOMADS' gfs_0p25 "lev" axis, mb.
GFS_LEVELS_MB = np.array([1000, 975, 950, 925, 900, 850, 800, 750, 700, 650, 600, 550, 500, 450, 400, 350, 300,
                          250, 200, 150, 100, 70, 50, 40, 30, 20, 15, 10, 7, 5, 3, 2, 1, 0.7, 0.4, 0.2, 0.1,
                          0.07, 0.04, 0.02, 0.01], dtype=float)
NDRT = (41.775447, -86.572467)
LATS = np.array([41.5, 41.75, 42.0, 42.25])                 # ascending, as GrADS serves them
LONS = np.array([273.0, 273.25, 273.5, 273.75])             # 0 to 360
RUN = dt.datetime(2026, 12, 17, 0)
HOURS = np.array([0.0, 3.0, 6.0])                           # 3-hourly, as gfs_0p25 "time"
FILL = np.float32(9.999e20)


def gfs_fields(level_mb, lat, lon, hours):
    """Fields linear in latitude, longitude and time at each level (bilinear and
    linear interpolation reproduce them exactly): geopotential height (gpm), K, m/s."""
    k = np.log(1000.0 / level_mb)
    hgt = 7000.0 * k + 12.0 * (lat - 41.75) - 5.0 * (lon - 273.5) + 3.0 * hours
    tmp = 285.0 - 8.0 * k + 0.4 * (lat - 41.75) + 0.2 * hours
    u = 4.0 + 2.5 * k + 0.8 * (lon - 273.5) - 0.3 * hours
    v = -1.0 + 1.2 * k - 0.6 * (lat - 41.75) + 0.1 * hours
    return hgt, tmp, u, v


def _grid():
    g = np.meshgrid(HOURS, GFS_LEVELS_MB, LATS, LONS, indexing="ij")
    return gfs_fields(g[1], g[2], g[3], g[0])


def grads_days(when: dt.datetime) -> float:
    """'days since 1-1-1 00:00:0.0' of the GrADS Data Server (see test_grads_time_axis_is_decoded)."""
    return when.toordinal() + 1 + (when - dt.datetime(when.year, when.month, when.day)).total_seconds() / 86400.0


def nomads_gfs_file(path):
    """A small box of gfs_0p25 as an OPeNDAP subset saves it (ncks / xarray): the
    variable names, dimensions and attributes of https://nomads.ncep.noaa.gov/dods/gfs_0p25."""
    hgt, tmp, u, v = _grid()
    u = u.astype(np.float32)
    u[:, -1, 1, 1] = np.nan                                    # a missing top-level value (its _FillValue)
    dims = ("time", "lev", "lat", "lon")
    times = np.array([grads_days(RUN + dt.timedelta(hours=h)) for h in HOURS])
    ds = xr.Dataset(
        {"hgtprs": (dims, hgt.astype(np.float32),
                    {"long_name": "** (1000 975 950 925 900.. 7 5 3 2 1) geopotential height [gpm] "}),
         "tmpprs": (dims, tmp.astype(np.float32), {"long_name": "** (1000 975 950 925 900.. 7 5 3 2 1) temperature [k] "}),
         "ugrdprs": (dims, u, {"long_name": "** (1000 975 950 925 900.. 7 5 3 2 1) u-component of wind [m/s] "}),
         "vgrdprs": (dims, v.astype(np.float32),
                     {"long_name": "** (1000 975 950 925 900.. 7 5 3 2 1) v-component of wind [m/s] "})},
        coords={
            "time": ("time", times, {"grads_dim": "t", "grads_mapping": "linear", "grads_size": "3",
                                     "grads_min": "00z17dec2026", "grads_step": "3hr",
                                     "units": "days since 1-1-1 00:00:0.0", "long_name": "time",
                                     "minimum": "00z17dec2026", "maximum": "06z17dec2026",
                                     "resolution": np.float32(0.125)}),
            "lev": ("lev", GFS_LEVELS_MB, {"grads_dim": "z", "grads_mapping": "levels", "units": "millibar",
                                           "long_name": "altitude", "minimum": 1000.0, "maximum": 0.01,
                                           "resolution": np.float32(24.99975)}),
            "lat": ("lat", LATS, {"grads_dim": "y", "grads_mapping": "linear", "grads_size": "721",
                                  "units": "degrees_north", "long_name": "latitude", "minimum": -90.0,
                                  "maximum": 90.0, "resolution": np.float32(0.25)}),
            "lon": ("lon", LONS, {"grads_dim": "x", "grads_mapping": "linear", "grads_size": "1440",
                                  "units": "degrees_east", "long_name": "longitude", "minimum": 0.0,
                                  "maximum": 359.75, "resolution": np.float32(0.25)}),
        },
        attrs={"title": "GFS 0.25 deg starting from 00Z17dec2026, downloaded Dec 17 04:47 UTC",
               "Conventions": "COARDS\nGrADS", "dataType": "Grid",
               "history": "Thu Dec 17 05:02:11 GMT 2026 : imported by GrADS Data Server 2.0"})
    encoding = {n: {"_FillValue": FILL, "missing_value": FILL} for n in ("hgtprs", "tmpprs", "ugrdprs", "vgrdprs")}
    ds.to_netcdf(path, engine="scipy", encoding=encoding)
    return path


def expected_profile(site, hours, levels=GFS_LEVELS_MB):
    lat, lon = site[0], site[1] % 360.0
    hgt, tmp, u, v = gfs_fields(levels, lat, lon, hours)
    z = R0_GEOPOTENTIAL_M * hgt / (R0_GEOPOTENTIAL_M - hgt)     # US 1976 Eq. 19
    return z, tmp, u, v


def test_grads_time_axis_is_decoded():
    # xarray cannot decode "days since 1-1-1" without cftime (the standard calendar is
    # Julian before 1582): sdps decodes it. References: a GrADS Data Server's own pair
    # (NASA GEOS-CF metadata: 739922.3958333334 is "09:30z01nov2026"), and cftime when installed.
    assert decode_time([739922.3958333334], "days since 1-1-1 00:00:0.0")[0] == np.datetime64("2026-11-01T09:30:00")
    v = grads_days(RUN + dt.timedelta(hours=3))
    assert decode_time([v], "days since 1-1-1 00:00:0.0")[0] == np.datetime64("2026-12-17T03:00:00")
    cftime = pytest.importorskip("cftime", reason="cftime (the reference decoder) is not installed")
    for value in (v, 700000.25, 739922.3958333334):
        ref = cftime.num2date(value, "days since 1-1-1 00:00:0.0", calendar="standard")
        got = decode_time([value], "days since 1-1-1 00:00:0.0")[0]
        assert str(got) == ref.strftime("%Y-%m-%dT%H:%M:%S")


@pytest.mark.parametrize("with_cftime", [False, True])
def test_a_nomads_gfs_file_is_read_at_the_site_and_time(tmp_path, monkeypatch, with_cftime):
    # Without cftime sdps decodes the GrADS time axis itself; with it xarray does: the same.
    if with_cftime:
        pytest.importorskip("cftime", reason="cftime is not installed")
    else:
        monkeypatch.setitem(sys.modules, "cftime", None)          # import cftime raises ImportError
    f = nomads_gfs_file(tmp_path / "gfs_0p25_20261217_00z.nc")
    assert weather.file_times(f).tolist() == [np.datetime64(f"2026-12-17T0{h}:00:00") for h in (0, 3, 6)]
    p = weather.read_profile(f, NDRT, "2026-12-17T04:30Z")          # between 03z and 06z
    z, t, u, v = expected_profile(NDRT, 4.5)
    # The top level's wind is the file's _FillValue at one corner: that level is left out.
    keep = slice(0, 40)
    assert p.pressure_pa.size == 40 and p.pressure_pa[-1] == pytest.approx(2.0)   # 0.02 mb
    # Tolerance: the fields are stored as float32 (relative spacing 6e-8), so a value
    # carries up to half a float32 step of each corner: 1e-7 relative, 1e-6 absolute.
    np.testing.assert_allclose(p.altitude_m, z[keep], rtol=1e-7)
    np.testing.assert_allclose(p.temperature_k, t[keep], rtol=1e-7)
    np.testing.assert_allclose(p.wind_east_m_s, u[keep], rtol=1e-7, atol=1e-6)
    np.testing.assert_allclose(p.wind_north_m_s, v[keep], rtol=1e-7, atol=1e-6)
    np.testing.assert_array_equal(p.pressure_pa, GFS_LEVELS_MB[keep] * 100.0)


def test_a_thredds_gfs_file_is_read(tmp_path):
    # Unidata THREDDS (GRIB collections of GFS 0.25 deg): long names, "isobaric" in Pa,
    # latitude descending, "Hour since" the reference time.
    hgt, tmp, u, v = _grid()
    order = slice(None, None, -1)
    dims = ("time", "isobaric", "latitude", "longitude")
    ds = xr.Dataset(
        {"Geopotential_height_isobaric": (dims, hgt[:, :, order].astype(np.float32), {"units": "gpm"}),
         "Temperature_isobaric": (dims, tmp[:, :, order].astype(np.float32), {"units": "K"}),
         "u-component_of_wind_isobaric": (dims, u[:, :, order].astype(np.float32), {"units": "m/s"}),
         "v-component_of_wind_isobaric": (dims, v[:, :, order].astype(np.float32), {"units": "m/s"})},
        coords={"time": ("time", HOURS, {"units": "Hour since 2026-12-17T00:00:00Z", "standard_name": "time"}),
                "isobaric": ("isobaric", GFS_LEVELS_MB * 100.0, {"units": "Pa", "positive": "down"}),
                "latitude": ("latitude", LATS[order], {"units": "degrees_north"}),
                "longitude": ("longitude", LONS, {"units": "degrees_east"}),
                "reftime": ((), 0.0, {"units": "Hour since 2026-12-17T00:00:00Z"})})
    f = tmp_path / "GFS_Global_0p25deg.nc"
    ds.to_netcdf(f, engine="scipy")
    p = weather.read_profile(f, NDRT, "2026-12-17T03:00Z")
    z, t, u_ref, v_ref = expected_profile(NDRT, 3.0)
    np.testing.assert_allclose(p.altitude_m, z, rtol=1e-7)          # float32 storage, as above
    np.testing.assert_allclose(p.wind_east_m_s, u_ref, rtol=1e-7, atol=1e-6)
    np.testing.assert_array_equal(p.pressure_pa, GFS_LEVELS_MB * 100.0)


# ----------------------------------------------------------------------------- GRIB

def gfs_grib_file(path, levels_mb):
    """A GFS pgrb2.0p25 extract written with ecCodes: centre kwbc, latitude from north
    to south, longitude 0 to 360, HGT/TMP/UGRD/VGRD (gh, t, u, v) on isobaric levels;
    like the real file, relative humidity on fewer levels, a level under 1 hPa (coded
    in Pa: cfgrib's isobaricInPa) and a surface field, which the reader must pass over."""
    eccodes = pytest.importorskip("eccodes", reason="ecCodes (pip install 'sdps[grib]') is not installed")
    lats, lons = LATS[::-1], LONS
    g = np.meshgrid(levels_mb, lats, lons, indexing="ij")
    hgt, tmp, u, v = gfs_fields(g[0], g[1], g[2], 6.0)
    grid = dict(Ni=lons.size, Nj=lats.size, jScansPositively=0)
    grid_deg = dict(latitudeOfFirstGridPointInDegrees=float(lats[0]), latitudeOfLastGridPointInDegrees=float(lats[-1]),
                    longitudeOfFirstGridPointInDegrees=float(lons[0]),
                    longitudeOfLastGridPointInDegrees=float(lons[-1]),
                    iDirectionIncrementInDegrees=0.25, jDirectionIncrementInDegrees=0.25)

    def message(f, category, number, surface_type, level_pa, values):
        h = eccodes.codes_grib_new_from_samples("regular_ll_pl_grib2")
        for k, val in dict(centre=7, dataDate=20261217, dataTime=0, forecastTime=6, discipline=0,
                           parameterCategory=category, parameterNumber=number, typeOfFirstFixedSurface=surface_type,
                           **grid).items():
            eccodes.codes_set(h, k, val)
        if surface_type == 100:
            eccodes.codes_set(h, "scaleFactorOfFirstFixedSurface", 0)
            eccodes.codes_set(h, "scaledValueOfFirstFixedSurface", int(round(level_pa)))
        for k, val in grid_deg.items():
            eccodes.codes_set(h, k, val)
        eccodes.codes_set(h, "bitsPerValue", 24)
        eccodes.codes_set_values(h, np.asarray(values, dtype=float).ravel())
        eccodes.codes_write(h, f)
        eccodes.codes_release(h)

    with open(path, "wb") as f:
        message(f, 3, 5, 1, 0, np.full((lats.size, lons.size), 250.0))          # HGT at the surface
        for k, lev in enumerate(levels_mb):
            if lev >= 500:
                message(f, 1, 1, 100, lev * 100, np.full((lats.size, lons.size), 60.0))   # RH, fewer levels
        for (cat, num), field in (((3, 5), hgt), ((0, 0), tmp), ((2, 2), u), ((2, 3), v)):
            for k, lev in enumerate(levels_mb):
                message(f, cat, num, 100, lev * 100, field[k])
        message(f, 0, 0, 100, 40, np.full((lats.size, lons.size), 260.0))         # TMP at 0.4 mb (40 Pa)
    return path


def test_a_gfs_grib2_file_is_read_through_cfgrib(tmp_path):
    pytest.importorskip("cfgrib", reason="cfgrib (pip install 'sdps[grib]') is not installed")
    levels = GFS_LEVELS_MB[GFS_LEVELS_MB >= 100]                  # the troposphere: 21 of the 41 levels
    f = gfs_grib_file(tmp_path / "gfs.t00z.pgrb2.0p25.f006", levels)
    p = weather.read_profile(f, NDRT, "2026-12-17T06:00Z")
    z, t, u, v = expected_profile(NDRT, 6.0, levels)
    # 24-bit simple packing of each message: the step is (field range over the box) / 2^24,
    # under 1e-5 of any field here (ranges under 100): 1e-4 absolute.
    np.testing.assert_allclose(p.altitude_m, z, atol=1e-4 * R0_GEOPOTENTIAL_M / (R0_GEOPOTENTIAL_M - z.max()))
    np.testing.assert_allclose(p.temperature_k, t, atol=1e-4)
    np.testing.assert_allclose(p.wind_east_m_s, u, atol=1e-4)
    np.testing.assert_allclose(p.wind_north_m_s, v, atol=1e-4)
    np.testing.assert_array_equal(p.pressure_pa, levels * 100.0)
    # The time is the forecast's valid time (run 00z + 6 h); another time is an error.
    with pytest.raises(sdps.InputError, match="only time"):
        weather.read_profile(f, NDRT, "2026-12-17T00:00Z")


# ----------------------------------------------------------------------------- radiosondes

KNOT = 1852.0 / 3600.0

# One ascent (DTX White Lake, 2020-02-23 12Z), level by level:
# (pres hPa, hght m, temp C, dwpt C, relh %, mixr g/kg, drct deg, sknt kt); None is a blank cell.
ASCENT = [
    (1000.0, 116, None, None, None, None, None, None),          # below the ground: height only
    (983.0, 329, 2.2, -0.8, 81, 3.63, 210, 10),                 # the surface
    (964.0, 483, 1.0, -1.6, 83, 3.44, None, None),              # a significant temperature level, no wind
    (925.0, 802, 1.0, -4.0, 69, 2.88, 250, 31),
    (850.0, 1458, -3.1, -9.1, 63, 2.20, 260, 37),
    (700.0, 2930, -12.5, -25.5, 33, 0.62, 265, 45),
    (500.0, 5500, -30.1, -41.1, 34, 0.14, None, None),          # wind missing at the top
]


def _cell(value, fmt: str) -> str:
    return " " * 7 if value is None else format(value, fmt)


def wyoming_row(level, speed_column="SKNT", frost=False) -> str:
    pres, hght, temp, dwpt, relh, mixr, drct, sknt = level
    speed = None if sknt is None else (sknt if speed_column == "SKNT" else round(sknt * KNOT, 1))
    cells = [_cell(pres, "7.1f"), _cell(hght, "7d"), _cell(temp, "7.1f"), _cell(dwpt, "7.1f")]
    if frost:
        cells += [_cell(dwpt, "7.1f")]
    cells += [_cell(relh, "7d")]
    if frost:
        cells += [_cell(relh, "7d")]
    cells += [_cell(mixr, "7.2f"), _cell(drct, "7d"), _cell(speed, "7d" if speed_column == "SKNT" else "7.1f"),
              _cell(None if temp is None else 276.8, "7.1f"), _cell(None if temp is None else 286.9, "7.1f"),
              _cell(None if temp is None else 277.4, "7.1f")]
    return "".join(cells)


def wyoming_page(speed_column="SKNT", frost=False) -> str:
    """The page weather.uwyo.edu serves for TYPE=TEXT:LIST, saved as is: the classic
    page (knots, a station block after the table) or the newer one (SPED in m/s, an
    HTML table of indices after it)."""
    names = ["PRES", "HGHT", "TEMP", "DWPT"] + (["FRPT"] if frost else []) + ["RELH"] + (["RELI"] if frost else []) \
        + ["MIXR", "DRCT", speed_column, "THTA", "THTE", "THTV"]
    dashes = "-" * 7 * len(names)
    if speed_column == "SKNT" and not frost:
        units = "    hPa     m      C      C      %    g/kg    deg   knot     K      K      K "
    elif speed_column == "SPED" and not frost:
        units = "    hPa      m      C      C      %   g/kg    deg    m/s      K      K      K"
    else:
        units = "".join(f"{u:>7}" for u in ["hPa", "m", "C", "C", "C", "%", "%", "g/kg", "deg", "knot", "K", "K", "K"])
    rows = [wyoming_row(level, speed_column, frost) for level in ASCENT]
    title = "<H2>72632 DTX White Lake Observations at 12Z 23 Feb 2020</H2>"
    table = [dashes, "".join(f"{n:>7}" for n in names), units, dashes, *rows]
    if speed_column == "SPED":
        lines = ["<HTML><BODY>", title, "<PRE>", *table, "</PRE>", "<TABLE>",
                 "<TR><TD>PWAT</TD><TD>Precipitable water</TD><TD>8.31</TD><TD>millimeter</TD></TR>",
                 "<TR><TD>LCLP</TD><TD>Lifted Condensation Level</TD><TD>948.0</TD><TD>hectopascal</TD></TR>",
                 "</TABLE>", "</BODY></HTML>"]
    else:
        lines = ['<HTML>', '<TITLE>University of Wyoming - Radiosonde Data</TITLE>',
                 '<LINK REL="StyleSheet" HREF="/resources/select.css" TYPE="text/css">', '<BODY BGCOLOR="white">',
                 title, '<PRE>', *table,
                 '</PRE><H3>Station information and sounding indices</H3><PRE>',
                 '                         Station identifier: DTX',
                 '                             Station number: 72632',
                 '                           Observation time: 200223/1200',
                 '                           Station latitude: 42.70',
                 '                          Station longitude: -83.47',
                 '                          Station elevation: 329.0',
                 '                            Showalter index: 12.55',
                 '</PRE>', '<P>Description of the ',
                 '<A HREF="/upperair/columns.html">sounding columns and indices</A>.', '<P>', '</BODY></HTML>']
    return "\n".join(lines) + "\n"


def test_a_wyoming_page_is_read_with_its_blank_cells(tmp_path):
    page = wyoming_page()
    # The columns are 7 characters wide, the header right-aligned over them.
    header = next(ln for ln in page.splitlines() if ln.lstrip().startswith("PRES"))
    assert header.index("HGHT") == 10 and header.index("SKNT") == 52
    f = tmp_path / "72632_2020022312.html"
    f.write_text(page)
    p = weather.read_profile(f, NDRT)
    # The 1000 hPa row (below the ground, height only) and the 500 hPa row (no wind, and
    # above the last wind: nothing to fill it from) are left out.
    assert p.pressure_pa.tolist() == [98300.0, 96400.0, 92500.0, 85000.0, 70000.0]
    assert str(p.time) == "2020-02-23T12:00:00" and p.latitude_deg == pytest.approx(42.70)
    # 964 hPa has no wind: linear in height between 983 and 925 hPa (closed form).
    w = (483 - 329) / (802 - 329)
    e0, e1 = (-s * KNOT * np.sin(np.radians(d)) for s, d in ((10, 210), (31, 250)))
    h964 = 483 * R0_GEOPOTENTIAL_M / (R0_GEOPOTENTIAL_M - 483)
    assert p.altitude_m[1] == pytest.approx(h964, rel=1e-12)
    assert p.wind_east_m_s[1] == pytest.approx(e0 + w * (e1 - e0), rel=1e-12)
    assert p.temperature_k[1] == pytest.approx(274.15, rel=1e-12)


@pytest.mark.parametrize("speed_column,frost", [("SPED", False), ("SKNT", True)])
def test_the_newer_wyoming_columns_give_the_same_profile(tmp_path, speed_column, frost):
    # The newer server writes SPED (m/s, to 0.1) instead of SKNT and can add FRPT and RELI:
    # the same ascent to the rounding of SPED (0.05 m/s).
    a, b = tmp_path / "knots.txt", tmp_path / "other.txt"
    a.write_text(wyoming_page())
    b.write_text(wyoming_page(speed_column, frost))
    pa, pb = weather.read_profile(a, NDRT), weather.read_profile(b, NDRT)
    np.testing.assert_array_equal(pa.pressure_pa, pb.pressure_pa)
    np.testing.assert_allclose(pb.speed_m_s, pa.speed_m_s, atol=0.05 + 1e-12)


def igra_header(station, when: dt.datetime, nlev, lat, lon, hour=None, reltime=None,
                p_src="ncdc-gts", np_src="ncdc-gts") -> str:
    """An IGRA 2 header record, column by column from igra2-data-format.txt."""
    hh = when.hour if hour is None else hour
    rel = reltime if reltime is not None else when.hour * 100 + 15
    return (f"#{station:<11s} {when.year:4d} {when.month:02d} {when.day:02d} {hh:02d} {rel:04d} {nlev:4d} "
            f"{p_src:<8s} {np_src:<8s} {int(round(lat * 1e4)):7d} {int(round(lon * 1e4)):8d}")


def igra_record(lvltyp, press_pa, gph_m, temp_c10, wdir, wspd10, etime=-9999, rh10=-9999, dpdp10=-9999,
                pflag=" ", zflag=" ", tflag=" ") -> str:
    """An IGRA 2 data record, column by column from igra2-data-format.txt."""
    return (f"{lvltyp:2s} {etime:5d} {press_pa:6d}{pflag}{gph_m:5d}{zflag}{temp_c10:5d}{tflag}{rh10:5d} "
            f"{dpdp10:5d} {wdir:5d} {wspd10:5d}")


def igra_file() -> str:
    def kt10(kt):
        return int(round(kt * KNOT * 10))

    lines = []
    earlier = [igra_record("21", 98500, 329, 60, 180, 30, pflag="B", zflag="B", tflag="B"),
               igra_record("10", 92500, 810, 20, 200, 80, pflag=" ", zflag="B", tflag="B")]
    lines.append(igra_header("USM00072632", dt.datetime(2020, 2, 23, 0), len(earlier), 42.6997, -83.4717))
    lines += earlier
    levels = [
        igra_record("21", 98300, 329, 22, 210, kt10(10), etime=0, rh10=810, dpdp10=30, pflag="B", zflag="B",
                    tflag="B"),
        igra_record("20", 96400, -9999, 10, 230, 100, etime=31, pflag="B", tflag="B"),   # no height
        igra_record("10", 92500, 802, 10, 250, kt10(31), etime=104, pflag=" ", zflag="B", tflag="B"),
        igra_record("30", -9999, 1200, -9999, 255, 175, etime=-9999),                    # height-only wind level
        igra_record("10", 85000, 1458, -31, 260, kt10(37), etime=212, pflag=" ", zflag="B", tflag="B"),
        igra_record("20", 80000, -9999, -8888, 262, 200, etime=250),                     # T removed by QC
        igra_record("10", 70000, 2930, -125, 265, kt10(45), etime=412, pflag=" ", zflag="B", tflag="B"),
        igra_record("10", 50000, 5500, -301, -9999, -9999, etime=801, pflag=" ", zflag="B", tflag="B"),
    ]
    lines.append(igra_header("USM00072632", dt.datetime(2020, 2, 23, 12), len(levels), 42.6997, -83.4717,
                             reltime=1102))
    lines += levels
    return "\n".join(lines) + "\n"


def test_igra_records_sit_in_their_documented_columns():
    # igra2-data-format.txt, 1-based inclusive columns: the helpers above write exactly these.
    h = igra_header("USM00072632", dt.datetime(2020, 2, 23, 12), 8, 42.6997, -83.4717, reltime=1102)
    assert (h[0], h[1:12], h[13:17], h[18:20], h[21:23], h[24:26], h[27:31], h[32:36], h[37:45], h[46:54],
            h[55:62], h[63:71]) == ("#", "USM00072632", "2020", "02", "23", "12", "1102", "   8", "ncdc-gts",
                                    "ncdc-gts", " 426997", " -834717")
    r = igra_record("20", 96400, -9999, 10, 230, 100, etime=31, pflag="B", tflag="B")
    assert (r[0], r[1], r[3:8], r[9:15], r[15], r[16:21], r[22:27], r[27], r[40:45], r[46:51]) == (
        "2", "0", "   31", " 96400", "B", "-9999", "   10", "B", "  230", "  100")


def test_an_igra_file_is_read_with_its_missing_values_filled(tmp_path):
    f = tmp_path / "USM00072632-data.txt"
    f.write_text(igra_file())
    p = weather.read_profile(f, NDRT, "2020-02-23T11:00Z")       # the 12Z sounding is the nearest
    assert str(p.time) == "2020-02-23T12:00:00"
    assert p.latitude_deg == pytest.approx(42.6997) and p.longitude_deg == pytest.approx(-83.4717)
    # Every level with a wind is kept; 500 hPa (no wind, above the last one) is left out.
    z_gpm = np.array([329.0, np.nan, 802.0, 1200.0, 1458.0, np.nan, 2930.0])
    lnp = np.log([98300.0, 96400.0, 92500.0, np.nan, 85000.0, 80000.0, 70000.0])
    # References (closed forms of the stated rules): the 964 hPa height linear in ln p
    # between 983 and 925 hPa; the 1200 m pressure log-linear in height between 925 and
    # 850 hPa; the 800 hPa height between 850 and 700 hPa, and its temperature linear in
    # height between theirs (-3.1 and -12.5 C).
    z_gpm[1] = 329 + (lnp[1] - lnp[0]) / (lnp[2] - lnp[0]) * (802 - 329)
    z_gpm[5] = 1458 + (lnp[5] - lnp[4]) / (lnp[6] - lnp[4]) * (2930 - 1458)
    p1200 = np.exp(lnp[2] + (1200 - 802) / (1458 - 802) * (lnp[4] - lnp[2]))
    t800 = 273.15 - 3.1 + (z_gpm[5] - 1458) / (2930 - 1458) * (-12.5 + 3.1)
    np.testing.assert_allclose(p.altitude_m, R0_GEOPOTENTIAL_M * z_gpm / (R0_GEOPOTENTIAL_M - z_gpm), rtol=1e-12)
    np.testing.assert_allclose(p.pressure_pa, [98300.0, 96400.0, 92500.0, p1200, 85000.0, 80000.0, 70000.0],
                               rtol=1e-12)
    assert p.temperature_k[5] == pytest.approx(t800, rel=1e-12)
    assert p.speed_m_s[3] == pytest.approx(17.5, rel=1e-12)         # WSPD 175 = 17.5 m/s
    assert p.from_deg[3] == pytest.approx(255.0, abs=1e-9)
    # The same ascent as the Wyoming page: knots there, tenths of m/s here (0.05 m/s).
    wy = tmp_path / "wyoming.html"
    wy.write_text(wyoming_page())
    q = weather.read_profile(wy, NDRT)
    common = np.isin(p.pressure_pa, q.pressure_pa)
    np.testing.assert_allclose(p.speed_m_s[common & (p.pressure_pa != 96400.0)],
                               q.speed_m_s[np.isin(q.pressure_pa, p.pressure_pa[common & (p.pressure_pa != 96400.0)])],
                               atol=0.05 + 1e-12)


def test_a_site_across_the_seam_of_a_global_grid_is_interpolated(tmp_path):
    # NCEP/NCAR Reanalysis names (hgt, air, uwnd, vwnd) on its global 2.5 deg grid, longitude
    # 0 to 357.5: a site at -1.1 deg (358.9) lies between the last column and the first.
    lons = np.arange(0.0, 360.0, 2.5)
    lats = np.array([52.5, 50.0])
    levels = np.array([1000.0, 850.0, 700.0])
    k = np.log(1000.0 / levels)[:, None, None]
    phase = np.radians(lons)[None, None, :]
    hgt = np.broadcast_to(7000.0 * k + 10.0 * np.cos(phase) + 0.0 * lats[None, :, None], (3, 2, lons.size))
    uwnd = np.broadcast_to(5.0 + 3.0 * np.sin(phase) + 0.0 * lats[None, :, None], (3, 2, lons.size))
    dims = ("level", "lat", "lon")
    ds = xr.Dataset({"hgt": (dims, hgt), "air": (dims, np.broadcast_to(280.0 - 8.0 * k, (3, 2, lons.size))),
                     "uwnd": (dims, uwnd), "vwnd": (dims, np.zeros((3, 2, lons.size)))},
                    coords={"level": ("level", levels, {"units": "millibar"}), "lat": lats, "lon": lons})
    f = tmp_path / "ncep_reanalysis.nc"
    ds.to_netcdf(f, engine="scipy")
    p = weather.read_profile(f, (51.0, -1.1))
    # Reference: linear between 357.5 deg and 360 = 0 deg, weight (358.9 - 357.5) / 2.5.
    w = 1.4 / 2.5
    u_ref = (1 - w) * (5.0 + 3.0 * np.sin(np.radians(357.5))) + w * 5.0
    np.testing.assert_allclose(p.wind_east_m_s, u_ref, rtol=1e-12)
    h_ref = 7000.0 * np.log(1000.0 / levels) + (1 - w) * 10.0 * np.cos(np.radians(357.5)) + w * 10.0
    np.testing.assert_allclose(p.altitude_m, R0_GEOPOTENTIAL_M * h_ref / (R0_GEOPOTENTIAL_M - h_ref), rtol=1e-12)
