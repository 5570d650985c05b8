"""Sobol indices and one-at-a-time screening of a model given as a function
of its inputs.

Sobol: Saltelli's sampling scheme on a scrambled Sobol sequence and the
estimators of Saltelli et al. (2010, "Variance based sensitivity analysis of
model output. Design and estimator for the total sensitivity index", Comput.
Phys. Commun. 181, eq. (b) of Table 2 for the first order) and Jansen (1999,
eq. (f) of the same table, the total order), as SALib implements them
(``SALib.sample.sobol``, ``SALib.analyze.sobol``); the confidence intervals
are SALib's bootstrap over the N base samples. N (a power of 2) base samples
cost N (D + 2) model runs for D inputs.

Screening: each input alone at its 5th and 95th percentiles (a direction at the
eight compass points, where the 5-95 % range would be a narrow arc), the others
as in the case; the swing of each outcome from the case as written. Cheap (2 D
runs, 8 for a direction) and easy to read, but blind to interactions: the
Sobol total order is the measure that counts them.
"""

from __future__ import annotations

from typing import Callable, Sequence

import numpy as np
import pandas as pd

from sdps.errors import InputError
from sdps.sensitivity.inputs import UncertainInput

__all__ = ["sobol_samples", "sobol_indices", "screening_points", "screening_table", "COMPASS_DEG"]

COMPASS_DEG = (0.0, 45.0, 90.0, 135.0, 180.0, 225.0, 270.0, 315.0)
SCREEN_PROBABILITIES = (0.05, 0.95)


def _problem(inputs: Sequence[UncertainInput]) -> dict:
    return {"num_vars": len(inputs), "names": [i.key for i in inputs], "bounds": [[0.0, 1.0]] * len(inputs)}


def sobol_samples(inputs: Sequence[UncertainInput], base_samples: int, seed: int) -> pd.DataFrame:
    """The Saltelli design: N (D + 2) rows of input values (columns by key)."""
    from SALib.sample import sobol as saltelli

    if base_samples < 2 or base_samples & (base_samples - 1):
        raise InputError(f"samples = {base_samples}: expected a power of 2 (the Sobol sequence's balance needs it), "
                         f"e.g. 256 or 512", key="samples", value=str(base_samples), expected="a power of 2")
    if len(inputs) < 1:
        raise InputError("a sensitivity study needs at least one [[montecarlo.vary]] input", key="montecarlo.vary")
    u = saltelli.sample(_problem(inputs), base_samples, calc_second_order=False, scramble=True, seed=seed)
    # The sequence can touch 0 exactly; keep the inverse CDFs finite.
    u = np.clip(u, 1e-12, 1.0 - 1e-12)
    return pd.DataFrame({i.key: i.ppf(u[:, j]) for j, i in enumerate(inputs)})


def sobol_indices(inputs: Sequence[UncertainInput], outcomes: pd.DataFrame, confidence: float = 0.95,
                  resamples: int = 1000, seed: int = 0) -> pd.DataFrame:
    """First and total order indices of each outcome column (rows: outcome,
    input), with the half-widths of their ``confidence`` bootstrap intervals.
    An outcome with missing values (a flight that did not land) gets NaN indices."""
    from SALib.analyze import sobol

    rows = []
    problem = _problem(inputs)
    for name in outcomes.columns:
        y = np.asarray(outcomes[name], dtype=float)
        ok = bool(np.all(np.isfinite(y))) and float(np.var(y)) > 0.0
        res = sobol.analyze(problem, y, calc_second_order=False, num_resamples=resamples, conf_level=confidence,
                            seed=seed) if ok else None
        for j, inp in enumerate(inputs):
            rows.append({"outcome": name, "input": inp.key,
                         "S1": float(res["S1"][j]) if ok else np.nan,
                         "S1_conf": float(res["S1_conf"][j]) if ok else np.nan,
                         "ST": float(res["ST"][j]) if ok else np.nan,
                         "ST_conf": float(res["ST_conf"][j]) if ok else np.nan,
                         "note": "" if ok else ("missing values (some flights did not land)"
                                                if not np.all(np.isfinite(y)) else "the outcome does not vary")})
    return pd.DataFrame(rows)


def screening_points(inputs: Sequence[UncertainInput]) -> list[tuple[str, float]]:
    """(key, value) of each one-at-a-time run."""
    points = []
    for i in inputs:
        levels = COMPASS_DEG if i.periodic else tuple(float(v) for v in i.ppf(np.array(SCREEN_PROBABILITIES)))
        points += [(i.key, float(v)) for v in levels]
    return points


def screening_table(inputs: Sequence[UncertainInput], points: Sequence[tuple[str, float]], base: pd.Series,
                    outcomes: pd.DataFrame) -> pd.DataFrame:
    """Per outcome and input: the levels flown, the lowest and highest outcome
    minus the case as written (``low_delta``, ``high_delta``) and the swing."""
    rows = []
    keys = [k for k, _ in points]
    for name in outcomes.columns:
        for i in inputs:
            idx = [n for n, k in enumerate(keys) if k == i.key]
            y = np.asarray(outcomes[name].iloc[idx], dtype=float) - float(base[name])
            values = [points[n][1] for n in idx]
            finite = np.isfinite(y)
            lo = float(y[finite].min()) if finite.any() else np.nan
            hi = float(y[finite].max()) if finite.any() else np.nan
            rows.append({"outcome": name, "input": i.key, "levels": values, "low_delta": lo, "high_delta": hi,
                         "swing": hi - lo, "at_low_level": float(y[0]), "at_high_level": float(y[-1])})
    return pd.DataFrame(rows)


def evaluate_function(function: Callable[[pd.DataFrame], pd.DataFrame], samples: pd.DataFrame) -> pd.DataFrame:
    """A stand-in model on the samples (columns: outcomes)."""
    out = function(samples)
    return out if isinstance(out, pd.DataFrame) else pd.DataFrame(out)
