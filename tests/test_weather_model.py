"""The statistical wind model (``ensemble = "statistical"``, sdps.weather.wind_model): profiles drawn
from the joint normal model of observed winds keep their mean, their covariance across heights and
components, and every linear relation the observations obey; a case flies them per sample."""

from __future__ import annotations

import numpy as np
import pytest

from sdps.weather.profile import Profile
from sdps.weather.wind_model import draw_profiles, wind_model

Z = np.linspace(100.0, 12000.0, 25)


def observed(n: int, seed: int = 3) -> list[Profile]:
    """n profiles of a known model: east = 6 + 4 a f(z) + 2 b, north = 0.5 east - 1 (an exact relation),
    with a, b independent standard normals and f(z) = z / 12 km (a jet growing with height)."""
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(n):
        a, b = rng.standard_normal(2)
        east = 6.0 + 4.0 * a * Z / 12000.0 + 2.0 * b
        out.append(Profile(Z, east, 0.5 * east - 1.0, 288.0 - 0.0065 * Z, 101325.0 * np.exp(-Z / 8400.0)))
    return out


def test_drawn_profiles_keep_the_mean_and_covariance_of_the_observed_winds():
    obs = observed(60)
    model = wind_model(obs)
    drawn = draw_profiles(model, 4000, seed=7)
    w = np.array([np.hstack([p.wind_east_m_s, p.wind_north_m_s]) for p in drawn])
    target_mean = np.hstack([model.mean_east_m_s, model.mean_north_m_s])
    target_cov = model.covariance()
    sd = np.sqrt(np.diag(target_cov))
    n = len(drawn)
    # Standard errors of a sample of n normal draws: sd / sqrt(n) for a mean and
    # sqrt((s_ii s_jj + s_ij^2) / n) for a covariance entry; 4.5 of them bound all 50 means and
    # 2,500 entries (a family-wise false alarm rate below 1e-2).
    assert np.all(np.abs(w.mean(axis=0) - target_mean) < 4.5 * sd / np.sqrt(n))
    cov = np.cov(w, rowvar=False)
    se = np.sqrt((np.outer(sd**2, sd**2) + target_cov**2) / n)
    assert np.all(np.abs(cov - target_cov) < 4.5 * se + 1e-12)
    # The model's mean and covariance are the observations' own.
    ow = np.array([np.hstack([p.wind_east_m_s, p.wind_north_m_s]) for p in obs])
    assert target_mean == pytest.approx(ow.mean(axis=0), abs=1e-12)
    assert target_cov == pytest.approx(np.cov(ow, rowvar=False), abs=1e-10)
    # Every drawn profile obeys the observations' exact relation north = 0.5 east - 1, and the
    # vertical correlation: the wind at 12 km and at 6 km vary together as observed.
    for p in drawn[:50]:
        assert p.wind_north_m_s == pytest.approx(0.5 * p.wind_east_m_s - 1.0, abs=1e-9)
    i6, i12 = np.argmin(abs(Z - 6000.0)), len(Z) - 1
    r_obs = np.corrcoef(ow[:, i6], ow[:, i12])[0, 1]
    r_drawn = np.corrcoef(w[:, i6], w[:, i12])[0, 1]
    assert r_drawn == pytest.approx(r_obs, abs=0.03)
    # Seeded: the same seed, the same profiles.
    again = draw_profiles(model, 3, seed=7)
    assert again[2].wind_east_m_s == pytest.approx(drawn[2].wind_east_m_s, abs=1e-12)


def test_a_case_flies_the_statistical_ensemble(tmp_path, monkeypatch):
    xr = pytest.importorskip("xarray", reason="the weather extra (xarray) is not installed")
    del xr
    import sdps
    from test_weather_months import case, multi_year_file

    monkeypatch.setenv("SDPS_WEATHER_CACHE", str(tmp_path / "cache"))
    f = multi_year_file(tmp_path / "era5.nc")
    c = case(f, samples=8)
    c["environment"]["weather"].update(ensemble="statistical", month=1, hour_utc=12)
    prepared = sdps.weather.prepare_case(c)
    import json

    tree = json.loads(prepared.to_json())
    assert len(tree["environment"]["weather"]["profiles"]) == sdps.weather.STATISTICAL_MEMBERS
    result = sdps.monte_carlo(c, samples=8, threads=1)
    table = result.table
    assert (table["status"] == "ok").all()
    # January's six noon profiles blow east at 8, 9 and 10 m/s, uniform in height: every drawn
    # profile lies between the observed extremes' span (a linear combination of the anomalies
    # with weights z / sqrt(n - 1)), so the samples drift east, and differently.
    assert table["environment.weather.member"].nunique() > 1
    assert (table["impact_east_m"] > 0).all()
