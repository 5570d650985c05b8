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
    # base-drag-hack-short-wide adds base drag with a flared transition whose drag is overridden
    # to 0. sdps flies it 1-7 % higher than OpenRocket (drag about 15 % low at Mach 0.27), with
    # OpenRocket's override semantics (BarrowmanCalculator: the component's friction, pressure and base
    # drag replaced, the step before it charged upstream, the fineness ratio without it); the rest of
    # the gap is not found yet
    # (docs/validation/openrocket-flights.md). The 2 % bar is not met; this holds the gap
    # where it is, so that a change that widens it is seen.
    for i, d in enumerate(apogee_deviations("base-drag-hack-short-wide"), start=1):
        assert 0.0 < d < 0.10, f"simulation {i}: apogee {d:+.1%} from OpenRocket's"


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
    # At least 80 % of the comparable flights within 2 % of OpenRocket's apogee (the others are
    # explained in docs/validation/openrocket-import.md).
    comparable = [r for r in rows if r.comparable]
    within = [r for r in comparable if abs(script.deviation(r, "maxaltitude")) <= 0.02]
    assert len(comparable) >= 24 and len(within) >= 0.8 * len(comparable), (len(within), len(comparable))


def test_every_comparable_flight_within_five_percent(all_rows):
    # Every stored simulation that sdps flies as OpenRocket does (one stage, no pods or clusters):
    # apogee and maximum speed within 5 %. Wider than the 2 % bar above because the larger designs
    # fly faster and longer, where the two estimators' transonic and coast drag differ more (the
    # table of docs/validation/openrocket-flights.md gives each number).
    script, rows = all_rows
    rows = [r for r in rows if r.comparable and r.design != "base-drag-hack-short-wide"]
    assert len(rows) >= 20  # the single-stage designs' simulations (the base drag hack: above)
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
