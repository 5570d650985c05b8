"""OpenRocket's staged example designs imported with their stages and flown: the sustainer's and each
dropped stage's apogee against the branches OpenRocket stored inside the design (its 24.12 results).

Bars: the issue's 3 % for two-stage-high-power-rocket's sustainer and booster (-0.8 / -2.9 %, +0.1 / +0.2 %) and
for three-stage-low-power-rocket's sustainer (-0.7, -0.9, -1.4 %) and middle stage (+0.1, -1.3, -2.6 %); OpenRocket
flew with 10 % turbulence from an unsaved seed, about 1 % of apogee. three-stage-low-power-rocket's bottom stage
(13-17 % low: 22.1 / 26.7, 20.9 / 24.5, 55.4 / 63.8 m) is held at 20 %: once dropped that stage is statically
unstable (OpenRocket's stored margin -0.68 cal, sdps's -0.85 cal) and tumbles; sdps flies the tumble in 6-DOF,
OpenRocket switches to its constant tumbling drag (CD 11.3) 0.4 s after the separation
(docs/validation/openrocket-import.md).
"""

from __future__ import annotations

import warnings
from pathlib import Path

import pandas as pd
import pytest

import sdps
from sdps.openrocket import import_ork
from sdps.openrocket.document import read_document

SHARED = Path(__file__).resolve().parent.parent.parent / "shared" / "validation" / "openrocket" / "ork"
pytestmark = pytest.mark.skipif(not SHARED.exists(), reason="../shared/validation/openrocket is absent")


def stored_apogees(design: str, simulation: int) -> list[tuple[str, float, float]]:
    """(branch name, apogee m, separation time s or 0) of each branch OpenRocket stored."""
    sim = list(read_document(SHARED / f"{design}.ork").iter("simulation"))[simulation - 1]
    out = []
    for br in sim.find("flightdata").findall("databranch"):
        rows = [[float(x) for x in p.text.split(",")] for p in br.iter("datapoint")]
        df = pd.DataFrame(rows, columns=br.get("types").split(","))
        sep = [float(e.get("time")) for e in br.iter("event") if e.get("type") == "stageseparation"]
        out.append((br.get("name"), float(df["Altitude"].max()), max(sep) if sep else 0.0))
    return out


def fly(design: str, simulation: int):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        imported = import_ork(SHARED / f"{design}.ork", simulation=simulation)
        return imported, sdps.simulate(imported.case, record=False)


@pytest.mark.parametrize("simulation", [1, 2])
def test_two_stage_high_power_rocket(simulation):
    imported, flight = fly("two-stage-high-power-rocket", simulation)
    assert [s["name"] for s in imported.case["stages"]] == ["booster"]
    (_, sustainer, _), (_, booster, _) = stored_apogees("two-stage-high-power-rocket", simulation)
    assert flight.summary["apogee_agl_m"] == pytest.approx(sustainer, rel=0.03)
    assert flight.bodies[0].summary["apogee_agl_m"] == pytest.approx(booster, rel=0.03)


@pytest.mark.parametrize("simulation", [1, 2, 3])
def test_three_stage_low_power_rocket(simulation):
    imported, flight = fly("three-stage-low-power-rocket", simulation)
    stored = stored_apogees("three-stage-low-power-rocket", simulation)
    assert flight.summary["apogee_agl_m"] == pytest.approx(stored[0][1], rel=0.03)
    # The dropped stages, matched by their separation time (the bottom stage separates first).
    separated = {e["name"].removeprefix("separation_"): e["time_s"] for e in flight.events
                 if e["name"].startswith("separation_")}
    ours = sorted((separated[b.case_name], b.summary["apogee_agl_m"]) for b in flight.bodies)
    theirs = sorted((t, a) for _, a, t in stored[1:])
    assert len(ours) == len(theirs) == 2
    for k, ((t_ours, a_ours), (t_theirs, a_theirs)) in enumerate(zip(ours, theirs)):
        assert t_ours == pytest.approx(t_theirs, abs=0.01)
        # The middle stage within 3 %. The bottom one (the first to separate) tumbles, unstable once dropped, and
        # the two codes fly a tumble differently (docstring): held at 20 %.
        assert a_ours == pytest.approx(a_theirs, rel=0.20 if k == 0 else 0.03)


def test_parallel_booster_staging():
    # Simulation 1: the sustainer's I115W and an E12 in each of the two strap-on boosters lit at launch; the
    # boosters separate at their E12s' ejection (delay 0: their burnout, 2.44 s) while the I115W burns on to
    # 3.51 s. The sustainer within 3 % of OpenRocket's apogee (-0.09 %). Each booster flies on alone: both
    # codes find it unstable once dropped (sdps -0.52 cal) and it tumbles; OpenRocket flies its small-AoA
    # model for 0.12 s and then its constant tumbling drag, sdps the tumble in 6-DOF (broadside within 0.1 s,
    # warning "tumbling"), so the booster loses its speed sooner: -3.9 % (330.1 m against 343.6 m; held at 5 %
    # with this explanation, as three-stage-low-power-rocket's tumbling bottom stage).
    imported, flight = fly("parallel-booster-staging", 1)
    assert [s["name"] for s in imported.case["stages"]] == ["booster_set"]
    assert imported.case["stages"][0]["motor"]["count"] == 2
    (_, sustainer, _), (_, booster, t_sep) = stored_apogees("parallel-booster-staging", 1)
    assert flight.summary["apogee_agl_m"] == pytest.approx(sustainer, rel=0.03)
    separated = next(e["time_s"] for e in flight.events if e["name"] == "separation_booster_set")
    assert separated == pytest.approx(t_sep, abs=0.01)
    assert [b.case_name for b in flight.bodies] == ["booster_set_1", "booster_set_2"]
    for b in flight.bodies:
        assert b.summary["apogee_agl_m"] == pytest.approx(booster, rel=0.05)
        assert any(w["code"] == "tumbling" for w in b.summary["warnings"])
    # The sustainer's I115W burned in the stack and burns out in the upper stage at its own time.
    assert flight.summary["burnout_time_s"] == pytest.approx(3.514, abs=0.01)


def test_a_clustered_booster_flies_each_motor_of_its_cluster(tmp_path):
    # two-stage-high-power-rocket with its booster's mount made a "double" cluster (OpenRocket's pattern: two
    # tubes side by side, ClusterConfiguration): the booster stage flies both motors off the axis (a ring of
    # two), the stack weighs one loaded motor and one mount tube more, and the doubled thrust flies higher.
    import xml.etree.ElementTree as ET

    root = read_document(SHARED / "two-stage-high-power-rocket.ork")
    booster = root.find("rocket/subcomponents").findall("stage")[1]
    mount = next(t for t in booster.iter("innertube") if t.find("motormount") is not None)
    mount.find("clusterconfiguration").text = "double"
    path = tmp_path / "clustered-booster.ork"
    path.write_bytes(ET.tostring(root))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        single = import_ork(SHARED / "two-stage-high-power-rocket.ork", simulation=1)
        double = import_ork(path, simulation=1)
    motor = double.case["stages"][0]["motor"]
    assert motor["count"] == 2 and motor["radial_offset_m"] > 0
    assert not any("fly as one" in n for n in double.notes)
    # The launch mass grows by the second loaded motor (the booster's propellant and hardware lines of the
    # single design's budget) and the second mount tube (OpenRocket instances the clustered tube): 1e-9 kg.
    b1, b2 = sdps.vehicle.budget(single.case), sdps.vehicle.budget(double.case)
    lines = {c["name"]: c["mass_kg"] for c in b1["components"]}
    extra = lines["propellant"] + lines["motor hardware"] + lines["booster_motor_mount"]
    assert b2["ignition"]["mass_kg"] - b1["ignition"]["mass_kg"] == pytest.approx(extra, abs=1e-9)
    f1 = sdps.simulate(single.case, record=False)
    f2 = sdps.simulate(double.case, record=False)
    assert f2.summary["apogee_agl_m"] > f1.summary["apogee_agl_m"]
