"""sdps sensitivity: Sobol indices of an additive analytic model recovered
within their confidence intervals (through the same estimator and input
transforms as the flights), the inputs' distributions against the Monte Carlo
runner's, the screening's flights against sdps.sweep, and the command."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from scipy import stats

import sdps
from sdps.cli import main
from sdps.sensitivity import UncertainInput, sensitivity_function
from sdps.sensitivity.inputs import from_montecarlo

ROOT = Path(__file__).resolve().parents[1]
MC_CASE = ROOT / "examples" / "validation-vehicle-montecarlo.toml"


def test_sobol_indices_of_an_additive_model_are_recovered_within_their_intervals():
    # Y = X1 + 2 X2 + 0.5 X3 + cos(theta) + 0 X5, with independent X1 ~ U(0, 1),
    # X2 ~ N(0, 0.15), X3 ~ truncated N(0, 1) on [-1, 1], theta ~ U[0, 360) deg, X5 ~ U(0, 1).
    # An additive model has no interactions: S1_i = ST_i = V_i / sum(V), with
    # V1 = 1/12, V2 = 4 (0.15)^2, V3 = 0.25 Var(truncnorm), V4 = Var(cos) = 1/2, V5 = 0.
    inputs = [UncertainInput("x1", "uniform", low=0.0, high=1.0),
              UncertainInput("x2", "normal", mean=0.0, sd=0.15),
              UncertainInput("x3", "truncated_normal", mean=0.0, sd=1.0, low=-1.0, high=1.0),
              UncertainInput("theta", "uniform_direction"),
              UncertainInput("x5", "uniform", low=0.0, high=1.0)]
    v = np.array([1.0 / 12.0, 4 * 0.15 ** 2, 0.25 * stats.truncnorm.var(-1.0, 1.0), 0.5, 0.0])
    exact = v / v.sum()

    def model(x: pd.DataFrame) -> pd.DataFrame:
        y = x["x1"] + 2 * x["x2"] + 0.5 * x["x3"] + np.cos(np.radians(x["theta"])) + 0.0 * x["x5"]
        return pd.DataFrame({"y": y})

    # 99 % bootstrap intervals: with 10 indices the chance that one true value falls
    # outside by sampling alone is ~10 %, and the seed is fixed, so the test is deterministic.
    r = sensitivity_function(model, inputs, samples=2048, seed=11, confidence=0.99, method="sobol")
    t = r.sobol.set_index("input")
    for name, s in zip(t.index, exact):
        assert abs(t.loc[name, "S1"] - s) <= t.loc[name, "S1_conf"], (name, t.loc[name].to_dict(), s)
        assert abs(t.loc[name, "ST"] - s) <= t.loc[name, "ST_conf"] + 1e-12, (name, t.loc[name].to_dict(), s)
    # Intervals that mean something: narrower than 0.06 at N = 2048.
    assert (t["S1_conf"] < 0.06).all() and (t["ST_conf"] < 0.06).all()
    assert list(r.ranked("y").index[:2]) == ["theta", "x2"]


def test_inputs_have_the_monte_carlo_runners_distributions():
    # The case's [[montecarlo.vary]] inputs as inverse CDFs, against the draws of
    # the Monte Carlo runner itself: 250 samples of each input, a two-sample
    # Kolmogorov-Smirnov test at the 0.1 % level against 20,000 inverse-CDF values.
    tree = json.loads(sdps.load_case(MC_CASE).to_json())
    inputs = from_montecarlo(tree)
    table, _ = sdps.monte_carlo(MC_CASE, samples=250, seed=3)
    u = (np.arange(20000) + 0.5) / 20000
    for inp in inputs:
        p = stats.ks_2samp(table[inp.key], inp.ppf(u)).pvalue
        assert p > 1e-3, (inp.key, inp.describe(), p)


def test_screening_flights_are_those_of_the_sweep_runner(tmp_path):
    r = sdps.sensitivity(MC_CASE, outcomes=["apogee_agl_m", "impact_distance_m"], method="screening",
                         output=tmp_path, plots=True)
    scr = r.screening[r.screening["outcome"] == "apogee_agl_m"].set_index("input")
    nominal = sdps.simulate(MC_CASE).summary["apogee_agl_m"]
    assert r.baseline["apogee_agl_m"] == nominal
    for key in ("motor.thrust_n", "environment.wind.from_deg"):
        levels = scr.loc[key, "levels"]
        sweep = sdps.sweep(MC_CASE, {key: list(levels)}).table["apogee_agl_m"].to_numpy() - nominal
        assert scr.loc[key, "low_delta"] == pytest.approx(sweep.min(), rel=1e-12, abs=1e-9)
        assert scr.loc[key, "high_delta"] == pytest.approx(sweep.max(), rel=1e-12, abs=1e-9)
    # Thrust at its 5th and 95th percentiles: mean -+ 1.645 sd (relative_sd = 0.03 of 2500 N).
    np.testing.assert_allclose(scr.loc["motor.thrust_n", "levels"], 2500 * (1 + np.array([-1, 1]) * 0.03 *
                                                                              stats.norm.ppf(0.95)), rtol=1e-12)
    assert (tmp_path / "plots" / "tornado-apogee_agl_m.png").is_file()
    assert json.loads((tmp_path / "sensitivity.json").read_text())["ranked"]["apogee_agl_m"][0]["rank"] == 1
    # sdps report on the folder: one tornado per outcome whose bars are the screening table's swings.
    import re

    from sdps.report.html import write_report

    page = write_report(tmp_path).read_text()
    figures = json.loads(re.search(r'<script type="application/json" id="sdps-figures">(.*?)</script>', page,
                                   re.S).group(1).replace("<\\/", "</"))
    tornado = figures["plot-tornado-0"]["data"]
    bars = dict(zip(tornado[0]["y"], tornado[0]["x"]))
    assert bars["motor.thrust_n"] == pytest.approx(scr.loc["motor.thrust_n", "low_delta"], rel=1e-12)
    # sdps plot redraws its figures from the folder alone.
    (tmp_path / "plots" / "tornado-apogee_agl_m.png").unlink()
    assert main(["plot", str(tmp_path), "--format", "png"]) == 0
    assert (tmp_path / "plots" / "tornado-apogee_agl_m.png").is_file()


def test_sensitivity_command_and_its_errors(tmp_path, capsys):
    assert main(["sensitivity", str(MC_CASE), "-n", "4", "--outcome", "apogee_agl_m", "--no-progress",
                 "-o", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "apogee_agl_m (case as written" in out and "ST_conf" in out
    samples = pd.read_parquet(tmp_path / "samples.parquet")
    assert len(samples) == 4 * (6 + 2)  # Saltelli's design without second order: N (D + 2) flights
    assert main(["sensitivity", str(MC_CASE), "-n", "6", "--no-progress", "-o", str(tmp_path)]) == 2
    assert "power of 2" in capsys.readouterr().err
    assert main(["sensitivity", str(ROOT / "examples" / "validation-vehicle.toml"), "--no-progress",
                 "-o", str(tmp_path)]) == 2
    assert "nothing to vary" in capsys.readouterr().err
    assert main(["sensitivity", str(MC_CASE), "--outcome", "apogee", "--no-progress", "-o", str(tmp_path)]) == 2
