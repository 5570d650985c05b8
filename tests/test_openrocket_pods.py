"""OpenRocket's pod designs imported with their pods ([[vehicle.pods]]) and flown, against the values
OpenRocket stored in them (../shared/validation/openrocket, read at run time: the designs are GPL).

pods-airframes-and-winglets flies two wing pods and a horizontal-stabiliser pod; parallel-booster-staging's
boosters ride on as pods where their configuration has no motor (with motors they separate:
tests/test_openrocket_staged.py); pods-powered-with-recovery-deployment's pods ride its booster stage, with a
motor in each where the configuration lights them.
"""

from __future__ import annotations

import copy
import importlib.util
import math
import sys
import warnings
from pathlib import Path

import numpy as np
import pytest

import sdps
from sdps.openrocket import import_ork
from sdps.openrocket.document import read_document

ROOT = Path(__file__).resolve().parent.parent
SHARED = ROOT.parent / "shared" / "validation" / "openrocket"
pytestmark = pytest.mark.skipif(not SHARED.exists(), reason="../shared/validation/openrocket is absent")
WINGLETS = "pods-airframes-and-winglets"


def script(name: str, file: str):
    spec = importlib.util.spec_from_file_location(name, ROOT / "scripts" / file)
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module  # dataclasses resolve their module by name
    spec.loader.exec_module(module)
    return module


def quiet_import(design: str, simulation: int | None = None):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return import_ork(SHARED / "ork" / f"{design}.ork", simulation=simulation)


def without_pods(case: dict) -> dict:
    out = copy.deepcopy(case)
    out["vehicle"]["components"] = [c for c in out["vehicle"]["components"] if "pod" not in c]
    out["vehicle"].pop("pods", None)
    return out


def test_pod_sets_sit_on_openrockets_ring():
    # The ring radius by OpenRocket's RadiusMethod "relative": the pod set's radius offset plus the
    # parent body tube's outer radius plus the pod's largest body radius (its ComponentAssembly
    # bounding radius), from the values in the design; the pod's first component at the pod set's
    # place: "bottom" -0.0127 m from the airframe's aft end, the set as long as its stacked children.
    imported = quiet_import(WINGLETS)
    root = read_document(SHARED / "ork" / f"{WINGLETS}.ork")
    sets = {p.findtext("name"): p for p in root.iter("podset")}
    airframe = next(b for b in root.iter("bodytube") if b.findtext("name") == "Airframe")
    r_body = float(airframe.findtext("radius"))
    wing = sets["Wing pods"]
    r_pod = float(next(b for b in wing.iter("bodytube")).findtext("radius"))
    pods = {p["name"]: p for p in imported.case["vehicle"]["pods"]}
    assert pods["wing_pods"]["count"] == int(wing.findtext("instancecount")) == 2
    assert pods["wing_pods"]["radial_offset_m"] == pytest.approx(
        float(wing.findtext("radiusoffset")) + r_body + r_pod, abs=1e-12)
    assert pods["wing_pods"]["angle_deg"] == pytest.approx(float(wing.findtext("angleoffset")))
    # The stabiliser pod's body is a phantom tube (radius 0): the ring is the offset plus the body's radius.
    assert pods["horizontal_stab_pod"]["radial_offset_m"] == pytest.approx(
        float(sets["Horizontal stab pod"].findtext("radiusoffset")) + r_body, abs=1e-12)
    nose = next(n for n in root.iter("nosecone") if n.findtext("name") == "Nose Cone")
    aft = float(nose.findtext("length")) + float(airframe.findtext("length"))
    stacked = sum(float(c.findtext("length")) for c in wing.find("subcomponents"))
    comps = {c["name"]: c for c in imported.case["vehicle"]["components"]}
    assert comps["pod_nose"]["pod"] == "wing_pods"
    assert comps["pod_nose"]["position_m"] == pytest.approx(aft - stacked + float(wing.findtext("axialoffset")),
                                                            abs=1e-12)
    assert comps["horizontal_stabilizer"]["pod"] == "horizontal_stab_pod"
    assert not any("pods are not flown" in n for n in imported.notes)


def test_winglets_drag_and_cp_against_openrockets_stored_steps():
    # OpenRocket's total CD and CP of every stored step in free flight at small incidence (5
    # simulations, 638 steps, Mach 0.1-0.34), beside the estimate of the imported design at each
    # step's Mach number (scripts/openrocket_aero_comparison.py). With the pods the CD is OpenRocket's
    # to 0.0003 % on average and 0.16 % at worst (1 % asserted, in every Mach bin): the pods' friction,
    # noses, tail cones and the stabiliser fins are a fifth of the drag, and without them the CD is
    # 19.9 % low (more than 10 % asserted). The CP: the pods move it 4.1 mm aft, to 0.24 calibres
    # forward of OpenRocket's on average (0.3 asserted). What is left is likely the many one- and
    # two-fin sets of this design (vertical and ventral fins, wings, the stabiliser pair): OpenRocket
    # takes their normal force at the flow's actual roll angle, the estimate averages it over roll.
    aero = script("oraero", "openrocket_aero_comparison.py")
    rows, imported, info = aero.compare(WINGLETS, None, None, [1, 2, 3, 4, 5])
    summary = aero.summary(rows, info["reference_length_m"])
    assert abs(summary["cd_mean_pct"]) < 1.0 and summary["cd_max_abs_pct"] < 1.0, summary
    bins = aero.binned(rows)
    assert (bins["cd_dev_pct"].abs() < 1.0).all(), bins
    assert abs(summary["cp_mean_cal"]) < 0.3, summary
    bare = without_pods(imported.case)
    bare["aerodynamics"] = {"estimate_altitude_m": info["altitude_m"]}
    p = sdps.aero.estimate(bare).points
    cd_bare = np.interp(rows["Mach number"], p["mach"], p["cd_power_off"])
    assert float((cd_bare / rows["Drag coefficient"] - 1).mean()) < -0.10
    cp_bare = np.interp(rows["Mach number"], p["mach"], p["cp_station_m"])
    cp_or = rows["CP location"].to_numpy()
    assert abs(np.mean(rows["cp_ours"] - cp_or)) < abs(np.mean(cp_bare - cp_or))


def test_pod_designs_apogee_against_openrockets_stored_results():
    flights = script("orflights", "openrocket_flights.py")

    def apogee(design: str, i: int) -> tuple[float, float, list]:
        row = flights.fly(design, i)
        assert not row.error, (design, i, row.error)
        return row.sdps["maxaltitude"], row.openrocket["maxaltitude"], row.notes

    # pods-airframes-and-winglets, every stored simulation (A8 to D16): within 0.31 % of OpenRocket's
    # apogee (1 % asserted: OpenRocket's unseeded 10 % turbulence alone moves it about 1 % at most).
    for i in range(1, 6):
        ours, theirs, _ = apogee(WINGLETS, i)
        assert ours == pytest.approx(theirs, rel=0.01), (i, ours, theirs)
    # parallel-booster-staging, simulation 2: the sustainer's I115W only; the boosters have no motor in this
    # configuration, so they never reach their separation event (the E12s' ejection) and ride on as pods, as
    # OpenRocket carries them: +0.04 % (1 % asserted). Simulation 1, with the boosters, is in
    # tests/test_openrocket_staged.py.
    ours, theirs, notes = apogee("parallel-booster-staging", 2)
    assert ours == pytest.approx(theirs, rel=0.01)
    assert any("never reaches its separation event" in n for n in notes)
    # pods-powered-with-recovery-deployment, "Unpowered Pods": the two-stage flight with its pods on the
    # booster stage and no motor in them: the sustainer's apogee 1.8 % below OpenRocket's (3 %
    # asserted: the staged flights' differences of tests/test_openrocket_staged.py, at a booster
    # separation by the ejection of a B6).
    ours, theirs, _ = apogee("pods-powered-with-recovery-deployment", 2)
    assert ours == pytest.approx(theirs, rel=0.03)
    assert math.isfinite(ours)
    # "Sustainer Only" and "BoosterOnly": the booster stage never separates and flies as part of the
    # vehicle (its pods' A10s lit with the B6 in the second): +0.16 % and -0.03 % (1 % asserted).
    for i in (3, 4):
        ours, theirs, notes = apogee("pods-powered-with-recovery-deployment", i)
        assert ours == pytest.approx(theirs, rel=0.01), (i, ours, theirs)
        assert any("never separates" in n for n in notes)


def test_motors_in_pods_push_off_the_axis_where_openrocket_pushes_along_it():
    # pods-powered-with-recovery-deployment, "Powered Pods": a B6 on the axis and an A3 in each of two single
    # pods at +-120 deg on the booster stage. The A3s' thrusts sum to a force off the axis, and sdps flies its
    # moment about the CG (flight/motor_set.rs): the vehicle, off a 0.15 m rod, pitches to 60 deg and the
    # sustainer peaks 13 % below OpenRocket's 342.6 m. OpenRocket applies every motor's thrust along the axis
    # (its steppers sum the thrusts into the axial force; the moments are the aerodynamic ones only): with the
    # pods' motors moved onto the axis sdps gives OpenRocket's apogee to -0.08 % (1 % asserted), so the
    # difference is that moment, and the launch mass is OpenRocket's with the pods' motors (0.148 kg).
    imported = quiet_import("pods-powered-with-recovery-deployment", 1)
    theirs = 342.565
    lower = imported.case["stages"][0]
    assert [m.get("count", 1) for m in lower["motors"]] == [1, 1]
    assert all(m["radial_offset_m"] > 0 for m in lower["motors"])
    assert sdps.vehicle.budget(imported.case)["ignition"]["mass_kg"] == pytest.approx(0.148, abs=0.0006)
    flight = sdps.simulate(imported.case, record=False)
    assert flight.summary["apogee_agl_m"] < 0.9 * theirs
    on_axis = copy.deepcopy(imported.case)
    for m in on_axis["stages"][0]["motors"]:
        m.update(radial_offset_m=0.0)
        m.pop("angle_deg", None)
    flight = sdps.simulate(on_axis, record=False)
    assert flight.summary["apogee_agl_m"] == pytest.approx(theirs, rel=0.01)


def test_a_flipped_nose_cone_weighs_as_its_reversed_profile():
    # The tail cone's point mass against the closed forms of a solid half ellipsoid of revolution
    # (semi-axis L along the axis, base radius R): m = rho 2/3 pi R^2 L, CG 3/8 L from the base
    # (5/8 L from the tip), Ixx = 2/5 m R^2, Iyy about the base centre m (R^2 + L^2)/5 moved to the
    # CG; and of a solid cone: m = rho pi R^2 L/3, CG 3/4 L from the tip, Ixx = 3/10 m R^2,
    # Iyy = 3/80 m (4 R^2 + L^2). 1e-5: the midpoint rule on 2000 slices (the ellipsoid's square-root
    # end converges as n^-1.5).
    from sdps.openrocket.components import _reversed_profile_mass

    rho, big_l, big_r = 112.0, 0.0127, 0.0068707
    e = _reversed_profile_mass("ellipsoid", None, big_l, big_r, None, {"density_kg_m3": rho})
    m = rho * 2 / 3 * math.pi * big_r ** 2 * big_l
    assert e["mass_kg"] == pytest.approx(m, rel=1e-5)
    assert e["from_tip_m"] == pytest.approx(5 / 8 * big_l, rel=1e-5)
    assert e["inertia_kg_m2"][0] == pytest.approx(0.4 * m * big_r ** 2, rel=1e-5)
    assert e["inertia_kg_m2"][1] == pytest.approx(m * (big_r ** 2 + big_l ** 2) / 5 - m * (3 / 8 * big_l) ** 2,
                                                  rel=1e-5)
    c = _reversed_profile_mass("conical", None, big_l, big_r, None, {"density_kg_m3": rho})
    m = rho * math.pi * big_r ** 2 * big_l / 3
    assert c["mass_kg"] == pytest.approx(m, rel=1e-5)
    assert c["from_tip_m"] == pytest.approx(0.75 * big_l, rel=1e-5)
    assert c["inertia_kg_m2"][0] == pytest.approx(0.3 * m * big_r ** 2, rel=1e-5)
    assert c["inertia_kg_m2"][1] == pytest.approx(3 / 80 * m * (4 * big_r ** 2 + big_l ** 2), rel=1e-5)
    # An override mass keeps the distribution.
    o = _reversed_profile_mass("ellipsoid", None, big_l, big_r, None, {"mass_kg": 0.001})
    assert o["mass_kg"] == pytest.approx(0.001, rel=1e-12) and o["from_tip_m"] == pytest.approx(e["from_tip_m"])
