"""The Bella Lui and NDRT 2020 flights flown with their ERA5 files through
``[environment.weather]`` (RocketPy's acceptance cases; ../shared/validation/flights),
against the measured apogees."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

pytest.importorskip("xarray", reason="the weather extra (xarray) is not installed")

import sdps  # noqa: E402

ROOT = Path(__file__).resolve().parents[1].parent / "shared" / "validation"
if not ROOT.exists():
    ROOT = Path("/work/shared/validation")
pytestmark = pytest.mark.skipif(not (ROOT / "flights").exists() or not (ROOT / "weather").exists(),
                                reason="../shared/validation (flights and weather) is absent")


def fin_cn_alpha(n: int, span: float, root: float, tip: float, radius: float) -> float:
    """Barrowman (1967) fin-set normal-force slope with body interference, per rad,
    for trapezoidal fins whose mid-chord line runs span long (no sweep given)."""
    d = 2 * radius
    mid_chord = math.hypot(span, 0.25 * (root - tip))
    fins = 4 * n * (span / d) ** 2 / (1 + math.sqrt(1 + (2 * mid_chord / (root + tip)) ** 2))
    return fins * (1 + radius / (span + radius))


def fin_cp_from_leading_edge(span: float, root: float, tip: float) -> float:
    """Barrowman fin centre of pressure aft of the root leading edge, m (sweep x_t = (root - tip) / 2)."""
    xt = 0.5 * (root - tip)
    return xt / 3 * (root + 2 * tip) / (root + tip) + (root + tip - root * tip / (root + tip)) / 6


def case(tmp_path: Path, *, name, site, elevation, time, weather_file, rail, mass_dry, cg_tip, inertia, radius,
         nose_length, fins, fin_le_tip, drag, motor_file, nozzle_tip, propellant_cg_tip, parachutes) -> dict:
    """A case from a flight's CASE.md: stations are m aft of the nose tip (RocketPy's
    positions measured from the dry CG toward the nose, converted)."""
    cn_nose = 2.0
    cp_nose = 0.466 * nose_length        # tangent ogive (Barrowman)
    cn_fins = fin_cn_alpha(*fins, radius)
    cp_fins = fin_le_tip + fin_cp_from_leading_edge(*fins[1:])
    drag_file = tmp_path / f"{name}-drag.csv"
    drag_file.write_text("".join(f"{m},{cd}\n" for m, cd in drag))
    return {
        "name": name,
        "launch": {"latitude_deg": site[0], "longitude_deg": site[1], "elevation_m": elevation,
                   "rail": {"length_m": rail[0], "elevation_deg": rail[1], "azimuth_deg": rail[2]}},
        "environment": {"gravity": "constant", "weather": {"file": str(ROOT / "weather" / weather_file),
                                                           "time": time}},
        "vehicle": {"reference_diameter_m": 2 * radius,
                    "mass": {"mass_kg": mass_dry, "cg_station_m": cg_tip, "inertia_kg_m2": inertia}},
        "aerodynamics": {"table": str(drag_file), "cn_alpha_per_rad": cn_nose + cn_fins,
                         "cp_station_m": (cn_nose * cp_nose + cn_fins * cp_fins) / (cn_nose + cn_fins)},
        "motor": {"kind": "curve", "file": str(ROOT / "flights" / motor_file), "hardware_mass_kg": 0.0,
                  "nozzle_exit_station_m": nozzle_tip, "propellant_cg_station_m": propellant_cg_tip},
        "recovery": {"parachutes": parachutes},
    }


def bella_lui(tmp_path):
    tip = 1.542                                                    # the nose tip is 1.542 m ahead of the dry CG
    return case(tmp_path, name="bella-lui", site=(47.213476, 9.003336), elevation=407.0,
                time="2020-02-22T13:00:00Z", weather_file="bella_lui_weather_data_ERA5.nc",
                rail=(4.2, 89.0, 45.0),
                # 17.227 kg rocket + the 1 kg motor dry mass at the nozzle (CASE.md).
                mass_dry=18.227, cg_tip=(17.227 * tip + 1.0 * (tip + 1.1356)) / 18.227,
                inertia=[0.064244, 0.78267, 0.78267], radius=0.078, nose_length=0.242,
                fins=(3, 0.200, 0.280, 0.125), fin_le_tip=tip + 0.75,
                drag=[(0.01, 0.51), (0.02, 0.46), (0.04, 0.43), (0.28, 0.43), (0.29, 0.44), (0.45, 0.44),
                      (0.49, 0.46)],
                motor_file="bella-lui-2020/AeroTech_K828FJ.eng", nozzle_tip=tip + 1.1356, propellant_cg_tip=tip + 1.0,
                parachutes=[{"name": "drogue", "cds_m2": math.pi / 4, "trigger": "apogee", "delay_s": 1.0}])


def ndrt(tmp_path, weather_file="ndrt_2020_weather_data_ERA5.nc"):
    tip = 0.71971 + 0.610                                          # nose base at +0.71971 m, 0.610 m long
    return case(tmp_path, name="ndrt", site=(41.775447, -86.572467), elevation=206.0,
                time="2020-02-23T16:00:00Z", weather_file=weather_file, rail=(3.353, 90.0, 181.0),
                mass_dry=20.846, cg_tip=(19.846 * tip + 1.0 * (tip + 1.255)) / 20.846,
                inertia=[0.15982, 83.351, 83.351], radius=0.1015, nose_length=0.610,
                fins=(3, 0.165, 0.152, 0.0762), fin_le_tip=tip + 1.04956,
                drag=[(0.0, 0.44), (2.0, 0.44)],
                motor_file="ndrt-2020/Cesaroni_4895L1395-P.eng", nozzle_tip=tip + 1.255,
                propellant_cg_tip=tip + 0.85704,
                parachutes=[{"name": "drogue", "cds_m2": 1.5 * math.pi * 0.6096 ** 2 / 4, "trigger": "apogee",
                             "delay_s": 1.0},
                            {"name": "main", "cds_m2": 2.2 * math.pi * 3.048 ** 2 / 4, "trigger": "altitude",
                             "altitude_m": 167.64, "delay_s": 1.0}])


# Tolerance: RocketPy's acceptance criterion is 1.5 % with its full motor and rocket
# models. This case is built from CASE.md's numbers with the simpler curve motor, a
# Barrowman stability estimate and no sweep of the fins: 4 % (Bella Lui's apogee moves
# by about 1 % per 0.02 of Cd, the drag table's own uncertainty being 5 %).
APOGEE_TOLERANCE = 0.04


def test_bella_lui_flown_from_its_era5_file_reaches_the_measured_apogee(tmp_path):
    flight = sdps.simulate(bella_lui(tmp_path), record=False)
    apogee = flight.summary["apogee_agl_m"]
    assert apogee == pytest.approx(458.97, rel=APOGEE_TOLERANCE)        # CASE.md: measured 458.97 m AGL


@pytest.mark.parametrize("weather_file", ["ndrt_2020_weather_data_ERA5.nc", "ndrt_2020_weather_data_ERA5_new.nc"])
def test_ndrt_flown_from_its_era5_files_reaches_the_measured_apogee(tmp_path, weather_file):
    flight = sdps.simulate(ndrt(tmp_path, weather_file), record=False)
    apogee = flight.summary["apogee_agl_m"]
    # CASE.md: the altimeter's maximum, 4331.88 ft = 1320.36 m AGL.
    assert apogee == pytest.approx(1320.36, rel=APOGEE_TOLERANCE)


def test_the_weather_changes_the_flight_against_the_standard_day(tmp_path):
    # The same NDRT case on the standard day without wind lands elsewhere: the weather is flown.
    c = ndrt(tmp_path)
    with_weather = sdps.simulate(c, record=False).summary
    del c["environment"]["weather"]
    standard = sdps.simulate(c, record=False).summary
    assert abs(with_weather["impact_distance_m"] - standard["impact_distance_m"]) > 100.0
