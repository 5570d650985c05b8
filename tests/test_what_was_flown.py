"""Every flight says which aerodynamics it flew, how stable it was and what it
assumed; `sdps vehicle` counts a hybrid's propellant at ignition and always
shows the stability."""

import json
import math
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

import sdps

ROOT = Path(__file__).resolve().parent.parent
EXAMPLES = ROOT / "examples"


def sdps_cli(*args):
    return subprocess.run([sys.executable, "-m", "sdps", *args], capture_output=True, text=True)


def test_run_prints_the_aerodynamics_and_the_static_margin(tmp_path):
    out = sdps_cli("run", str(EXAMPLES / "validation-vehicle.toml"), "-o", str(tmp_path / "out"))
    assert out.returncode == 0, out.stderr
    assert "Aerodynamics" in out.stdout and "table aero/validation-vehicle.csv" in out.stdout
    assert "cal at rail exit" in out.stdout
    assert "undamped in roll" in out.stdout
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())["summary"]
    assert summary["aerodynamics"]["kind"] == "table"
    assert summary["aerodynamics"]["damping"] == "clp: none, cmq: table, cnr: none"
    # A stable vehicle (3.7 cal off the rail) draws no stability warning.
    assert summary["static_margin_at_rail_exit_cal"] > 3.0
    assert "stable" not in out.stderr


def components_case(fin_span_m: float) -> dict:
    """The validation vehicle flying its components' estimate, with the fins' span changed."""
    case = tomllib.loads((EXAMPLES / "validation-vehicle.toml").read_text())
    del case["aerodynamics"]
    for c in case["vehicle"]["components"]:
        if c["shape"] == "trapezoidal_fins":
            c["span_m"] = fin_span_m
    return case


def test_the_components_fly_when_there_is_no_table():
    # The complaint that opened this work: longer fins changed only the mass.
    base = sdps.simulate(sdps.load_case(components_case(0.20), base_dir=EXAMPLES), record=False)
    longer = sdps.simulate(sdps.load_case(components_case(0.30), base_dir=EXAMPLES), record=False)
    for f in (base, longer):
        assert f.summary["aerodynamics"]["kind"] == "estimated"
        assert f.summary["aerodynamics"]["normal_force"] == "estimated from the components"
    assert longer.summary["static_margin_at_rail_exit_cal"] > base.summary["static_margin_at_rail_exit_cal"] + 0.5
    # More fin area: more drag and a lower apogee.
    assert longer.summary["apogee_agl_m"] < base.summary["apogee_agl_m"]


def test_unstable_vehicle_is_warned_about(tmp_path):
    # Fins of 1 cm span cannot hold the CP behind the CG. The CLI reads JSON cases too.
    case = components_case(0.01)
    path = tmp_path / "tiny-fins.json"
    path.write_text(json.dumps(case))
    out = sdps_cli("run", str(path), "--no-files")
    lines = out.stderr.splitlines()
    assert any("statically unstable at rail exit" in line for line in lines), out.stderr
    # Every warning is one line of its own.
    assert lines and all(line.startswith("sdps: warning: ") for line in lines), out.stderr


def test_flight_warnings_are_in_the_api_and_the_summary_file(tmp_path):
    flight = sdps.simulate(str(EXAMPLES / "validation-vehicle-parachute.toml"), record=False)
    codes = [w["code"] for w in flight.warnings]
    assert "fast_deployment" in codes
    fast = next(w for w in flight.warnings if w["code"] == "fast_deployment")
    assert fast["time_s"] == pytest.approx(flight.summary["deployments"][0]["time_s"], abs=1e-12)
    out = sdps_cli("run", str(EXAMPLES / "validation-vehicle-parachute.toml"), "-o", str(tmp_path / "o"))
    assert "parachute main opened at" in out.stderr
    saved = json.loads((tmp_path / "o" / "summary.json").read_text())["summary"]["warnings"]
    assert [w["code"] for w in saved] == codes
    assert [w["code"] for w in sdps.Flight.load(tmp_path / "o").warnings] == codes


def test_vehicle_report_of_the_hybrid_counts_its_propellant():
    report = sdps.vehicle.budget(str(EXAMPLES / "phoenix-hybrid.toml"))
    # 36 kg empty + 30 kg of N2O + the paraffin grain (924 kg/m3, 150 mm x 64 mm port, 0.45 m).
    fuel = 924.0 * math.pi * (0.075 ** 2 - 0.032 ** 2) * 0.45
    assert report["ignition"]["mass_kg"] == pytest.approx(36.0 + 30.0 + fuel, rel=1e-9)
    assert report["burnout"]["mass_kg"] == pytest.approx(36.0, rel=1e-12)
    assert report["oxidizer_mass_kg"] == pytest.approx(30.0, rel=1e-9)
    assert report["fuel_mass_kg"] == pytest.approx(fuel, rel=1e-9)
    names = {c["name"] for c in report["components"]}
    assert {"motor.tank", "motor.grain"} <= names
    text = sdps.vehicle.budget_table(report)
    assert "static margin (calibers)" in text


def test_vehicle_report_always_shows_the_stability():
    # The geometry example has no table: its CP comes from the estimate it flies.
    report = sdps.vehicle.budget(str(EXAMPLES / "validation-vehicle-geometry.toml"))
    assert report["cp_station_m"] == pytest.approx(3.11, abs=0.05)
    assert report["ignition"]["static_margin_cal"] > 2.0
