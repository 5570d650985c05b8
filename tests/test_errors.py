"""The exceptions: one hierarchy under sdps.SdpsError, the built-in bases kept,
and the key path (value, expected, file, line) carried as attributes."""

from __future__ import annotations

import copy
import pickle
import tomllib
from pathlib import Path

import numpy as np
import pytest

import sdps
import sdps._core
import sdps.errors
from sdps.cli import EXIT_BAD_INPUT, EXIT_SIMULATION, main

ROOT = Path(__file__).resolve().parents[1]
HYBRID = ROOT / "examples" / "phoenix-hybrid.toml"

# A cheap case with its mass properties given as [vehicle.mass].
SPHERE = """
name = "dropped sphere"
[launch]
latitude_deg = -34.5
longitude_deg = 20.3
[initial]
altitude_m = 2000.0
velocity_ned_m_s = [20.0, 0.0, 0.0]
[vehicle]
reference_diameter_m = 0.2
[vehicle.mass]
mass_kg = 5.0
inertia_kg_m2 = [0.02, 0.02, 0.02]
[aerodynamics]
cd = 0.5
"""


@pytest.fixture
def case() -> dict:
    return copy.deepcopy(tomllib.loads(SPHERE))


def test_hierarchy():
    assert issubclass(sdps.SdpsError, Exception)
    assert issubclass(sdps.InputError, sdps.SdpsError) and issubclass(sdps.InputError, ValueError)
    assert issubclass(sdps.FileFormatError, sdps.SdpsError) and issubclass(sdps.FileFormatError, ValueError)
    assert issubclass(sdps.SimulationError, sdps.SdpsError) and issubclass(sdps.SimulationError, RuntimeError)
    assert not issubclass(sdps.SimulationError, ValueError)
    assert not issubclass(sdps.InputError, RuntimeError)
    for name in ["SdpsError", "InputError", "FileFormatError", "SimulationError"]:
        assert name in sdps.__all__
        # One class, whichever module it is taken from.
        assert getattr(sdps, name) is getattr(sdps.errors, name) is getattr(sdps._core, name)


def test_attributes_default_to_none_and_survive_pickling():
    plain = sdps.InputError("something is wrong")
    assert str(plain) == "something is wrong"
    assert (plain.key, plain.value, plain.expected, plain.path, plain.line) == (None,) * 5
    full = sdps.FileFormatError("t.csv, line 3: bad", key="k", value="v", expected="e", path="t.csv", line=3)
    back = pickle.loads(pickle.dumps(full))
    assert type(back) is sdps.FileFormatError and str(back) == str(full)
    assert (back.key, back.value, back.expected, back.path, back.line) == ("k", "v", "e", "t.csv", 3)


def test_invalid_value_in_a_dict(case):
    case["vehicle"]["mass"]["mass_kg"] = -5.0
    with pytest.raises(sdps.InputError) as info:
        sdps.load_case(case)
    e = info.value
    assert isinstance(e, ValueError) and isinstance(e, sdps.SdpsError)
    assert str(e) == "vehicle.mass.mass_kg = -5: expected a finite number > 0"
    assert e.key == "vehicle.mass.mass_kg"
    assert e.value == "-5"
    assert e.expected == "a finite number > 0"
    assert e.path is None and e.line is None


def test_unknown_and_missing_keys(case):
    unknown = copy.deepcopy(case)
    unknown["vehicle"]["mass"]["mas_kg"] = 1.0
    with pytest.raises(sdps.InputError, match="unknown key") as info:
        sdps.load_case(unknown)
    assert info.value.key == "vehicle.mass.mas_kg"
    assert info.value.value is None
    missing = copy.deepcopy(case)
    del missing["vehicle"]["mass"]["mass_kg"]
    with pytest.raises(sdps.InputError, match="missing") as info:
        sdps.load_case(missing)
    assert info.value.key == "vehicle.mass.mass_kg"
    case["aerodynamics"]["cd"] = "high"
    with pytest.raises(ValueError, match="invalid type") as info:
        sdps.load_case(case)
    assert info.value.key == "aerodynamics.cd"


def test_case_file_errors_name_the_file_and_line(tmp_path):
    path = tmp_path / "case.toml"
    path.write_text(SPHERE.replace("mass_kg = 5.0", "mass_kg = 5.0\nmas_kg = 1.0"))
    with pytest.raises(sdps.InputError) as info:
        sdps.load_case(path)
    e = info.value
    assert str(e).startswith(f"{path}: vehicle.mass.mas_kg: unknown key")
    assert e.key == "vehicle.mass.mas_kg"
    assert e.path == str(path)
    assert e.line == path.read_text().splitlines().index("mas_kg = 1.0") + 1
    # A checked value of a case file: the key, and the file it is in.
    path.write_text(SPHERE.replace("mass_kg = 5.0", "mass_kg = -5.0"))
    with pytest.raises(sdps.InputError) as info:
        sdps.load_case(path)
    assert (info.value.key, info.value.value, info.value.path) == ("vehicle.mass.mass_kg", "-5", str(path))


def test_missing_table_file_is_a_file_format_error(case, tmp_path):
    del case["aerodynamics"]["cd"]
    case["aerodynamics"]["table"] = "no/such/table.csv"
    loaded = sdps.load_case(case, base_dir=tmp_path)  # the table is read when the flight is set up
    with pytest.raises(sdps.FileFormatError) as info:
        sdps.simulate(loaded)
    e = info.value
    assert isinstance(e, ValueError) and isinstance(e, sdps.SdpsError)
    assert e.path == str(tmp_path / "no" / "such" / "table.csv")
    assert e.key is None
    assert str(e).startswith(e.path)


def test_malformed_table_file_names_the_line(case, tmp_path):
    table = tmp_path / "aero.csv"
    table.write_text("mach,cd\n0.0,0.5\n1.0,not-a-number\n")
    del case["aerodynamics"]["cd"]
    case["aerodynamics"]["table"] = "aero.csv"
    with pytest.raises(sdps.FileFormatError) as info:
        sdps.simulate(sdps.load_case(case, base_dir=tmp_path))
    assert info.value.path == str(table)
    assert info.value.line == 3
    assert str(info.value).startswith(f"{table}, line 3: ")


def test_function_arguments_are_the_key():
    with pytest.raises(sdps.InputError) as info:
        sdps.env.atmosphere(np.array([0.0, 1000.0, np.nan]))
    assert (info.value.key, info.value.value) == ("altitude_m[2]", "NaN")
    assert info.value.expected.startswith("a geometric altitude")
    with pytest.raises(sdps.InputError) as info:
        sdps.env.atmosphere(-6000.0)
    assert info.value.key == "altitude_m"
    with pytest.raises(sdps.InputError) as info:
        sdps.env.gravity(0.0, 0.0, model="moon")
    assert (info.value.key, info.value.value) == ("model", "moon")
    assert str(info.value) == "model = 'moon': expected one of 'normal', 'j2', 'spherical', 'constant'"
    with pytest.raises(sdps.InputError) as info:
        sdps.env.ecef_to_geodetic(np.array([np.inf]), np.array([0.0]), np.array([0.0]))
    assert (info.value.key, info.value.value) == ("x_m", "inf")


def test_monte_carlo_key_paths(case):
    case["montecarlo"] = {"samples": 4, "vary": [{"key": "vehicle.mass.mass_kg", "dist": "normal"}]}
    with pytest.raises(sdps.InputError) as info:
        sdps.monte_carlo(case)
    assert info.value.key == "montecarlo.vary[0].sd"


def test_simulation_error():
    with pytest.raises(sdps.SimulationError) as info:
        sdps.static_fire(HYBRID, ambient_pressure_pa=1e8)
    e = info.value
    assert isinstance(e, RuntimeError) and isinstance(e, sdps.SdpsError) and not isinstance(e, ValueError)
    assert str(e).startswith("simulation stopped: the motor does not light")
    assert e.key is None


def test_cli_exit_codes(capsys, tmp_path):
    path = tmp_path / "case.toml"
    path.write_text(SPHERE.replace("mass_kg = 5.0", "mass_kg = -5.0"))
    assert main(["run", str(path), "--no-files"]) == EXIT_BAD_INPUT
    assert capsys.readouterr().err.strip() == "sdps: error: vehicle.mass.mass_kg = -5: expected a finite number > 0"
    assert main(["motor", str(HYBRID), "--ambient-pressure-pa", "1e8", "--no-files"]) == EXIT_SIMULATION
    assert capsys.readouterr().err.startswith("sdps: simulation failed: simulation stopped:")
