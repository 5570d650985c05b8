"""sdps optimize on flights: the hybrid's vertical-launch apogee optimum
against a dense sweep, the best design written as a case that flies the same,
the Monte Carlo (robust) quantities against sdps.monte_carlo, the CLI and its
resume, and the checks of the [optimize] section against the case."""

from __future__ import annotations

import json
import math
import tomllib
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import sdps
from sdps.cli import main
from sdps.optimize import CaseEvaluator, config

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = ROOT / "examples"


def _tree(name: str) -> dict:
    with open(EXAMPLES / name, "rb") as f:
        return tomllib.load(f)


def test_hybrid_vertical_apogee_optimum_over_oxidizer_matches_a_dense_sweep():
    tree = _tree("phoenix-hybrid.toml")
    tree["launch"]["rail"]["elevation_deg"] = 90.0
    case = sdps.load_case(tree, base_dir=EXAMPLES)
    key = "motor.tank.n2o_mass_kg"
    # The sweep: every 0.2 kg over the bounds, then every 0.05 kg around its best.
    coarse = sdps.sweep(case, {key: [round(x, 2) for x in np.arange(20.0, 32.8001, 0.2)]}).table
    m0 = float(coarse.loc[coarse["apogee_agl_m"].idxmax(), key])
    fine = sdps.sweep(case, {key: [round(m0 + d, 3) for d in np.arange(-0.4, 0.4001, 0.05)]}).table
    sweep = pd.concat([coarse, fine], ignore_index=True)
    best = sweep.loc[sweep["apogee_agl_m"].idxmax()]
    settings = {"variables": [{"key": key, "low": 20.0, "high": 32.8}], "objectives": [{"maximize": "apogee_agl_m"}],
                "trials": 40, "batch": 8, "seed": 0}
    r = sdps.optimize(case, settings=settings)
    # The optimum is a kink (the grain burns through as the liquid runs out, near 30 kg):
    # apogee rises ~500 m/kg below it and falls ~350 m/kg above, so the sweep's 0.05 kg
    # grid brackets the true peak to 0.05 kg and 25 m. The optimiser's design must lie
    # within one grid step of the sweep's best and its apogee within 25 m of it (above it
    # by at most the 25 m the grid can miss).
    assert abs(r.best["params"][key] - best[key]) <= 0.05 + 1e-9
    assert abs(r.best["objectives"]["apogee_agl_m"] - best["apogee_agl_m"]) <= 25.0
    assert 29.0 < best[key] < 31.0  # the kink of this motor (docs/examples/phoenix-hybrid.md: burn-through ~30 kg)


def test_best_design_is_a_complete_case_that_flies_the_same(tmp_path):
    out = tmp_path / "fins"
    code = main(["optimize", str(EXAMPLES / "optimize-fins.toml"), "--trials", "8", "--no-progress", "-o", str(out)])
    assert code == 0
    history = pd.read_parquet(out / "history.parquet")
    assert len(history) == 8 and set(history["status"]) == {"ok"}
    best = json.loads((out / "best.json").read_text())["best"]
    flight = sdps.simulate(out / "best-case.toml")  # its relative paths rewritten for the new folder
    # The same case flown again: bit for bit (flights are deterministic).
    assert flight.summary["apogee_agl_m"] == best["objectives"]["apogee_agl_m"]
    assert flight.summary["static_margin_at_rail_exit_cal"] >= 2.0
    text = (out / "best-case.toml").read_text()
    assert "[optimize]" not in text and "# Fin sizing of the paper's validation vehicle" in text
    for key, value in best["params"].items():
        assert history.loc[history["trial"] == best["trial"], key].item() == value
    # sdps report on the study's folder: the best design's flight (its apogee, the best trial's) and every
    # trial's objective on the page.
    import re

    from sdps.report.html import write_report

    page = write_report(out).read_text()
    figures = json.loads(re.search(r'<script type="application/json" id="sdps-figures">(.*?)</script>', page,
                                   re.S).group(1).replace("<\\/", "</"))
    points = [y for t in figures["plot-trials"]["data"] for y in t["y"]]
    assert sorted(points) == sorted(history["objective_0"].tolist())
    assert f"{best['objectives']['apogee_agl_m']:,.1f} m AGL" in page
    # sdps plot on it: the convergence figure and the best design's flight figures and tracks.
    assert main(["plot", str(out), "--format", "png"]) == 0
    assert (out / "plots" / "convergence.png").is_file() and (out / "best" / "trajectory.kml").is_file()
    # A resume with more trials continues the study; the first trials are kept.
    assert main(["optimize", str(EXAMPLES / "optimize-fins.toml"), "--trials", "12", "--no-progress", "-o", str(out),
                 "--resume"]) == 0
    more = pd.read_parquet(out / "history.parquet")
    assert len(more) == 12
    pd.testing.assert_frame_equal(more.iloc[:8].reset_index(drop=True), history, check_dtype=False)
    # Without --resume the folder is not overwritten (exit 2: bad input).
    assert main(["optimize", str(EXAMPLES / "optimize-fins.toml"), "--trials", "8", "--no-progress", "-o",
                 str(out)]) == 2


def _robust_case(tmp_path) -> tuple[sdps.Case, dict]:
    tree = _tree("validation-vehicle-montecarlo.toml")
    case = sdps.load_case(tree, base_dir=EXAMPLES)
    # A 30 km square centred on the pad (north/east from the pad, m).
    square = [[-15000.0, -15000.0], [-15000.0, 15000.0], [15000.0, 15000.0], [15000.0, -15000.0]]
    settings = {"variables": [{"key": "motor.thrust_n", "low": 2300.0, "high": 2700.0}],
                "objectives": [{"maximize": "apogee_agl_m"}],
                "constraints": [{"quantity": "impact_distance_m", "statistic": "p95", "max": 14000.0},
                                {"quantity": "probability_inside_range", "min": 0.9},
                                {"quantity": "ellipse_997_margin_m", "min": 0.0},
                                {"quantity": "range_margin_m", "min": 0.0}],
                "robust": {"samples": 24, "seed": 7}, "range": {"north_east_m": square}}
    return case, settings


def test_robust_quantities_are_those_of_the_candidates_monte_carlo(tmp_path):
    case, settings = _robust_case(tmp_path)
    study = config.parse(settings)
    ev = CaseEvaluator(case, study, threads=2)
    got = ev([{"motor.thrust_n": 2600.0}])[0]
    assert got["status"] == "ok"
    q = got["quantities"]
    # The peer: the Monte Carlo runner on the same candidate, samples and seed.
    tree = json.loads(case.to_json())
    tree["motor"]["thrust_n"] = 2600.0
    table, _ = sdps.monte_carlo(sdps.load_case(tree, base_dir=EXAMPLES), samples=24, seed=7)
    d = table["impact_distance_m"].to_numpy()
    assert q["p95(impact_distance_m)"] == pytest.approx(np.percentile(d[np.isfinite(d)], 95), rel=1e-12)
    n, e = table["impact_north_m"].to_numpy(), table["impact_east_m"].to_numpy()
    inside = np.isfinite(n) & (np.abs(n) < 15000.0) & (np.abs(e) < 15000.0)
    assert q["probability_inside_range"] == pytest.approx(inside.mean(), abs=1e-12)
    # The nominal impact's clearance from a square's boundary: 15 km - max(|n|, |e|) inside.
    nominal = sdps.simulate(sdps.load_case(tree, base_dir=EXAMPLES)).summary
    clearance = 15000.0 - max(abs(nominal["impact_north_m"]), abs(nominal["impact_east_m"]))
    assert q["range_margin_m"] == pytest.approx(clearance, abs=1e-6)
    # The 99.7 % ellipse's clearance: its farthest point along north and east from a square's side.
    from sdps.ellipses import dispersion_ellipse, ellipse_boundary

    bn, be = ellipse_boundary(dispersion_ellipse(n[np.isfinite(n)], e[np.isfinite(e)], 0.997), points=181)
    assert q["ellipse_997_margin_m"] == pytest.approx(15000.0 - max(np.abs(bn).max(), np.abs(be).max()), abs=1.0)


def test_a_robust_study_runs_and_records_its_quantities(tmp_path):
    case, settings = _robust_case(tmp_path)
    r = sdps.optimize(case, settings=dict(settings, trials=4, batch=4, seed=1), threads=2)
    assert len(r.history) == 4 and "p95(impact_distance_m)" in r.history
    for i in range(4):
        row = r.history.iloc[i]
        meets = row["constraint_0"] <= 14000.0 and row["constraint_1"] >= 0.9 and row["constraint_2"] >= 0.0 \
            and row["constraint_3"] >= 0.0
        assert bool(row["feasible"]) == bool(meets)


@pytest.mark.parametrize("change, match", [
    ({"variables": [{"key": "vehicle.components.fins.spam", "low": 0.1, "high": 0.2}]}, "has no key 'spam'"),
    ({"variables": [{"key": "vehicle.components.finz.span_m", "low": 0.1, "high": 0.2}]}, "names: nose"),
    ({"variables": [{"key": "vehicle.components.fins.span_m", "low": -0.1, "high": 0.2}]},
     r"optimize.variables\[0\].low = -0.1"),
    ({"objectives": [{"maximize": "apogee"}]}, "'apogee' is not a number of the flight's summary"),
    ({"constraints": [{"quantity": "apogee_agl_m", "statistic": "p95", "min": 1.0}]}, "no \\[\\[montecarlo.vary"),
])
def test_section_checked_against_the_case(change, match):
    tree = _tree("optimize-fins.toml")
    tree["optimize"].update(change)
    with pytest.raises(sdps.InputError, match=match):
        sdps.optimize(sdps.load_case(tree, base_dir=EXAMPLES), trials=1)


@pytest.mark.parametrize("section, key", [
    ({"variables": []}, "optimize.variables"),
    ({"variables": [{"key": "a", "low": 1.0, "high": 1.0}]}, "optimize.variables[0].high"),
    ({"variables": [{"key": "a", "low": 0.0, "high": 1.0, "step": 2.0}]}, "optimize.variables[0].step"),
    ({"variables": [{"key": "a", "choices": ["x"]}]}, "optimize.variables[0].choices"),
    ({"variables": [{"key": "a", "low": 0.0, "high": 1.0, "spam": 1}]}, "optimize.variables[0].spam"),
    ({"objectives": [{"maximize": "q", "minimize": "q"}]}, "optimize.objectives[0]"),
    ({"objectives": [{"maximize": "q", "statistic": "p100"}]}, "optimize.objectives[0].statistic"),
    ({"constraints": [{"quantity": "q"}]}, "optimize.constraints[0].min"),
    ({"constraints": [{"quantity": "probability_inside_range", "min": 0.9}]}, "optimize.constraints[0]"),
    ({"sampler": "cmaes", "constraints": [{"quantity": "q", "max": 1.0}]}, "optimize.sampler"),
    ({"trials": 0}, "optimize.trials"),
    ({"range": {"north_east_m": [[0, 0], [1, 1]]}}, "optimize.range.north_east_m"),
])
def test_section_errors_name_the_key(section, key):
    base = {"variables": [{"key": "a", "low": 0.0, "high": 1.0}], "objectives": [{"maximize": "q"}]}
    base.update(section)
    with pytest.raises(sdps.InputError) as exc:
        config.parse(base)
    assert exc.value.key == key, str(exc.value)
    assert "\n" not in str(exc.value)


def test_a_case_with_an_optimize_section_flies_as_written():
    # The core keeps [optimize] as written and a flight ignores it.
    f = sdps.simulate(EXAMPLES / "optimize-fins.toml")
    tree = json.loads(sdps.load_case(EXAMPLES / "optimize-fins.toml").to_json())
    assert tree["optimize"]["objectives"] == [{"maximize": "apogee_agl_m"}]
    assert math.isfinite(f.summary["apogee_agl_m"])


def test_deployment_speed_is_a_quantity_of_the_nominal_flight():
    # A constraint on the main parachute's deployment speed reads the flight summary's
    # deployments (the peer: sdps.simulate of the same design).
    tree = _tree("validation-vehicle-parachute.toml")
    case = sdps.load_case(tree, base_dir=EXAMPLES)
    settings = {"variables": [{"key": "recovery.parachutes.main.cd", "low": 0.5, "high": 1.5}],
                "objectives": [{"minimize": "impact_speed_m_s"}],
                "constraints": [{"quantity": "deployment.main.speed_m_s", "max": 100.0}]}
    ev = CaseEvaluator(case, config.parse(settings), threads=1)
    got = ev([{"recovery.parachutes.main.cd": 1.2}])[0]["quantities"]
    tree["recovery"]["parachutes"][0]["cd"] = 1.2
    flight = sdps.simulate(sdps.load_case(tree, base_dir=EXAMPLES)).summary
    (main_chute,) = [d for d in flight["deployments"] if d["name"] == "main"]
    assert got["deployment.main.speed_m_s"] == main_chute["speed_m_s"]
    assert got["impact_speed_m_s"] == flight["impact_speed_m_s"]
    assert got["recovery.parachutes.main.cd"] == 1.2


def test_a_case_without_a_study_is_one_line_and_exit_2(tmp_path, capsys):
    with pytest.raises(sdps.InputError, match=r"no \[optimize\] section"):
        sdps.optimize(EXAMPLES / "validation-vehicle.toml")
    assert main(["optimize", str(EXAMPLES / "validation-vehicle.toml"), "-o", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "docs/optimize.md" in err


def test_a_range_in_latitude_and_longitude_is_the_same_polygon_from_the_pad():
    # Corners of a 30 km square given as geodetic points (PadFrame.to_geodetic, on the
    # surface through the pad) come back as the same north/east corners: the tangent-plane
    # drop is undone, so they agree to well below a millimetre.
    from sdps.geo import PadFrame

    pad = PadFrame(-34.5833, 20.3167, 0.0)
    square = [(-15000.0, -15000.0), (-15000.0, 15000.0), (15000.0, 15000.0), (15000.0, -15000.0)]
    lat, lon, _ = pad.to_geodetic([p[0] for p in square], [p[1] for p in square])
    section = {"variables": [{"key": "a", "low": 0.0, "high": 1.0}], "objectives": [{"maximize": "q"}],
               "range": {"latitude_longitude_deg": [[float(a), float(b)] for a, b in zip(lat, lon)]}}
    study = config.parse(section, pad)
    np.testing.assert_allclose(study.range_north_east_m, square, atol=1e-3)
    with pytest.raises(sdps.InputError, match="launch site"):
        config.parse(section)
