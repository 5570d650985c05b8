"""The uncertain inputs of a sensitivity study: the case's ``[[montecarlo.vary]]``
tables as inverse cumulative distribution functions on (0, 1).

The distributions and their defaults are the Monte Carlo runner's
(crates/sdps-core/src/case/montecarlo.rs, docs/montecarlo.md): a normal's mean
defaults to the case's value and ``relative_sd`` is a fraction of |mean|; a
truncated normal is restricted to [low, high]; ``uniform_direction`` is uniform
on [0, 360) deg. A point of the unit hypercube (a Sobol/Saltelli sample) maps to
input values through each input's inverse CDF, so the inputs have exactly the
distributions a Monte Carlo run draws from.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Mapping

import numpy as np

from sdps.errors import InputError
from sdps.optimize import keypaths

__all__ = ["UncertainInput", "from_montecarlo"]


@dataclass(frozen=True)
class UncertainInput:
    """An input with its distribution: ``dist`` and its resolved parameters."""

    key: str
    dist: str
    mean: float | None = None
    sd: float | None = None
    low: float | None = None
    high: float | None = None
    nominal: float | None = None  # the case's value

    def ppf(self, u) -> np.ndarray:
        """The input values at probabilities ``u`` (the inverse CDF)."""
        u = np.asarray(u, dtype=float)
        if self.dist == "uniform":
            return self.low + u * (self.high - self.low)
        if self.dist == "uniform_direction":
            return 360.0 * u
        if self.sd == 0.0:
            return np.full_like(u, self.mean)
        from scipy import stats

        if self.dist == "normal":
            return stats.norm.ppf(u, loc=self.mean, scale=self.sd)
        a = (self.low - self.mean) / self.sd
        b = (self.high - self.mean) / self.sd
        return stats.truncnorm.ppf(u, a, b, loc=self.mean, scale=self.sd)

    @property
    def periodic(self) -> bool:
        return self.dist == "uniform_direction"

    def describe(self) -> str:
        if self.dist == "uniform":
            return f"uniform [{self.low:g}, {self.high:g})"
        if self.dist == "uniform_direction":
            return "uniform [0, 360) deg"
        text = f"normal {self.mean:g} +- {self.sd:g}"
        if self.dist == "truncated_normal":
            text += f" in [{self.low:g}, {self.high:g}]"
        return text


def _resolve(i: int, v: Mapping[str, Any], tree: Mapping) -> UncertainInput:
    key = v["key"]
    field = f"montecarlo.vary[{i}]"
    steps = keypaths.resolve(key, tree, f"{field}.key")
    nominal = keypaths.get_value(tree, steps)
    nominal = float(nominal) if isinstance(nominal, (int, float)) and not isinstance(nominal, bool) else None
    dist = v["dist"]
    if dist == "uniform":
        return UncertainInput(key, dist, low=float(v["low"]), high=float(v["high"]), nominal=nominal)
    if dist == "uniform_direction":
        return UncertainInput(key, dist, nominal=nominal)
    mean = v.get("mean")
    mean = float(mean) if mean is not None else nominal
    if mean is None:
        raise InputError(f"{field}.mean: missing: the case has no number at {key} to take as the mean",
                         key=f"{field}.mean")
    sd = float(v["sd"]) if v.get("sd") is not None else float(v["relative_sd"]) * abs(mean)
    low = float(v["low"]) if v.get("low") is not None else -math.inf
    high = float(v["high"]) if v.get("high") is not None else math.inf
    return UncertainInput(key, dist, mean=mean, sd=sd, low=low, high=high, nominal=nominal)


def from_montecarlo(tree: Mapping) -> list[UncertainInput]:
    """The inputs of a case tree's ``[montecarlo]`` section (already checked by the core)."""
    vary = (tree.get("montecarlo") or {}).get("vary") or []
    return [_resolve(i, v, tree) for i, v in enumerate(vary)]
