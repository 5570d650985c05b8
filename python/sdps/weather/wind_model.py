"""A statistical model of a site's wind profile, and profiles drawn from it.

From a set of observed profiles (every time of a month of a reanalysis, the members of a forecast
ensemble) the model is the joint normal distribution of the east and north wind at every level: the
sample mean profile and the sample covariance of the anomalies across all levels and both
components, so the vertical correlation of the wind (a jet that is strong at 8 km is strong at
10 km) and the correlation of its components are kept. A profile drawn from it is

    w = mean + A^T z / sqrt(n - 1),   z ~ N(0, I_n),

where A (n x 2L) holds the n observed anomalies: its covariance is exactly A^T A / (n - 1), the sample
covariance, without factorising a 2L x 2L matrix that n < 2L observations leave singular. This is
the monthly wind model of the paper's dispersion studies (a mean and a spread per height), carried
to the whole covariance. Temperature and pressure are the observed profiles' mean (log-mean for
pressure): the thermodynamic state varies far less than the wind from day to day, and its spread
moves apogee by a fraction of what the wind moves the landing point.

Every profile is taken on one grid of altitudes: the levels of the first profile that every profile
covers (a level outside one of them would be an extrapolation).
"""

from __future__ import annotations

import numpy as np

from sdps.errors import InputError
from sdps.weather.profile import Profile

__all__ = ["WindModel", "wind_model", "draw_profiles"]


class WindModel:
    """The mean profile and the anomalies of the observed winds on a common altitude grid."""

    def __init__(self, altitude_m, mean_east_m_s, mean_north_m_s, anomalies, temperature_k, pressure_pa, source):
        self.altitude_m = altitude_m
        self.mean_east_m_s = mean_east_m_s
        self.mean_north_m_s = mean_north_m_s
        #: n x 2L: the east anomalies at the L levels, then the north ones.
        self.anomalies = anomalies
        self.temperature_k = temperature_k
        self.pressure_pa = pressure_pa
        self.source = source

    @property
    def samples(self) -> int:
        return self.anomalies.shape[0]

    def covariance(self) -> np.ndarray:
        """The sample covariance of the winds (2L x 2L, east levels then north levels), (m/s)^2."""
        a = self.anomalies
        return a.T @ a / (a.shape[0] - 1)


def wind_model(profiles: list[Profile]) -> WindModel:
    """The statistical wind model of observed profiles (at least two)."""
    if len(profiles) < 2:
        raise InputError(f"a statistical wind model needs at least two profiles (got {len(profiles)})",
                         key="environment.weather.ensemble", value="statistical",
                         expected="a file with several times or members")
    lo = max(float(p.altitude_m[0]) for p in profiles)
    hi = min(float(p.altitude_m[-1]) for p in profiles)
    z = profiles[0].altitude_m
    z = z[(z >= lo) & (z <= hi)]
    if z.size < 2:
        raise InputError("the profiles share fewer than two levels: no common altitude grid for a wind model",
                         key="environment.weather.ensemble", value="statistical")
    at = [p.at(z) for p in profiles]
    east = np.array([a["wind_east_m_s"] for a in at])
    north = np.array([a["wind_north_m_s"] for a in at])
    winds = np.hstack([east, north])
    mean = winds.mean(axis=0)
    temperature = np.mean([a["temperature_k"] for a in at], axis=0)
    pressure = np.exp(np.mean([np.log(a["pressure_pa"]) for a in at], axis=0))
    n = z.size
    return WindModel(z, mean[:n], mean[n:], winds - mean, temperature, pressure,
                     f"statistical wind model of {len(profiles)} profiles ({profiles[0].source})")


def draw_profiles(model: WindModel, count: int, seed: int) -> list[Profile]:
    """`count` profiles drawn from the model with a seeded generator (the same seed, the same profiles)."""
    rng = np.random.default_rng(seed)
    n = model.samples
    z = rng.standard_normal((count, n))
    winds = np.hstack([model.mean_east_m_s, model.mean_north_m_s]) + z @ model.anomalies / np.sqrt(n - 1)
    levels = model.altitude_m.size
    return [Profile(model.altitude_m, w[:levels], w[levels:], model.temperature_k, model.pressure_pa,
                    source=model.source, member=i) for i, w in enumerate(winds)]
