"""The study machinery (sampling, batches, constraints, Pareto fronts, the
journal and its resume) on analytic stand-ins with known optima: the same
code path as a study of flights, with a function in place of the flights."""

from __future__ import annotations

import math

import numpy as np
import pytest

import sdps
from sdps.optimize import optimize_function
from sdps.optimize.study import pareto_mask


def _constrained(params):
    # max y = -(x - 0.3)^2 - 0.1 (n - 4)^2 + bonus(c), subject to g = x <= 0.2:
    # the constraint is active, so the optimum is x = 0.2, n = 4, c = "b", y = 0.99.
    bonus = {"a": 0.0, "b": 1.0, "c": 0.5}[params["c"]]
    return {"y": -(params["x"] - 0.3) ** 2 - 0.1 * (params["n"] - 4) ** 2 + bonus, "g": params["x"]}


CONSTRAINED = {
    "variables": [{"key": "x", "low": -1.0, "high": 1.0}, {"key": "n", "low": 1, "high": 8, "integer": True},
                  {"key": "c", "choices": ["a", "b", "c"]}],
    "objectives": [{"maximize": "y"}],
    "constraints": [{"quantity": "g", "max": 0.2}],
    "trials": 200, "seed": 3, "batch": 8,
}


def test_tpe_finds_the_constrained_optimum_of_mixed_variables():
    r = optimize_function(_constrained, CONSTRAINED)
    best = r.best
    # The discrete optimum exactly; the continuous one to within what 200 trials of
    # TPE resolve on an active constraint (seeds 1-3 all end within 0.003 of x = 0.2):
    # 0.2 - x <= 0.01 keeps y within 0.0021 of 0.99 (y = 1 - (0.3 - x)^2 there).
    assert best["params"]["n"] == 4 and best["params"]["c"] == "b"
    assert 0.19 <= best["params"]["x"] <= 0.2
    assert best["objectives"]["y"] == pytest.approx(0.99, abs=0.0022)
    assert r.history["feasible"].sum() > 0
    assert (r.history.loc[r.history["feasible"], "g"] <= 0.2).all()
    assert list(r.history["batch"][:9]) == [0] * 8 + [1]


def test_cmaes_converges_on_a_shifted_sphere():
    # min (x - 0.7)^2 + (y + 1.3)^2 + 2: CMA-ES converges linearly on a sphere;
    # 90 evaluations (15 generations of 6) in 2-D bring it below 1e-4 of the optimum value 2.
    settings = {"variables": [{"key": "x", "low": -3.0, "high": 3.0}, {"key": "y", "low": -3.0, "high": 3.0}],
                "objectives": [{"minimize": "f"}], "sampler": "cmaes", "trials": 90, "batch": 6, "seed": 0}
    r = optimize_function(lambda p: {"f": (p["x"] - 0.7) ** 2 + (p["y"] + 1.3) ** 2 + 2.0}, settings)
    assert r.best["objectives"]["f"] == pytest.approx(2.0, abs=1e-4)
    assert r.best["params"]["x"] == pytest.approx(0.7, abs=0.01)
    assert r.best["params"]["y"] == pytest.approx(-1.3, abs=0.01)


def test_target_objective_reaches_the_target():
    # |x^3 - 8| is 0 at x = 2 only: the target form minimises the distance.
    settings = {"variables": [{"key": "x", "low": 0.0, "high": 4.0}],
                "objectives": [{"quantity": "q", "target": 8.0}], "trials": 60, "seed": 5}
    r = optimize_function(lambda p: {"q": p["x"] ** 3}, settings)
    # dq/dx = 12 at x = 2: 60 TPE trials in 1-D resolve x to ~0.01, |q - 8| < 0.15.
    assert abs(r.best["objectives"]["|q - 8|"] - 8.0) < 0.15 or r.best["objectives"]["|q - 8|"] == pytest.approx(
        8.0, abs=0.15)
    assert r.best["params"]["x"] == pytest.approx(2.0, abs=0.015)
    assert r.history["score_0"].min() == pytest.approx(abs(r.best["objectives"]["|q - 8|"] - 8.0))


def test_nsga2_front_of_schaffer_lies_on_the_pareto_set():
    # Schaffer's problem N.1: f1 = x^2, f2 = (x - 2)^2; the Pareto set is 0 <= x <= 2
    # (the two objectives trade off only between their minima), front f2 = (sqrt(f1) - 2)^2.
    settings = {"variables": [{"key": "x", "low": -5.0, "high": 5.0}],
                "objectives": [{"minimize": "f1"}, {"minimize": "f2"}], "trials": 240, "batch": 24, "seed": 2}
    r = optimize_function(lambda p: {"f1": p["x"] ** 2, "f2": (p["x"] - 2.0) ** 2}, settings)
    assert r.study.sampler == "nsga2"
    x = r.pareto["x"].to_numpy()
    # Every non-dominated design is in the Pareto set (a point outside it is dominated
    # by its projection), and ten generations spread the front over most of it.
    assert ((x >= 0.0) & (x <= 2.0)).all()
    assert x.min() < 0.3 and x.max() > 1.7 and len(x) >= 10
    np.testing.assert_allclose(r.pareto["objective_1"], (np.sqrt(r.pareto["objective_0"]) - 2.0) ** 2, rtol=1e-9)


def test_pareto_mask_against_brute_force():
    rng = np.random.default_rng(4)
    scores = rng.normal(size=(200, 3))
    mask = pareto_mask(scores, ["minimize", "maximize", "minimize"])
    signed = scores * np.array([1, -1, 1])
    for i in range(len(scores)):
        dominated = any(np.all(signed[j] <= signed[i]) and np.any(signed[j] < signed[i]) for j in range(len(scores)))
        assert mask[i] == (not dominated)


class _Kill(BaseException):
    pass


def test_a_killed_study_resumes_to_the_uninterrupted_history(tmp_path):
    settings = dict(CONSTRAINED, trials=24)
    whole = optimize_function(_constrained, settings, output=tmp_path / "whole")
    calls = {"n": 0}

    def dies_in_batch_two(params):
        calls["n"] += 1
        if calls["n"] == 13:  # inside the second batch of 8: trials 8-15 are asked, none told
            raise _Kill()
        return _constrained(params)

    with pytest.raises(_Kill):
        optimize_function(dies_in_batch_two, settings, output=tmp_path / "killed")
    resumed = optimize_function(_constrained, settings, output=tmp_path / "killed", resume=True)
    cols = ["trial", "x", "n", "c", "objective_0", "constraint_0", "feasible"]
    assert resumed.history[cols].equals(whole.history[cols])
    assert resumed.best == whole.best


def test_study_folder_needs_resume_or_overwrite_and_the_same_settings(tmp_path):
    settings = dict(CONSTRAINED, trials=8)
    optimize_function(_constrained, settings, output=tmp_path)
    with pytest.raises(sdps.InputError, match="already holds a study"):
        optimize_function(_constrained, settings, output=tmp_path)
    with pytest.raises(sdps.InputError, match="another case or other"):
        optimize_function(_constrained, dict(settings, seed=4), output=tmp_path, resume=True)
    more = optimize_function(_constrained, dict(settings, trials=16), output=tmp_path, resume=True)
    assert len(more.history) == 16
    again = optimize_function(_constrained, settings, output=tmp_path, overwrite=True)
    assert len(again.history) == 8


def test_failed_evaluations_are_recorded_not_fatal():
    def sometimes_bad(p):
        if p["x"] > 0.5:
            raise sdps.InputError("x > 0.5 is not a valid design")
        return {"y": -p["x"] ** 2, "z": math.nan if p["x"] < -0.5 else 0.0}

    settings = {"variables": [{"key": "x", "low": -1.0, "high": 1.0}], "objectives": [{"maximize": "y"}],
                "constraints": [{"quantity": "z", "max": 1.0}], "trials": 32, "seed": 1}
    r = optimize_function(sometimes_bad, settings)
    bad = r.history[r.history["x"] > 0.5]
    assert (bad["status"] == "invalid_input").all() and bad["reason"].str.contains("not a valid design").all()
    missing = r.history[(r.history["x"] < -0.5) & (r.history["status"] == "ok")]
    assert not missing["feasible"].any()  # a NaN constraint quantity is a missed constraint
    assert abs(r.best["params"]["x"]) <= 0.5
