"""``sdps new``: a commented starting case around a motor of the database that flies as written.

References: the sizing rules the command states (static margin >= 1.5 cal at rail exit, >= 15 m/s
off the rail) checked on the flight of the written file; the descent under the parachute against
the closed-form terminal speed v = sqrt(2 m g / (rho Cd A)) with the flight's own mass and gravity
and the US 1976 density at the pad; the motor against its database row.
"""

from __future__ import annotations

import math
import subprocess
import sys
import tomllib

import pytest

import sdps
from sdps.env import atmosphere, gravity
from sdps.new_case import MIN_MARGIN_CAL, MIN_RAIL_EXIT_M_S, PAD, new_case


def run(*args, cwd):
    return subprocess.run([sys.executable, "-m", "sdps", *args], capture_output=True, text=True, cwd=cwd)


@pytest.mark.parametrize("motor", [None, "AeroTech J570W", "Cesaroni 4895L1395"])
def test_the_starting_case_flies_stable_and_lands_at_the_terminal_speed(motor):
    text, _ = new_case("Test Rocket", motor)
    case = tomllib.loads(text)
    flight = sdps.simulate(case)
    s = flight.summary
    assert s["static_margin_at_rail_exit_cal"] >= MIN_MARGIN_CAL
    assert s["rail_exit_speed_m_s"] >= MIN_RAIL_EXIT_M_S
    assert s["apogee_agl_m"] > 50 and s["end_reason"] == "ground impact"
    assert not [w for w in s.get("warnings", []) if w["code"] in ("unstable", "stayed_on_rail", "undamped")]
    # Under the canopy at the ground: the terminal speed of the chute alone (the 3-DOF descent flies
    # the parachute's drag only) with the weight a body at rest feels there (J2 gravitation and the
    # centrifugal term, the flight's default model). 0.5 %: still settling toward the denser air.
    last = flight.history.iloc[-1]
    chute = case["recovery"]["parachutes"][0]
    area = math.pi * chute["diameter_m"] ** 2 / 4
    rho = float(atmosphere(PAD[2]).density_kg_m3)
    g = gravity(PAD[0], PAD[2], model="j2").magnitude_m_s2
    v = math.sqrt(2 * last.mass_kg * g / (rho * chute["cd"] * area))
    assert last.phase == "under_canopy"
    assert last.v_down_m_s == pytest.approx(v, rel=5e-3)
    # The chute is the 5 cm size at or above the one for 6 m/s: between 5 and 6 m/s.
    assert 5.0 < last.v_down_m_s <= 6.0


def test_the_command_writes_a_file_that_runs_and_disperses(tmp_path):
    r = run("new", "My Rocket", "--motor", "AeroTech J570W", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    path = tmp_path / "my-rocket.toml"
    assert path.is_file() and "static margin" in r.stdout
    text = path.read_text()
    assert 'designation = "AeroTech_J570W"' in text and text.count("#") > 25  # commented
    r = run("run", "my-rocket.toml", "-o", "out", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    # Its [montecarlo] section names keys that exist: a small dispersion runs.
    result = sdps.monte_carlo(path, samples=8, threads=1)
    assert len(result.table) == 8 and (result.table["status"] == "ok").sum() >= 7
    # A second time without --force: one line, nothing replaced.
    before = path.read_text()
    r = run("new", "My Rocket", cwd=tmp_path)
    assert r.returncode == 2 and "exists" in r.stderr and len(r.stderr.strip().splitlines()) == 1
    assert path.read_text() == before


def test_an_unknown_motor_is_one_line():
    with pytest.raises(sdps.InputError, match="no such motor in the database"):
        new_case("x", "Nobody Z9")
