"""The monthly dispersion study: one Monte Carlo per month of a multi-year file,
each sample flying a day of its month, the per-month table and one map with
every month's landing ellipse (``sdps montecarlo CASE --months``)."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

xr = pytest.importorskip("xarray", reason="the weather extra (xarray) is not installed")
pytest.importorskip("scipy", reason="the weather extra (scipy, netCDF3) is not installed")

import sdps  # noqa: E402
from sdps.weather.monthly import monthly_dispersion, parse_months  # noqa: E402

SITE = (47.213476, 9.003336)
LEVELS_HPA = np.array([1000.0, 925.0, 850.0, 700.0, 500.0])
LATS = np.array([47.5, 47.25, 47.0])
LONS = np.array([8.75, 9.0, 9.25])
# Two years of three days in January, April and July at 12 UTC (18 times), and 00 UTC
# on the same days (ignored with hour_utc = 12).
DAYS = [f"{y}-{m:02d}-{d:02d}" for y in (2019, 2020) for m in (1, 4, 7) for d in (5, 15, 25)]
TIMES = np.array(sorted([f"{d}T{h}:00" for d in DAYS for h in ("00", "12")]), dtype="datetime64[ns]")
# The wind is uniform in height and space and differs by month (toward the east in
# January, the north in April, the west in July) and by day (+0, +1, +2 m/s east).
MONTH_WIND = {1: (8.0, 0.0), 4: (0.0, 8.0), 7: (-8.0, 0.0)}


def wind_at(t: np.datetime64) -> tuple[float, float]:
    month = int(t.astype("datetime64[M]").astype(int) % 12 + 1)
    day = int((t - t.astype("datetime64[M]")).astype("timedelta64[D]").astype(int)) + 1
    east, north = MONTH_WIND[month]
    return east + {5: 0.0, 15: 1.0, 25: 2.0}[day], north


def multi_year_file(path):
    k = np.log(1000.0 / LEVELS_HPA)
    shape = (TIMES.size, LEVELS_HPA.size, LATS.size, LONS.size)
    z = np.broadcast_to((9.80665 * 8000.0 * k)[None, :, None, None], shape).copy()
    t = np.broadcast_to((288.0 - 40.0 * k)[None, :, None, None], shape).copy()
    u = np.empty(shape)
    v = np.empty(shape)
    for i, when in enumerate(TIMES):
        u[i], v[i] = wind_at(when.astype("datetime64[s]"))
    dims = ("time", "level", "latitude", "longitude")
    ds = xr.Dataset({"z": (dims, z), "t": (dims, t), "u": (dims, u), "v": (dims, v)},
                    coords={"time": TIMES, "level": LEVELS_HPA, "latitude": LATS, "longitude": LONS})
    ds["level"].attrs["units"] = "millibars"
    ds.to_netcdf(path, engine="scipy")
    return path


def case(weather_file, samples=6) -> dict:
    return {"name": "months", "launch": {"latitude_deg": SITE[0], "longitude_deg": SITE[1], "elevation_m": 300,
                                         "rail": {"length_m": 3, "elevation_deg": 85}},
            "environment": {"weather": {"file": str(weather_file)}},
            "vehicle": {"reference_diameter_m": 0.05,
                        "mass": {"mass_kg": 1.5, "cg_station_m": 0.6, "inertia_kg_m2": [0.001, 0.1, 0.1]}},
            "aerodynamics": {"cd": 0.5, "cn_alpha_per_rad": 10, "cp_station_m": 0.9, "cmq": -100, "cnr": -100},
            "motor": {"kind": "constant_thrust", "thrust_n": 60.0, "burn_time_s": 2.0, "propellant_mass_kg": 0.1,
                      "propellant_cg_station_m": 0.8},
            "recovery": {"parachutes": [{"name": "main", "cds_m2": 0.3, "trigger": "apogee"}]},
            "montecarlo": {"samples": samples, "seed": 11}}


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("months")
    f = multi_year_file(tmp / "era5_2019_2020.nc")
    mp = pytest.MonkeyPatch()
    mp.setenv("SDPS_WEATHER_CACHE", str(tmp / "cache"))
    result = monthly_dispersion(case(f), hour_utc=12, output=tmp / "out", threads=1)
    yield f, tmp, result
    mp.undo()


def test_each_month_flies_only_its_own_days(study):
    f, tmp, result = study
    assert result.months == [1, 4, 7]
    times_12 = TIMES[TIMES.astype("datetime64[h]").astype(int) % 24 == 12].astype("datetime64[s]")
    for m in result.months:
        table = result.results[m].table
        of_month = [t for t in times_12 if int(t.astype("datetime64[M]").astype(int) % 12 + 1) == m]
        assert len(of_month) == 6
        # Reference: the same case flown once from the drawn day's profile (time = that day,
        # no ensemble): the sample's landing point must be that flight's, to rounding.
        for _, row in table.iterrows():
            when = of_month[int(np.floor(row["environment.weather.member"]))]
            single = case(f)
            del single["montecarlo"]
            single["environment"]["weather"]["time"] = str(when) + "Z"
            s = sdps.simulate(single, record=False).summary
            assert row["impact_north_m"] == pytest.approx(s["impact_north_m"], rel=1e-9, abs=1e-9)
            assert row["impact_east_m"] == pytest.approx(s["impact_east_m"], rel=1e-9, abs=1e-9)


def test_the_per_month_table_holds_the_wind_statistics_and_the_ellipse(study):
    _, _, result = study
    t = result.table.set_index("month")
    for m, (east, north) in MONTH_WIND.items():
        # Closed form: the month's six days have east winds east + (0, 1, 2) twice: mean
        # east + 1, sample sd 0.894 (ddof 1); north exactly the month's.
        assert t.loc[m, "profiles"] == 6
        assert t.loc[m, "wind_east_mean_10m_m_s"] == pytest.approx(east + 1.0, abs=1e-9)
        assert t.loc[m, "wind_east_sd_10m_m_s"] == pytest.approx(np.std([0, 1, 2, 0, 1, 2], ddof=1), abs=1e-9)
        assert t.loc[m, "wind_north_mean_1000m_m_s"] == pytest.approx(north, abs=1e-9)
        assert t.loc[m, "impacts"] == 6 and np.isfinite(t.loc[m, "ellipse_95_semi_major_m"])
    # Under a parachute the rocket drifts downwind, on top of the rail's own offset: January
    # (toward the east) lands east of July (toward the west), April (toward the north)
    # north of both, each by more than across (the months' mean winds differ by 8 to 18 m/s).
    d_east = t.loc[1, "impact_east_mean_m"] - t.loc[7, "impact_east_mean_m"]
    d_north = t.loc[4, "impact_north_mean_m"] - 0.5 * (t.loc[1, "impact_north_mean_m"] + t.loc[7, "impact_north_mean_m"])
    assert d_east > 0 and d_north > 0
    assert d_east > abs(t.loc[1, "impact_north_mean_m"] - t.loc[7, "impact_north_mean_m"])


def test_the_map_draws_one_ellipse_per_month_with_a_legend(study):
    _, tmp, result = study
    import matplotlib

    matplotlib.use("Agg")
    fig = result.plot(map=False)
    ax = fig.axes[0]
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert [lab.split(":")[0] for lab in labels if ":" in lab] == ["Jan", "Apr", "Jul"]
    # One closed boundary per month (73 points, first = last).
    rings = [ln for ln in ax.get_lines() if len(ln.get_xdata()) == 73]
    assert len(rings) == 3
    for ring in rings:
        assert ring.get_xdata()[0] == pytest.approx(ring.get_xdata()[-1])
    names = {p.name for p in result.files}
    assert {"months.csv", "monthly_dispersion_map.png"} <= names
    assert (tmp / "out" / "month-04" / "summary.json").exists()


def test_the_month_list_is_parsed_and_checked(tmp_path, monkeypatch):
    assert parse_months("12,1-2") == [1, 2, 12]
    assert parse_months("11-2") == [1, 2, 11, 12]                 # a range across the year's end
    with pytest.raises(sdps.InputError, match="months 1 to 12"):
        parse_months("13")
    monkeypatch.setenv("SDPS_WEATHER_CACHE", str(tmp_path / "cache"))
    f = multi_year_file(tmp_path / "era5.nc")
    with pytest.raises(sdps.InputError, match=r"months \[2\].*it has months \[1, 4, 7\]"):
        monthly_dispersion(case(f), months=[2, 4])


def test_the_months_command_prints_the_table_and_writes_the_map(tmp_path):
    f = multi_year_file(tmp_path / "era5.nc")
    c = tmp_path / "case.json"
    c.write_text(json.dumps(case(f)))
    env = {"SDPS_WEATHER_CACHE": str(tmp_path / "cache"), "PATH": "/usr/bin:/bin", "MPLBACKEND": "Agg"}
    r = subprocess.run([sys.executable, "-m", "sdps", "montecarlo", str(c), "--months", "1,7", "--hour-utc", "12",
                        "-n", "3", "-o", str(tmp_path / "out"), "--no-progress", "--threads", "1"],
                       capture_output=True, text=True, env=env)
    assert r.returncode == 0, r.stderr
    rows = [ln.split() for ln in r.stdout.splitlines() if ln.strip()[:1].isdigit()]
    assert [row[0] for row in rows] == ["1", "7"] and all(row[1] == "6" for row in rows)
    assert (tmp_path / "out" / "monthly_dispersion_map.png").exists()
    bad = subprocess.run([sys.executable, "-m", "sdps", "montecarlo", str(c), "--months", "3"],
                         capture_output=True, text=True, env=env)
    assert bad.returncode != 0 and "months [3]" in bad.stderr and "Traceback" not in bad.stderr


def test_the_report_of_a_monthly_study_maps_every_month(study):
    # sdps report on the study's folder: one page with the months' table and, for each month, its
    # landing points and its ellipses (those of the month's own summary, sdps.ellipses' boundaries).
    import json
    import re

    from sdps.report.html import write_report

    _, tmp, _result = study
    page = write_report(tmp / "out").read_text()
    assert "Monthly study, 3 months" in page
    figures = json.loads(re.search(r'<script type="application/json" id="sdps-figures">(.*?)</script>', page,
                                   re.S).group(1).replace("<\\/", "</"))
    names = [t.get("name", "") for t in figures["plot-map"]["data"]]
    for month in ("month 01", "month 04", "month 07"):
        assert any(n.startswith(month) for n in names), names
    assert "months" in page and "wind" in page.lower()
    # sdps plot on it: each month's Monte Carlo figures and landing ellipses in its own folder.
    from sdps.cli import main

    assert main(["plot", str(tmp / "out"), "--format", "png"]) == 0
    for month in ("month-01", "month-04", "month-07"):
        assert (tmp / "out" / month / "landing.geojson").is_file()
