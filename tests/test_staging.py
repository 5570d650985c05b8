"""Staged flights from Python and the command line: the dropped stages are the flight's ``bodies``,
written and read back, printed, and refused by the one-body commands with one line.

The physics of the split is checked in crates/sdps-core/tests/suite/staging.rs (momentum conserved, each body
the free particle in a vacuum); here: the example flies, its parts add up, and the booster's descent
under its parachute ends at the closed-form terminal speed.
"""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest

import sdps
from sdps.env import atmosphere, gravity

ROOT = Path(__file__).resolve().parent.parent
EXAMPLE = ROOT / "examples" / "two-stage-validation-vehicle.toml"


@pytest.fixture(scope="module")
def flight():
    return sdps.simulate(EXAMPLE)


def test_the_dropped_stage_is_a_body_of_its_own(flight):
    assert [b.case_name for b in flight.bodies] == ["booster"]
    booster = flight.bodies[0]
    sep = next(e for e in flight.events if e["name"] == "separation_booster")
    # Burnout at 3.0 s plus the 0.5 s delay of the case.
    assert sep["time_s"] == pytest.approx(3.5, abs=1e-9)
    assert booster.history["time_s"].iloc[0] == pytest.approx(sep["time_s"], abs=1e-12)
    # Both land on their own; the sustainer lit 1 s after the separation burns for 25 s.
    assert flight.summary["end_reason"] == booster.summary["end_reason"] == "ground impact"
    burnouts = [e["time_s"] for e in flight.events if e["name"] == "burnout"]
    assert burnouts == pytest.approx([3.0, 3.5 + 1.0 + 25.0], abs=1e-9)
    # Masses: the stack's just before the split is the sum of the parts' just after it.
    at = flight.history.index[flight.history["time_s"] == sep["time_s"]][0]
    stack = flight.history.loc[at, "mass_kg"]
    upper = flight.history.loc[at + 1, "mass_kg"]
    assert stack == pytest.approx(upper + booster.history["mass_kg"].iloc[0], rel=1e-9)
    # The booster under its canopy at the ground: the parachute's terminal speed, v = sqrt(2 m g /
    # (rho Cd A)) at the pad (J2 gravity with the centrifugal term, US 1976 air); 1 %: the chute's
    # drag only is flown under canopy, and the last metres are still settling.
    last = booster.history.iloc[-1]
    assert last["phase"] == "under_canopy"
    chute = 1.5 * math.pi * 2.0 ** 2 / 4
    g = gravity(-34.5833, 0.0, model="j2").magnitude_m_s2
    v = math.sqrt(2 * last["mass_kg"] * g / (float(atmosphere(0.0).density_kg_m3) * chute))
    assert last["v_down_m_s"] == pytest.approx(v, rel=0.01)


def test_results_and_the_command_line_carry_every_body(tmp_path):
    r = subprocess.run([sys.executable, "-m", "sdps", "run", str(EXAMPLE), "-o", str(tmp_path / "out")],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert "booster" in r.stdout and "separated at t = 3.50 s" in r.stdout
    assert (tmp_path / "out" / "bodies" / "booster" / "summary.json").is_file()
    back = sdps.Flight.load(tmp_path / "out")
    assert [b.summary["name"] for b in back.bodies] == ["booster"]
    assert back.bodies[0].summary["apogee_agl_m"] > 100


def test_a_staged_monte_carlo_gives_every_body_its_landing_ellipse():
    # Each sample flies the whole staged vehicle: the table has the booster's landing columns beside
    # the upper stage's, the summary an ellipse per body; a sample is a pure function of (seed, index).
    import tomllib

    case = tomllib.loads(EXAMPLE.read_text())
    case["environment"]["wind"] = {"speed_m_s": 4.0, "from_deg": 270.0}
    case["montecarlo"] = {"samples": 12, "seed": 3, "vary": [
        {"key": "aerodynamics.scale.cd", "dist": "normal", "mean": 1.0, "sd": 0.1},
        {"key": "environment.wind.speed_m_s", "dist": "uniform", "low": 0.0, "high": 8.0},
        {"key": "environment.wind.from_deg", "dist": "uniform_direction"}]}
    loaded = sdps.load_case(case, base_dir=EXAMPLE.parent)
    a = sdps.monte_carlo(loaded, threads=1)
    b = sdps.monte_carlo(loaded, threads=2)
    t = a.table
    assert (t["status"] == "ok").all()
    for col in ("booster.impact_east_m", "booster.impact_north_m", "booster.apogee_agl_m", "booster.under_canopy"):
        assert col in t.columns
    assert t["booster.under_canopy"].all() and not t["under_canopy"].any()  # the sustainer lands ballistic
    # The booster lands near the pad (under its chute from ~1.6 km), the sustainer ~11 km downrange.
    assert (t["booster.impact_distance_m"] < t["impact_distance_m"]).all()
    pd.testing.assert_frame_equal(t, b.table)
    land = a.summary["bodies_landing"]["booster"]
    assert land["count"] == 12 and len(land["ellipses"]) == 3
    text = sdps.dispersion.format_summary(a.summary)
    assert "booster landing (12 impacts)" in text
    # Both bodies' impacts and ellipses on one map (the range-safety view): the booster is a run of its own.
    from sdps.dispersion_plots import body_runs

    runs = body_runs(t, a.summary)
    assert [r[0] for r in runs] == ["booster"] and len(runs[0][1]) == 12
    assert runs[0][1]["impact_east_m"].tolist() == t["booster.impact_east_m"].tolist()
    fig = a.plot_dispersion(map=False)
    labels = [h.get_label() for h in fig.axes[0].get_legend().legend_handles]
    assert any(lab.startswith("booster: 12 impacts") for lab in labels), labels


def test_a_booster_parachute_failure_is_a_failure_of_that_stage():
    # [[montecarlo.fail]] what = "stages.booster.recovery.parachutes.booster_main": in the samples where
    # it occurs the booster lands ballistic, in the others under its canopy; the upper stage is untouched.
    import tomllib

    case = tomllib.loads(EXAMPLE.read_text())
    case["montecarlo"] = {"samples": 10, "seed": 5,
                          "vary": [{"key": "aerodynamics.scale.cd", "dist": "normal", "mean": 1.0, "sd": 0.05}],
                          "fail": [{"what": "stages.booster.recovery.parachutes.booster_main", "probability": 0.5}]}
    t = sdps.monte_carlo(sdps.load_case(case, base_dir=EXAMPLE.parent), threads=1).table
    failed = t["fail.stages.booster.recovery.parachutes.booster_main"].astype(bool)
    assert 0 < failed.sum() < len(t)
    assert (t["booster.under_canopy"] == ~failed).all()
    assert (t.loc[failed, "booster.impact_speed_m_s"] > 3 * t.loc[~failed, "booster.impact_speed_m_s"].max()).all()
    bad = dict(case, montecarlo={**case["montecarlo"], "fail": [{"what": "stages.booster.recovery.parachutes.nope",
                                                                 "probability": 0.5}]})
    with pytest.raises(sdps.InputError, match="stages.booster.recovery.parachutes.booster_main"):
        sdps.monte_carlo(sdps.load_case(bad, base_dir=EXAMPLE.parent), threads=1)


def test_the_flight_figures_draw_every_body(flight):
    # The ground track, the 3-D trajectory and the summary's altitude panel carry the dropped
    # booster's track and landing point beside the sustainer's: the lines drawn are the histories.
    import matplotlib

    matplotlib.use("Agg")
    from sdps import plots

    booster = flight.bodies[0]
    fig = plots.ground_track(flight, map=False)
    ax = fig.axes[0]
    labels = [line.get_label() for line in ax.get_lines()]
    assert "booster (dropped)" in labels and any(lb.startswith("booster impact") for lb in labels)
    line = next(line for line in ax.get_lines() if line.get_label() == "booster (dropped)")
    assert line.get_xdata() == pytest.approx(booster.history["east_m"].to_numpy() / 1e3)
    # The axes hold the booster's landing point and the sustainer's.
    for s in (flight.summary, booster.summary):
        x, y = s["impact_east_m"] / 1e3, s["impact_north_m"] / 1e3
        assert ax.get_xlim()[0] <= x <= ax.get_xlim()[1] and ax.get_ylim()[0] <= y <= ax.get_ylim()[1]
    fig3 = plots.trajectory_3d(flight)
    assert any(t.get_text() == "booster (dropped)" for t in fig3.axes[0].get_legend().get_texts())
    summary = plots.summary_figure(flight, map=False)
    altitude = summary.axes[0]
    line = next(line for line in altitude.get_lines() if line.get_label() == "booster (dropped)")
    assert max(line.get_ydata()) == pytest.approx(booster.summary["apogee_agl_m"] / 1e3, rel=1e-3)
    matplotlib.pyplot.close("all")


def test_the_budget_of_a_staged_vehicle_is_the_stack_at_the_launch(flight):
    # sdps vehicle / sdps.vehicle.budget of a staged case: every stage's components, the booster's motor
    # and the sustainer's motor loaded and unlit: the mass and CG the staged flight starts with (its
    # first history row, built by the staged setup rather than the report).
    report = sdps.vehicle.budget(EXAMPLE)
    first = flight.history.iloc[0]
    assert report["ignition"]["mass_kg"] == pytest.approx(first["mass_kg"], rel=1e-12)
    assert report["ignition"]["cg_station_m"] == pytest.approx(first["cg_station_m"], abs=1e-12)
    names = [c["name"] for c in report["components"]]
    assert any(n.startswith("motor of ") and "unlit" in n for n in names), names
    # Its burnout is the booster's: the stack just before the separation, the sustainer still loaded.
    sep = next(e for e in flight.events if e["name"] == "separation_booster")
    at = flight.history.index[flight.history["time_s"] == sep["time_s"]][0]
    assert report["burnout"]["mass_kg"] == pytest.approx(flight.history.loc[at, "mass_kg"], rel=1e-9)


STRAP_ONS = ROOT / "examples" / "strap-on-boosters.toml"


def test_strap_on_boosters_separate_as_one_body_per_pod(tmp_path):
    # examples/strap-on-boosters.toml: the core's J350W and two H128W boosters lit at the launch, the boosters
    # separating 0.3 s after their burnout. Each booster is a body of its own, written in bodies/<name>/; they
    # start at their pods' places, 2 x 0.046 m apart across the core (1e-6 m: the split's geometry), and
    # each lands under its own parachute at its terminal speed (1 %, as the two-stage example's booster).
    flight = sdps.simulate(STRAP_ONS)
    assert [b.case_name for b in flight.bodies] == ["boosters_1", "boosters_2"]
    sep = next(e["time_s"] for e in flight.events if e["name"] == "separation_boosters")
    burnout = next(e["time_s"] for e in flight.events if e["name"] == "burnout_motor_1")
    assert sep == pytest.approx(burnout + 0.3, abs=1e-9)
    b1, b2 = (b.history.iloc[0] for b in flight.bodies)
    gap = math.dist((b1["north_m"], b1["east_m"], b1["down_m"]), (b2["north_m"], b2["east_m"], b2["down_m"]))
    assert gap == pytest.approx(2 * 0.046, abs=1e-6)
    # The core burns on past the separation: thrust in the upper stage's first row after it.
    after = flight.history[flight.history["time_s"] > sep].iloc[0]
    assert after["thrust_n"] > 0
    for b in flight.bodies:
        last = b.history.iloc[-1]
        assert last["phase"] == "under_canopy" and b.summary["end_reason"] == "ground impact"
        chute = 0.8 * math.pi * 0.45 ** 2 / 4
        g = gravity(32.990, 0.0, model="j2").magnitude_m_s2
        v = math.sqrt(2 * last["mass_kg"] * g / (float(atmosphere(1401.0).density_kg_m3) * chute))
        assert last["v_down_m_s"] == pytest.approx(v, rel=0.01)
    r = subprocess.run([sys.executable, "-m", "sdps", "run", str(STRAP_ONS), "-o", str(tmp_path / "out")],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert "boosters_1" in r.stdout and "boosters_2" in r.stdout
    back = sdps.Flight.load(tmp_path / "out")
    assert [b.case_name for b in back.bodies] == ["boosters_1", "boosters_2"]


def test_a_strap_on_monte_carlo_gives_each_booster_its_landing_columns():
    import tomllib

    case = tomllib.loads(STRAP_ONS.read_text())
    case["montecarlo"] = {"samples": 6, "seed": 2, "vary": [
        {"key": "environment.wind.speed_m_s", "dist": "uniform", "low": 0.0, "high": 6.0}],
        "fail": [{"what": "stages.boosters.motor.no_ignition", "probability": 0.5}]}
    t = sdps.monte_carlo(sdps.load_case(case, base_dir=STRAP_ONS.parent), threads=1).table
    assert (t["status"] == "ok").all()
    for body in ("boosters_1", "boosters_2"):
        assert f"{body}.impact_north_m" in t.columns and t[f"{body}.apogee_agl_m"].notna().all()
    # A sample whose boosters do not light flies lower than one whose boosters do (the core alone lifts them).
    # (seed 2 fails sample 5 only: the draw is a pure function of the seed and the index.)
    failed = t["fail.stages.boosters.motor.no_ignition"]
    assert failed.any() and (~failed).any()
    assert t.loc[failed, "apogee_agl_m"].max() < t.loc[~failed, "apogee_agl_m"].min()


def test_the_budget_of_a_set_of_motors_lists_every_motors_hardware():
    # sdps vehicle of the strap-on example: every line of the budget adds up to the stack's mass at the
    # ignition (1e-9 kg: the mass model composes the same parts), with a hardware line per motor (the two
    # H128Ws at their pods, the J350W on the axis) at the hardware mass the database gives each.
    budget = sdps.vehicle.budget(STRAP_ONS)
    lines = budget["components"]
    assert sum(c["mass_kg"] for c in lines) == pytest.approx(budget["ignition"]["mass_kg"], abs=1e-9)
    hardware = {c["name"]: c["mass_kg"] for c in lines if c["name"].startswith("motor hardware")}
    assert len(hardware) == 3
    assert sorted(hardware.values()) == pytest.approx([0.1075, 0.1075, 0.2900], abs=6e-5)
