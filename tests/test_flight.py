"""Flights through the Python API: the validation vehicle end to end, the
descent under parachute against the terminal-speed law, and cases given as dicts."""

import json
import math
import tomllib
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import sdps

ROOT = Path(__file__).resolve().parent.parent
EXAMPLE = ROOT / "examples" / "validation-vehicle.toml"
PARACHUTE = ROOT / "examples" / "validation-vehicle-parachute.toml"


@pytest.fixture(scope="module")
def ballistic():
    return sdps.simulate(EXAMPLE)


@pytest.fixture(scope="module")
def parachute():
    # Newton's law is checked below on finite differences of the recorded speeds: at the default
    # tolerance (rtol 1e-6) the cubic dense output between the integrator's up-to-10 s steps under the
    # canopy carries a derivative error of ~2e-4 at a few step joints, above the check's 1e-4; at
    # rtol 1e-8 the steps are short enough for the identity to hold everywhere.
    case = tomllib.loads(PARACHUTE.read_text())
    case.setdefault("simulation", {}).update(rtol=1e-8, atol=1e-6)
    return sdps.simulate(sdps.load_case(case, base_dir=PARACHUTE.parent))


def test_validation_vehicle_summary(ballistic):
    s = ballistic.summary
    assert s["end_reason"] == "ground impact"
    # Constant 2500 N for 25 s: burnout exactly at 25 s.
    assert s["burnout_time_s"] == pytest.approx(25.0, abs=1e-9)
    # Events come in the order of a flight.
    order = [s["rail_exit_time_s"], s["burnout_time_s"], s["apogee_time_s"], s["impact_time_s"]]
    assert order == sorted(order)
    # Table 1 reports a 14.8 km apogee and Mach 1.75 for the paper's own aerodynamics; with the
    # drag table derived here the vehicle is within 5 % in apogee (docs/examples/validation-vehicle.md).
    assert s["apogee_agl_m"] == pytest.approx(14_800.0, rel=0.05)
    # Launched toward the south (azimuth 180 deg): it lands south of the pad.
    assert s["impact_north_m"] < 0 and abs(s["impact_bearing_deg"] - 180.0) < 5.0
    # Mass at burnout equals the empty vehicle.
    h = ballistic.history
    after = h[h["time_s"] > 25.5]
    assert after["mass_kg"].iloc[0] == pytest.approx(36.0, abs=1e-9)
    assert h["mass_kg"].iloc[0] == pytest.approx(72.0, abs=1e-9)


def test_history_columns_and_consistency(ballistic):
    h = ballistic.history
    for col in ["time_s", "phase", "latitude_deg", "altitude_agl_m", "north_m", "east_m", "v_down_m_s",
                "u_m_s", "mach", "dynamic_pressure_pa", "alpha_deg", "beta_deg", "yaw_deg", "pitch_deg",
                "roll_deg", "p_deg_s", "aero_force_x_n", "aero_moment_m_n_m", "thrust_n", "mass_kg",
                "cg_station_m", "ixx_kg_m2", "static_margin_cal"]:
        assert col in h.columns, col
    assert list(h["phase"].cat.categories) == ["rail", "powered", "coast", "under_canopy"]
    assert np.all(np.diff(h["time_s"]) > 0)
    # Mach = airspeed / speed of sound (no wind: airspeed = speed).
    a = sdps.env.atmosphere(h["altitude_msl_m"].to_numpy()).speed_of_sound_m_s
    np.testing.assert_allclose(h["mach"], h["speed_m_s"] / a, rtol=1e-9, atol=1e-12)
    # Dynamic pressure = rho V^2 / 2.
    np.testing.assert_allclose(h["dynamic_pressure_pa"], 0.5 * h["density_kg_m3"] * h["airspeed_m_s"] ** 2,
                               rtol=1e-12)
    # The apogee of the summary is the top of the recorded altitude.
    assert h["altitude_agl_m"].max() <= ballistic.summary["apogee_agl_m"] + 1e-6
    assert h["altitude_agl_m"].max() == pytest.approx(ballistic.summary["apogee_agl_m"], abs=0.5)


def test_terminal_descent_speed_under_parachute(parachute):
    s = parachute.summary
    assert s["under_canopy_at_end"]
    assert [d["name"] for d in s["deployments"]] == ["main"]
    assert s["deployments"][0]["time_s"] == pytest.approx(s["apogee_time_s"] + 1.0, abs=1e-6)
    h = parachute.history
    canopy = h[(h["phase"] == "under_canopy") & (h["time_s"] > s["deployments"][0]["time_s"] + 60.0)]
    assert len(canopy) > 100
    cds = 0.8 * math.pi * 3.0 ** 2 / 4.0
    g = sdps.env.gravity(canopy["latitude_deg"].to_numpy(), canopy["altitude_msl_m"].to_numpy(),
                         model="j2").magnitude_m_s2
    terminal = np.sqrt(2.0 * canopy["mass_kg"] * g / (canopy["density_kg_m3"] * cds))
    v = canopy["v_down_m_s"].to_numpy()
    # Newton along the vertical: m dv/dt = m g - rho v^2 CdS / 2, i.e. v = v_t sqrt(1 - a/g) with
    # a = dv/dt from the recorded speeds (central differences over 0.1 s: error ~1e-6 g).
    a = np.gradient(v, canopy["time_s"].to_numpy())
    np.testing.assert_allclose(v[1:-1], (terminal * np.sqrt(1.0 - a / g))[1:-1], rtol=1e-4)
    # Where the descent is nearly steady (|a| < 1e-3 g: the lower kilometres) the plain
    # terminal-speed law holds to 1 - sqrt(1 - 1e-3) = 5.0013e-4 (a/(2g) and its second-order term);
    # 5.1e-4 with the central differences' error.
    steady = np.abs(a) < 1e-3 * g
    assert steady.sum() > 1000
    np.testing.assert_allclose(v[steady], terminal[steady], rtol=5.1e-4)


def test_case_as_dict_and_result_files(tmp_path):
    case = tomllib.loads(EXAMPLE.read_text())
    case["name"] = "from a dict"
    flight = sdps.simulate(sdps.load_case(case, base_dir=EXAMPLE.parent))
    assert repr(flight).startswith("<Flight 'from a dict'")
    csv = flight.to_csv(tmp_path / "t.csv")
    parquet = flight.to_parquet(tmp_path / "t.parquet")
    back = pd.read_parquet(parquet)
    assert len(back) == len(flight.history)
    np.testing.assert_allclose(pd.read_csv(csv)["altitude_msl_m"], flight.history["altitude_msl_m"], rtol=1e-9)
    summary = json.loads(flight.summary_json())
    assert summary["summary"]["apogee_agl_m"] == flight.summary["apogee_agl_m"]


def test_dict_errors_name_the_key():
    case = tomllib.loads(EXAMPLE.read_text())
    case["launch"]["rail"]["elevation_deg"] = 95.0
    with pytest.raises(sdps.InputError, match=r"launch\.rail\.elevation_deg = 95"):
        sdps.load_case(case, base_dir=EXAMPLE.parent)
    with pytest.raises(sdps.InputError, match="does not exist"):
        sdps.load_case("no/such/case.toml")


def test_schema_describes_the_case():
    schema = sdps.case_schema()
    assert schema["type"] == "object"
    for key in ["launch", "environment", "vehicle", "aerodynamics", "motor", "recovery", "simulation"]:
        assert key in schema["properties"]


def test_start_up_suppression_of_angles_and_wind():
    """The paper's start-up option: with a strong wind the first second can be flown with the
    aerodynamic angles (or the wind) taken as zero."""
    case = tomllib.loads(EXAMPLE.read_text())
    case["environment"]["wind"] = {"speed_m_s": 28.3, "from_deg": 90.0}
    plain = sdps.simulate(sdps.load_case(case, base_dir=EXAMPLE.parent)).history
    case["simulation"]["suppress_aero_angles_s"] = 1.0
    no_angles = sdps.simulate(sdps.load_case(case, base_dir=EXAMPLE.parent)).history
    case["simulation"]["suppress_aero_angles_s"] = 0.0
    case["simulation"]["suppress_wind_s"] = 1.0
    no_wind = sdps.simulate(sdps.load_case(case, base_dir=EXAMPLE.parent)).history
    early = lambda h: h[(h["time_s"] > 0.3) & (h["time_s"] < 0.95)]
    # Off the rail at 22 m/s in a 28 m/s crosswind the angle of attack is tens of degrees...
    assert early(plain)["beta_deg"].abs().max() > 30.0
    # ...unless the angles are suppressed, or the wind is.
    assert early(no_angles)["beta_deg"].abs().max() == 0.0
    assert early(no_wind)["wind_east_m_s"].abs().max() == 0.0
    assert early(no_wind)["beta_deg"].abs().max() < 1.0
    late = no_wind[no_wind["time_s"] > 1.5]
    assert late["wind_east_m_s"].iloc[0] == pytest.approx(-28.3, abs=1e-9)


def test_components_alone_give_an_estimated_aerodynamic_table():
    """Without a table the flight estimates the aerodynamics from the components. At low Mach
    its centre of pressure must equal the Barrowman build-up of the example's derivation script
    (nose CN_alpha 2 at 0.466 L_n, four fins with interference: CP 3.176 m aft of the tip)."""
    case = tomllib.loads(EXAMPLE.read_text())
    del case["aerodynamics"]["table"]
    flight = sdps.simulate(sdps.load_case(case, base_dir=EXAMPLE.parent))
    assert flight.summary["end_reason"] == "ground impact"
    h = flight.history
    slow = h[(h["mach"] > 0.05) & (h["mach"] < 0.15)]
    # Both are Barrowman; the estimator adds body lift and its own subsonic fin correction,
    # which move the CP by up to 0.1 calibre here: 0.03 m (0.15 calibre) bounds them.
    np.testing.assert_allclose(slow["cp_station_m"], 3.176, atol=0.03)
    # Drag differs between the two build-ups (docs/examples/validation-vehicle.md); the
    # flight stays a 10-15 km flight of the same vehicle.
    assert 10_000 < flight.summary["apogee_agl_m"] < 16_000
