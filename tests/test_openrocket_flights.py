"""OpenRocket's example designs, imported and flown, against OpenRocket 24.12's stored results.

The designs (GPL) are read from ../shared/validation/openrocket at run time; the comparison is
scripts/openrocket_flights.py (its table is docs/validation/openrocket-flights.md).
"""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import sdps

ROOT = Path(__file__).resolve().parent.parent
SHARED = ROOT.parent / "shared" / "validation" / "openrocket"
pytestmark = pytest.mark.skipif(not SHARED.exists(), reason="../shared/validation/openrocket is absent")


def flights_script():
    spec = importlib.util.spec_from_file_location("orflights", ROOT / "scripts" / "openrocket_flights.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules["orflights"] = module  # dataclasses resolve their module by name
    spec.loader.exec_module(module)
    return module


def apogee_deviations(design: str) -> list[float]:
    script = flights_script()
    out = []
    for i in range(1, len(script.stored(SHARED / "ork" / f"{design}.ork")) + 1):
        row = script.fly(design, i)
        assert row.comparable and not row.error, (i, row.error, row.notes)
        out.append(script.deviation(row, "maxaltitude"))
    return out


def test_simple_model_rocket_apogee_within_two_percent():
    # The bar of the aerodynamics issue: a-simple-model-rocket's apogee within 2 % of OpenRocket's in
    # each of its five stored simulations (measured -0.6 % to +0.2 %). What stays different:
    # OpenRocket's 10 % turbulence from an unsaved seed (about 1 % in apogee, see the validation
    # README) and the two codes' versions of the same Barrowman build-up
    # (docs/validation/aerodynamics-openrocket.md).
    for i, d in enumerate(apogee_deviations("a-simple-model-rocket"), start=1):
        assert abs(d) < 0.02, f"simulation {i}: apogee {d:+.1%} from OpenRocket's"


def test_base_drag_hack_apogee_known_gap():
    # base-drag-hack-short-wide: a short wide body with a blunt ellipsoid nose (L/d = 0.58) and a
    # flared tail whose drag is overridden to 0. Its nose's subsonic pressure drag (N09 eq. 3.87, a
    # fifth of the drag at Mach 0.26) was missing and the flights were 1.4-6.6 % high; with it they
    # are 0.5-0.8 % low. What remains is the body friction's fineness factor 1 + 1/(2 f_B): N09
    # eq. 3.85 takes f_B = L/d (sdps), OpenRocket's code L/R, so sdps's body friction is 10 %
    # (its drag 1.8 %) higher for this short body (test below). 1.5 % holds that, with room for
    # OpenRocket's 10 % turbulence from an unsaved seed (up to about 1 % in apogee), and fails if
    # the nose term is lost again.
    for i, d in enumerate(apogee_deviations("base-drag-hack-short-wide"), start=1):
        assert abs(d) < 0.015, f"simulation {i}: apogee {d:+.1%} from OpenRocket's"


def stored_steps(design: str, simulation: int) -> pd.DataFrame:
    """The time series OpenRocket stored inside the design file for one simulation."""
    from sdps.openrocket.document import read_document

    sim = list(read_document(SHARED / "ork" / f"{design}.ork").iter("simulation"))[simulation - 1]
    branch = sim.find("flightdata").find("databranch")
    rows = [[float(x) for x in p.text.split(",")] for p in branch.iter("datapoint")]
    return pd.DataFrame(rows, columns=branch.get("types").split(","))


def test_base_drag_hack_drag_terms_against_openrockets_stored_steps():
    # OpenRocket stored its drag split (friction, pressure, base; 3 decimals) at every step of the
    # design's flights. On the ascent of simulation 3 (Estes E12, Mach 0.1-0.26, alpha < 5 deg),
    # sdps's estimate of the imported design at each step's Mach number:
    # - pressure (the ellipsoid nose by N09 App. B.3 and eq. 3.87, the rounded fins' edges, the lug)
    #   within 0.003: OpenRocket's rounding (0.0005) and sdps's table, linear between Mach nodes
    #   0.1 apart, over the nose's convex rise (up to 0.0013); the nose alone is 0.052 at Mach 0.26;
    # - base (the step from the body tube to the flare's 0.03 mm fore end) within 0.001;
    # - friction higher by the fineness factor only (N09 eq. 3.85 with f_B = L/d against
    #   OpenRocket's L/R: 1.236 against 1.118 on 0.039 of body friction, +0.0046 at Mach 0.26):
    #   between +0.002 and +0.007.
    from sdps.openrocket import import_ork

    steps = stored_steps("base-drag-hack-short-wide", 3)
    steps = steps[(steps["Mach number"] > 0.1) & (steps["Angle of attack"] < np.radians(5.0))
                  & (steps["Vertical velocity"] > 0)]
    assert len(steps) > 50
    imported = import_ork(SHARED / "ork" / "base-drag-hack-short-wide.ork", simulation=3)
    case = dict(imported.case, aerodynamics={"estimate_altitude_m": float(steps["Altitude"].median())})
    p = sdps.aero.estimate(case).points
    mach = steps["Mach number"].to_numpy()
    ours = lambda *cols: np.interp(mach, p["mach"], sum(p[c] for c in cols))  # noqa: E731
    pressure = ours("cd_nose_pressure", "cd_transition_pressure", "cd_fin_pressure", "cd_protuberance")
    d_pressure = pressure - steps["Pressure drag coefficient"].to_numpy()
    d_base = ours("cd_base_power_off") - steps["Base drag coefficient"].to_numpy()
    d_friction = ours("cd_friction") - steps["Friction drag coefficient"].to_numpy()
    assert np.abs(d_pressure).max() < 0.003, f"pressure: {d_pressure.min():+.4f} .. {d_pressure.max():+.4f}"
    assert np.abs(d_base).max() < 0.001, f"base: {d_base.min():+.4f} .. {d_base.max():+.4f}"
    assert 0.002 < d_friction.min() and d_friction.max() < 0.007, \
        f"friction: {d_friction.min():+.4f} .. {d_friction.max():+.4f}"


@pytest.fixture(scope="module")
def all_rows():
    """Every stored simulation of the 17 designs, imported and flown once for the tests below."""
    script = flights_script()
    return script, script.all_rows()


def test_every_design_imports_and_every_simulation_flies(all_rows):
    # The bar: all 17 designs import, every stored simulation gives a case that flies (what
    # sdps cannot fly as OpenRocket does is named in the notes, never an error).
    script, rows = all_rows
    assert len({r.design for r in rows}) == 17
    failed = [(r.design, r.simulation, r.error) for r in rows if r.error]
    assert not failed, failed
    # The issue asks for 80 % of the comparable flights within 2 % of OpenRocket's apogee; all 34 are
    # (the largest is 0.9 %, within the ~1 % that OpenRocket's unseeded 10 % turbulence leaves), so the
    # test holds all of them: a regression in any one design fails it.
    comparable = [r for r in rows if r.comparable]
    within = [r for r in comparable if abs(script.deviation(r, "maxaltitude")) <= 0.02]
    assert len(comparable) >= 34 and len(within) == len(comparable), (len(within), len(comparable))


def test_every_comparable_flight_within_five_percent(all_rows):
    # Every stored simulation that sdps flies as OpenRocket does (one stage, no pods or clusters):
    # apogee and maximum speed within 5 %. Wider than the 2 % bar above because the larger designs
    # fly faster and longer, where the two estimators' transonic and coast drag differ more (the
    # table of docs/validation/openrocket-flights.md gives each number).
    script, rows = all_rows
    rows = [r for r in rows if r.comparable]
    assert len(rows) >= 34  # the single-stage designs' simulations, clusters and air starts included
    for r in rows:
        for key in ("maxaltitude", "maxvelocity"):
            d = script.deviation(r, key)
            assert d is not None and abs(d) < 0.05, f"{r.design} #{r.simulation} {key}: {d:+.1%}"


def test_canted_fins_roll_as_openrocket_stored():
    # simulation-extensions.ork, simulation 1 ("No controlling"): three single fins canted 1 deg and
    # two canards at -3.98 deg spin the rocket up to 2.8 rad/s at 240 m/s in OpenRocket's stored time
    # series. sdps flies the forcing of N09 eq. 3.66 against the strip damping of eq. 3.69, as
    # OpenRocket does, but without the body-interference factor K_T(B) that OpenRocket's code puts on
    # the forcing (1 + r_t/(s + r_t) = 1.27 for the main fins, partly cancelled by the canards'),
    # so the steady roll rate is expected a little below OpenRocket's: within 15 % over the flight
    # from 2 s (30 m/s) to 20 s before apogee; measured 10-13 % below. The stored roll rate is rounded
    # to 4 digits; the time series is irregular, so sdps's history is interpolated to its times.
    from sdps.openrocket import import_ork

    stored = pd.read_csv(SHARED / "timeseries" / "Simulation_extensions__sim1__Primary_stage.csv")
    imported = import_ork(SHARED / "ork" / "simulation-extensions.ork", simulation=1)
    h = sdps.simulate(imported.case).history
    window = stored[(stored["Time"] >= 2.0) & (stored["Time"] <= 20.0)]
    ours = np.interp(window["Time"], h["time_s"], np.radians(h["p_deg_s"]))
    ratio = ours / window["Roll rate"].to_numpy()
    assert np.all(ratio > 0), "the roll turns the way OpenRocket's does"
    assert 0.85 < np.median(ratio) < 1.15, f"sdps / OpenRocket roll rate: median {np.median(ratio):.3f}"
    assert np.all(np.abs(ratio - 1) < 0.2), f"worst {ratio.min():.3f} .. {ratio.max():.3f}"


@pytest.mark.parametrize("design", ["clustered-motors", "airstart-timing"])
def test_clusters_and_air_starts_within_two_percent(design):
    # clustered-motors: four Estes motors in a 4-ring (motor.count = 4 off the axis);
    # airstart-timing: a K550W on the axis lit at launch and three I211W in a 3-ring lit 0, 2, 1, 4
    # and 6 s later in its five simulations ([[motors]] with their own ignition). Measured: apogee
    # +0.26, -0.26, -0.42, -0.68, -0.64 % and -0.19, -0.15, -0.07, -0.07, -0.04 %; maximum speed
    # within 0.4 %. The launch masses and CGs match OpenRocket's stored ones within their rounding
    # (tests/test_openrocket_import.py) once the children of a clustered tube are copied into each
    # tube (without that the engine blocks were 1.4 g short and clustered-motors flew 1.2 % high). The bar is the issue's 3 %, held at 2 % (the single-stage designs' bar: OpenRocket's
    # unseeded 10 % turbulence leaves about 1 % in apogee).
    script = flights_script()
    path = SHARED / "ork" / f"{design}.ork"
    for i in range(1, len(script.stored(path)) + 1):
        row = script.fly(design, i)
        assert row.comparable and not row.error, (i, row.error, row.notes)
        for key in ("maxaltitude", "maxvelocity"):
            d = script.deviation(row, key)
            assert abs(d) < 0.02, f"{design} #{i} {key}: {d:+.1%}"


def test_air_started_ring_lights_when_openrocket_lit_it():
    # The ignition of airstart-timing's 3-ring of I211W in each simulation: the ignition events
    # OpenRocket stored for that mount (0, 2, 1, 4, 6 s after launch), to the event time step.
    from sdps.openrocket import import_ork
    from sdps.openrocket.document import read_document

    path = SHARED / "ork" / "airstart-timing.ork"
    sims = list(read_document(path).iter("simulation"))
    for i, sim in enumerate(sims, start=1):
        imported = import_ork(path, simulation=i)
        (ring,) = imported.case["motors"]
        assert ring["count"] == 3 and ring["radial_offset_m"] > 0
        stored = sorted(float(e.get("time")) for e in sim.iter("event") if e.get("type") == "ignition")
        flight = sdps.simulate(imported.case, record=False)
        lit = sorted(e["time_s"] for e in flight.events if e["name"].startswith("ignition_"))
        # Motors burning from the start have no ignition event of their own; the ring's three copies
        # light together at OpenRocket's time.
        expected = [max(stored)] * 3 if max(stored) > 0 else []
        assert lit == pytest.approx(expected, abs=1e-9), (stored, lit)
