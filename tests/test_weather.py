"""Weather files: a synthetic ERA5-like file read back exactly, the real ERA5
files of ../shared interpolated at the Bella Lui and NDRT sites, radiosonde
text, the profile CSV flown by the core, and the `sdps weather` command."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

xr = pytest.importorskip("xarray", reason="the weather extra (xarray) is not installed")

import sdps  # noqa: E402
from sdps import weather  # noqa: E402
from sdps.weather.profile import (  # noqa: E402
    G0_M_S2,
    R0_GEOPOTENTIAL_M,
    Profile,
    geopotential_height_from_geometric_m,
)

SHARED = Path(__file__).resolve().parents[1].parent / "shared" / "validation" / "weather"
if not SHARED.exists():
    SHARED = Path("/work/shared/validation/weather")
needs_shared = pytest.mark.skipif(not SHARED.exists(), reason="../shared/validation/weather is absent")

BELLA_LUI = (47.213476, 9.003336)
NDRT = (41.775447, -86.572467)

LEVELS_HPA = np.array([1000.0, 925.0, 850.0, 700.0, 500.0])
LATS = np.array([48.0, 47.75, 47.5, 47.25, 47.0])      # descending, as ERA5 writes them
LONS = np.array([8.5, 8.75, 9.0, 9.25, 9.5])
TIMES = np.array(["2020-02-22T12:00", "2020-02-22T13:00", "2020-02-22T18:00"], dtype="datetime64[ns]")


def analytic(level_hpa, lat, lon, hours):
    """Fields linear in latitude, longitude and time at each level: bilinear and
    linear interpolation reproduce them exactly."""
    k = np.log(1000.0 / level_hpa)
    z = G0_M_S2 * (8000.0 * k + 10.0 * (lat - 47.0) - 4.0 * (lon - 9.0) + 2.0 * hours)
    t = 288.0 - 40.0 * k + 0.5 * (lat - 47.0) + 0.1 * hours
    u = 3.0 + 5.0 * k + 0.7 * (lon - 9.0) - 0.2 * hours
    v = -2.0 + 1.5 * k - 0.3 * (lat - 47.0) + 0.05 * hours
    return z, t, u, v


def synthetic_file(path: Path, layout: str = "old") -> Path:
    hours = (TIMES - TIMES[0]) / np.timedelta64(1, "h")
    grids = np.meshgrid(hours, LEVELS_HPA, LATS, LONS, indexing="ij")
    z, t, u, v = analytic(grids[1], grids[2], grids[3], grids[0])
    time_dim, level_dim = ("time", "level") if layout == "old" else ("valid_time", "pressure_level")
    dims = (time_dim, level_dim, "latitude", "longitude")
    ds = xr.Dataset({"z": (dims, z), "t": (dims, t), "u": (dims, u), "v": (dims, v)},
                    coords={time_dim: TIMES, level_dim: LEVELS_HPA, "latitude": LATS, "longitude": LONS})
    ds[level_dim].attrs["units"] = "millibars" if layout == "old" else "hPa"
    engine = "scipy" if layout == "old" else "h5netcdf"
    ds.to_netcdf(path, engine=engine)
    return path


@pytest.mark.parametrize("layout", ["old", "new"])
def test_a_synthetic_era5_file_is_read_back_exactly(tmp_path, layout):
    pytest.importorskip("h5netcdf" if layout == "new" else "scipy")
    f = synthetic_file(tmp_path / f"era5_{layout}.nc", layout)
    lat, lon, when = 47.213476, 9.003336, "2020-02-22T15:30:00Z"   # between grid points and between times
    p = weather.read_profile(f, (lat, lon), when)
    z, t, u, v = analytic(LEVELS_HPA, lat, lon, 3.5)
    h = z / G0_M_S2
    order = np.argsort(h)
    # Reference: US 1976 Eq. 19, z = r0 H / (r0 - H), of the analytic geopotential; 1e-9 relative
    # is rounding only (the interpolation is exact for these fields).
    np.testing.assert_allclose(p.altitude_m, (R0_GEOPOTENTIAL_M * h / (R0_GEOPOTENTIAL_M - h))[order], rtol=1e-9)
    np.testing.assert_allclose(p.temperature_k, t[order], rtol=1e-12)
    np.testing.assert_allclose(p.wind_east_m_s, u[order], rtol=1e-11, atol=1e-12)
    np.testing.assert_allclose(p.wind_north_m_s, v[order], rtol=1e-11, atol=1e-12)
    np.testing.assert_allclose(p.pressure_pa, (LEVELS_HPA * 100.0)[order], rtol=0)
    # Outside the box or the time span: one-line errors naming the coordinate.
    with pytest.raises(sdps.InputError, match="latitude"):
        weather.read_profile(f, (49.0, 9.0), when)
    with pytest.raises(sdps.InputError, match="launch time"):
        weather.read_profile(f, (lat, lon), "2020-02-23T00:00Z")


def test_the_profile_csv_round_trips_and_is_flown_by_the_core(tmp_path):
    f = synthetic_file(tmp_path / "era5.nc")
    p = weather.read_profile(f, BELLA_LUI, "2020-02-22T13:00Z")
    csv = p.to_csv(tmp_path / "profile.csv")
    back = Profile.from_csv(csv)
    for c in ("altitude_m", "wind_east_m_s", "wind_north_m_s", "temperature_k", "pressure_pa"):
        np.testing.assert_array_equal(getattr(back, c), getattr(p, c))     # repr() keeps every bit
    # The core reads the same file as a sounding: its air at a level is the file's
    # (temperature, pressure; density by the same gas law).
    case = {"name": "w", "launch": {"latitude_deg": BELLA_LUI[0], "longitude_deg": BELLA_LUI[1], "elevation_m": 400,
                                    "rail": {"length_m": 3, "elevation_deg": 85}},
            "environment": {"wind": {"sounding": str(csv)}},
            "vehicle": {"reference_diameter_m": 0.05,
                        "mass": {"mass_kg": 1.5, "cg_station_m": 0.6, "inertia_kg_m2": [0.001, 0.1, 0.1]}},
            "aerodynamics": {"cd": 0.5, "cn_alpha_per_rad": 10, "cp_station_m": 0.9, "cmq": -100, "cnr": -100},
            "motor": {"kind": "constant_thrust", "thrust_n": 60.0, "burn_time_s": 2.0, "propellant_mass_kg": 0.1,
                      "propellant_cg_station_m": 0.8}}
    flight = sdps.simulate(case)
    hist = flight.history
    row = hist.iloc[(hist["altitude_msl_m"] - p.altitude_m[2]).abs().argmin()]
    expected = p.at(row["altitude_msl_m"])
    # Linear temperature and log-linear pressure between levels, in both: equal to rounding.
    assert row["temperature_k"] == pytest.approx(expected["temperature_k"], rel=1e-9)
    assert row["pressure_pa"] == pytest.approx(expected["pressure_pa"], rel=1e-9)
    assert row["wind_east_m_s"] == pytest.approx(expected["wind_east_m_s"], rel=1e-9, abs=1e-12)


@needs_shared
@pytest.mark.parametrize("name,site,time", [
    ("bella_lui_weather_data_ERA5.nc", BELLA_LUI, "2020-02-22T13:00Z"),
    ("ndrt_2020_weather_data_ERA5.nc", NDRT, "2020-02-23T16:00Z"),
    ("ndrt_2020_weather_data_ERA5_new.nc", NDRT, "2020-02-23T16:00Z"),
    ("euroc_2023_all_windows.nc", (39.389, -8.288), "2023-10-13T12:30Z"),
    ("euroc_2022_all_windows.nc", (39.389, -8.288), "2022-10-13T12:00Z"),
    ("hedy_euroc_2025_weather_data.nc", (39.389, -8.288), "2025-10-12T15:00Z"),
])
def test_real_era5_files_are_hydrostatic_at_the_site(name, site, time):
    # An independent physical check of the whole chain (levels in Pa, geopotential to
    # altitude, temperature in K): between two levels the hypsometric equation
    # dH = (R T_mean / g0) ln(p1 / p2) must give the file's geopotential thickness (the
    # altitudes converted back with US 1976 Eq. 18). ERA5 integrates the virtual
    # temperature, which a dry T misses by up to about 1 % in moist low layers: 1.5 %.
    p = weather.read_profile(SHARED / name, site, time)
    assert p.pressure_pa[0] > p.pressure_pa[-1] and np.all(np.diff(p.pressure_pa) < 0)
    g = 9.80665
    hyps = (287.05 * 0.5 * (p.temperature_k[1:] + p.temperature_k[:-1]) / g
            * np.log(p.pressure_pa[:-1] / p.pressure_pa[1:]))
    thickness = np.diff(geopotential_height_from_geometric_m(p.altitude_m))
    np.testing.assert_allclose(thickness, hyps, rtol=0.015)


@needs_shared
def test_the_old_and_new_era5_layouts_of_ndrt_agree():
    # The same reanalysis in netCDF3 (packed int16, old layout) and netCDF4/HDF5 (float32,
    # new layout): on their common levels they agree to the old file's packing step
    # (about 1e-4 of each field's range): 0.1 m in altitude, 0.01 K, 0.01 m/s.
    old = weather.read_profile(SHARED / "ndrt_2020_weather_data_ERA5.nc", NDRT, "2020-02-23T16:00Z")
    new = weather.read_profile(SHARED / "ndrt_2020_weather_data_ERA5_new.nc", NDRT, "2020-02-23T16:00Z")
    common = np.isin(new.pressure_pa, old.pressure_pa)
    np.testing.assert_allclose(new.altitude_m[common], old.altitude_m, atol=0.1)
    np.testing.assert_allclose(new.temperature_k[common], old.temperature_k, atol=0.01)
    np.testing.assert_allclose(new.wind_east_m_s[common], old.wind_east_m_s, atol=0.01)
    np.testing.assert_allclose(new.wind_north_m_s[common], old.wind_north_m_s, atol=0.01)
    # The new file goes to 1 hPa (about 48 km): above that the core continues the US 1976 layers.
    assert new.altitude_m[-1] > 45_000


@needs_shared
def test_an_interpolated_time_lies_between_its_neighbours():
    # EuRoC 2023 holds hourly times: 12:30 is the mean of 12:00 and 13:00 (linear in time).
    f = SHARED / "euroc_2023_all_windows.nc"
    site = (39.389, -8.288)
    a, b = (weather.read_profile(f, site, t) for t in ("2023-10-13T12:00Z", "2023-10-13T13:00Z"))
    mid = weather.read_profile(f, site, "2023-10-13T12:30Z")
    np.testing.assert_allclose(mid.wind_east_m_s, 0.5 * (a.wind_east_m_s + b.wind_east_m_s), rtol=1e-12, atol=1e-12)


WYOMING = """
72632 DTX White Lake Observations at 12Z 23 Feb 2020

-----------------------------------------------------------------------------
   PRES   HGHT   TEMP   DWPT   RELH   MIXR   DRCT   SKNT   THTA   THTE   THTV
    hPa     m      C      C      %    g/kg    deg   knot     K      K      K
-----------------------------------------------------------------------------
 1000.0    160
  983.0    329    2.2   -0.8     81   3.63    210     10  276.8  286.9  277.4
  925.0    802    1.0   -4.0     69   2.88    250     31  280.2  288.4  280.7
  850.0   1458   -3.1   -9.1     63   2.20    260     37  282.6  289.0  283.0

Station information and sounding indices
                         Station identifier: DTX
                             Station number: 72632
                           Observation time: 200223/1200
                           Station latitude: 42.70
                          Station longitude: -83.47
"""

IGRA = """#USM00072632 2020 02 23 12 1102    4          cdmp-usm  427000  -834700
21 -9999  98300A  329B   22B  810 -9999   210    51
10 -9999  92500   802A   10A  690    50   250   159
10 -9999  85000  1458A  -31A  630    60   260   190
20 -9999  70000 -9999  -9999 -9999 -9999 -9999 -9999
"""


def test_radiosonde_text_is_read(tmp_path):
    wy = tmp_path / "wyoming.txt"
    wy.write_text(WYOMING)
    p = weather.read_profile(wy, NDRT)
    # Rows without temperature or wind are skipped; knots to m/s (1852/3600); from 250 deg at
    # 31 kt blows toward 70 deg: east = -31 kt sin(250), north = -31 kt cos(250).
    assert p.pressure_pa.tolist() == [98300.0, 92500.0, 85000.0]
    assert p.temperature_k[1] == pytest.approx(274.15)
    assert p.wind_east_m_s[1] == pytest.approx(-31 * 1852 / 3600 * np.sin(np.radians(250)))
    assert p.wind_north_m_s[1] == pytest.approx(-31 * 1852 / 3600 * np.cos(np.radians(250)))
    assert str(p.time) == "2020-02-23T12:00:00"
    assert any("km from the site" in n for n in p.notes)
    ig = tmp_path / "igra.txt"
    ig.write_text(IGRA.lstrip("\n"))
    q = weather.read_profile(ig, NDRT, "2020-02-23T12:00Z")
    # The same ascent in IGRA units (Pa, gpm, 0.1 degC, 0.1 m/s): the same levels.
    assert q.pressure_pa.tolist() == [98300.0, 92500.0, 85000.0]
    assert q.temperature_k[2] == pytest.approx(273.15 - 3.1)
    assert q.speed_m_s[1] == pytest.approx(15.9)
    assert q.speed_m_s[0] == pytest.approx(5.1) and q.from_deg[0] == pytest.approx(210.0)   # WDIR 41-45, WSPD 47-51
    assert q.latitude_deg == pytest.approx(42.70)


def test_missing_and_unknown_files_are_one_line_errors(tmp_path):
    with pytest.raises(sdps.InputError, match="does not exist"):
        weather.read_profile(tmp_path / "none.nc", BELLA_LUI)
    junk = tmp_path / "junk.txt"
    junk.write_text("hello\n")
    with pytest.raises(sdps.FileFormatError, match="not a weather file"):
        weather.read_profile(junk, BELLA_LUI)
    grib = tmp_path / "x.grib2"
    grib.write_bytes(b"GRIB" + b"\0" * 100)
    try:
        import cfgrib  # noqa: F401
    except ImportError:
        with pytest.raises(sdps.InputError, match=r"sdps\[grib\]"):
            weather.read_profile(grib, BELLA_LUI)


def test_the_weather_command_prints_and_writes_the_profile(tmp_path):
    f = synthetic_file(tmp_path / "era5.nc")
    out = tmp_path / "profile.csv"
    r = subprocess.run([sys.executable, "-m", "sdps", "weather", str(f), "--site", "47.213476,9.003336",
                        "--time", "2020-02-22T13:00Z", "-o", str(out)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert "altitude_m" in r.stdout and out.exists() and out.with_suffix(".png").exists()
    header = [ln for ln in out.read_text().splitlines() if not ln.startswith("#")][0]
    assert header == "altitude_m,wind_east_m_s,wind_north_m_s,temperature_k,pressure_pa,density_kg_m3"
    r = subprocess.run([sys.executable, "-m", "sdps", "weather", str(f), "--site", "47.2"],
                       capture_output=True, text=True)
    assert r.returncode != 0 and "--site" in r.stderr and "Traceback" not in r.stderr


def test_monthly_statistics_and_a_times_ensemble(tmp_path):
    # The synthetic file's three times are all in February: the mean of u at a level is the
    # mean of the analytic u over the times, its sd the sample sd (ddof 1) of the three.
    f = synthetic_file(tmp_path / "era5.nc")
    site = (47.213476, 9.003336)
    p0 = weather.read_profile(f, site, "2020-02-22T12:00Z")
    stats = weather.monthly_statistics(f, site, altitudes_agl_m=[0.0], ground_m=float(p0.altitude_m[0]))
    assert stats["month"].tolist() == [2] and stats["samples"].tolist() == [3]
    u = np.array([analytic(1000.0, *site, h)[2] for h in (0.0, 1.0, 6.0)])
    assert stats["east_mean_m_s"].iloc[0] == pytest.approx(u.mean(), rel=1e-9)
    assert stats["east_sd_m_s"].iloc[0] == pytest.approx(u.std(ddof=1), rel=1e-9)
    ens = weather.ensemble_profiles(f, site, "times", month=2, hour_utc=13)
    assert len(ens) == 1 and str(ens[0].time) == "2020-02-22T13:00:00"


def test_an_ensemble_case_gives_monte_carlo_a_member_draw(tmp_path, monkeypatch):
    # [environment.weather] ensemble = "times": one profile per time, and the Monte Carlo
    # section varies environment.weather.member uniformly over them (a sample input).
    monkeypatch.setenv("SDPS_WEATHER_CACHE", str(tmp_path / "cache"))
    f = synthetic_file(tmp_path / "era5.nc")
    case = {"name": "ens", "launch": {"latitude_deg": 47.213476, "longitude_deg": 9.003336, "elevation_m": 400,
                                      "rail": {"length_m": 3, "elevation_deg": 85}},
            "environment": {"weather": {"file": str(f), "ensemble": "times"}},
            "vehicle": {"reference_diameter_m": 0.05,
                        "mass": {"mass_kg": 1.5, "cg_station_m": 0.6, "inertia_kg_m2": [0.001, 0.1, 0.1]}},
            "aerodynamics": {"cd": 0.5, "cn_alpha_per_rad": 10, "cp_station_m": 0.9, "cmq": -100, "cnr": -100},
            "motor": {"kind": "constant_thrust", "thrust_n": 60.0, "burn_time_s": 2.0, "propellant_mass_kg": 0.1,
                      "propellant_cg_station_m": 0.8},
            "montecarlo": {"samples": 4, "seed": 3}}
    import json

    loaded = sdps.load_case(case)
    tree = json.loads(loaded.to_json())
    assert len(tree["environment"]["weather"]["profiles"]) == 3
    vary = tree["montecarlo"]["vary"]
    assert vary == [{"key": "environment.weather.member", "dist": "uniform", "low": 0.0, "high": 3.0,
                     "mean": None, "sd": None, "relative_sd": None}]
    # Member 2 flies the 18:00 profile: its wind at the pad differs from member 0's.
    flights = []
    for m in (0.0, 2.7):
        tree["environment"]["weather"]["member"] = m
        flights.append(sdps.simulate(tree).summary["impact_north_m"])
    assert flights[0] != flights[1]
