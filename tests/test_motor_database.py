"""The motor database shipped with sdps (sdps/data/motors: OpenRocket's bundled curves, with their
own licence note) and `sdps motors`: the files against their index, and the commands."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

from sdps.openrocket.motors import _index, curve_info, find_motor, motor_dirs


def database():
    folder = next(d for d in motor_dirs() if d.name == "motors" and d.parent.name == "data")
    return folder, _index(folder)


def eng_points(path):
    """The (time, thrust) points of a one-motor RASP file: the lines after its header line."""
    lines = [ln.split(";")[0].split() for ln in path.read_text().splitlines()]
    data = [w for w in lines if w][1:]
    return np.array([[float(a), float(b)] for a, b in data]).T


def test_every_curve_file_agrees_with_its_index_row():
    # The index was written from the same records as the files (README of the folder): each file's
    # header masses equal the index's to the 6 printed digits, and the trapezoidal impulse of its
    # points equals OpenRocket's total impulse (also trapezoidal) to 1e-6 relative (the index
    # prints 7 significant digits). 1,452 motors.
    folder, rows = database()
    assert len(rows) == 1452 and (folder / "README.md").read_text().startswith("> **Licence of this folder:**")
    for e in rows:
        info = curve_info(e.path)
        assert info["propellant_mass_kg"] == pytest.approx(e.propellant_mass_kg, rel=1e-5, abs=1e-7), e.path
        assert info["total_mass_kg"] == pytest.approx(e.total_mass_kg, rel=1e-5, abs=1e-7), e.path
        t, f = eng_points(e.path)
        impulse = float(np.sum((f[1:] + f[:-1]) / 2 * np.diff(t)))
        assert impulse == pytest.approx(e.total_impulse_ns, rel=1e-6), e.path
        # The core's reading of the same file (with RASP's added (0, 0) start) gives the same impulse.
        assert info["total_impulse_ns"] == pytest.approx(e.total_impulse_ns, rel=1e-6), e.path


def test_a_design_finds_its_motor_by_digest_then_by_name():
    # The digest of dual-parachute-deployment.ork's J570W (OpenRocket's example design).
    by_digest = find_motor("AeroTech", "anything", "14373c65485521035497b1db20e110d3")
    assert (by_digest.manufacturer, by_digest.designation) == ("AeroTech", "J570W")
    # One curve under two names (the index lists AeroTech G40 and G40W with one digest): the design's name.
    g40 = "96f84e3d549cb6ae6e52df6732fe1bfc"
    assert find_motor("AeroTech", "G40W", g40).designation == "G40W"
    assert find_motor("AeroTech", "G40", g40).designation == "G40"
    by_name = find_motor("Aerotech", "J570W")
    assert by_name.designation == "J570W" and by_name.total_mass_kg == pytest.approx(0.886144)


def run(*args):
    return subprocess.run([sys.executable, "-m", "sdps", "motors", *args], capture_output=True, text=True)


def test_motors_search_and_show():
    r = run("search", "J570")
    assert r.returncode == 0 and "AeroTech_J570W" in r.stdout
    r = run("show", "AeroTech J570W")
    assert r.returncode == 0 and "total impulse 1033.83 N s" in r.stdout and "hardware 0.3382 kg" in r.stdout
    r = run("show", "Nobody X1")
    assert r.returncode == 2 and "no such motor" in r.stderr and len(r.stderr.strip().splitlines()) == 1


def test_a_case_names_its_motor_by_designation_alone():
    # The core finds the shipped database through SDPS_MOTOR_DB (set by the package on import): the
    # flight with `designation` equals the flight with the same curve file given, exactly.
    import sdps

    base = {"name": "db", "launch": {"latitude_deg": 0, "longitude_deg": 0,
                                     "rail": {"length_m": 3, "elevation_deg": 85}},
            "vehicle": {"reference_diameter_m": 0.05,
                        "mass": {"mass_kg": 1.5, "cg_station_m": 0.6, "inertia_kg_m2": [0.001, 0.1, 0.1]}},
            "aerodynamics": {"cd": 0.5, "cn_alpha_per_rad": 10, "cp_station_m": 0.9, "cmq": -100, "cnr": -100}}
    by_name = sdps.simulate({**base, "motor": {"kind": "curve", "designation": "AeroTech H128W"}}, record=False)
    path = find_motor("AeroTech", "H128W").path
    by_file = sdps.simulate({**base, "motor": {"kind": "curve", "file": str(path)}}, record=False)
    assert by_name.summary["apogee_agl_m"] == by_file.summary["apogee_agl_m"] > 100
