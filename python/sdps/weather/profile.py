"""A weather profile at one place and time: wind, temperature and pressure by
geometric altitude above mean sea level, and its CSV form.

The CSV (what ``sdps weather -o`` writes, and what the core flies as
``environment.wind.sounding`` or through ``[environment.weather]``) has the columns
``altitude_m`` (geometric, MSL), ``wind_east_m_s``, ``wind_north_m_s``,
``temperature_k``, ``pressure_pa`` and ``density_kg_m3`` (dry air,
rho = p / (R T), with the US 1976 gas constant; the core recomputes it the same
way), after ``#`` comment lines naming the source.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd

from sdps.errors import FileFormatError

__all__ = [
    "Profile",
    "G0_M_S2",
    "R_AIR_J_KG_K",
    "geometric_from_geopotential_height_m",
    "geopotential_height_from_geometric_m",
    "COLUMNS",
]

#: Standard gravity defining geopotential height, m/s^2 (US 1976).
G0_M_S2 = 9.80665
#: Effective Earth radius of the geopotential conversion, m (US 1976 Eq. 18).
R0_GEOPOTENTIAL_M = 6_356_766.0
#: Specific gas constant of dry air, R*/M0 of US 1976, J/(kg K).
R_AIR_J_KG_K = 8.31432 / 28.9644e-3

COLUMNS = ["altitude_m", "wind_east_m_s", "wind_north_m_s", "temperature_k", "pressure_pa", "density_kg_m3"]


def geometric_from_geopotential_height_m(h_m):
    """Geometric altitude from geopotential height H = Phi / g0 (US 1976 Eq. 19):
    z = r0 H / (r0 - H)."""
    h = np.asarray(h_m, dtype=float)
    return R0_GEOPOTENTIAL_M * h / (R0_GEOPOTENTIAL_M - h)


def geopotential_height_from_geometric_m(z_m):
    """Geopotential height from geometric altitude (US 1976 Eq. 18): H = r0 z / (r0 + z)."""
    z = np.asarray(z_m, dtype=float)
    return R0_GEOPOTENTIAL_M * z / (R0_GEOPOTENTIAL_M + z)


@dataclass
class Profile:
    """Wind, temperature and pressure against geometric altitude MSL (increasing).

    ``wind_east_m_s`` and ``wind_north_m_s`` are where the air moves TO (u, v of
    meteorology); :attr:`speed_m_s` and :attr:`from_deg` give the meteorological
    speed and direction the wind comes FROM.
    """

    altitude_m: np.ndarray
    wind_east_m_s: np.ndarray
    wind_north_m_s: np.ndarray
    temperature_k: np.ndarray
    pressure_pa: np.ndarray
    source: str = ""
    latitude_deg: float | None = None
    longitude_deg: float | None = None
    time: np.datetime64 | None = None
    member: int | None = None
    notes: list[str] = field(default_factory=list)

    def __post_init__(self) -> None:
        cols = [np.asarray(getattr(self, c), dtype=float).reshape(-1) for c in COLUMNS[:5]]
        n = cols[0].size
        if any(c.size != n for c in cols):
            raise FileFormatError(f"{self.source}: the profile's columns differ in length")
        order = np.argsort(cols[0], kind="stable")
        cols = [c[order] for c in cols]
        keep = np.all(np.isfinite(np.vstack(cols)), axis=0)
        cols = [c[keep] for c in cols]
        if cols[0].size == 0:
            raise FileFormatError(f"{self.source}: no level with finite wind, temperature and pressure",
                                  path=self.source or None)
        if np.any(np.diff(cols[0]) <= 0):
            raise FileFormatError(f"{self.source}: two levels at the same altitude", path=self.source or None)
        (self.altitude_m, self.wind_east_m_s, self.wind_north_m_s, self.temperature_k, self.pressure_pa) = cols

    @property
    def density_kg_m3(self) -> np.ndarray:
        """Dry-air density p / (R T), kg/m^3."""
        return self.pressure_pa / (R_AIR_J_KG_K * self.temperature_k)

    @property
    def speed_m_s(self) -> np.ndarray:
        return np.hypot(self.wind_east_m_s, self.wind_north_m_s)

    @property
    def from_deg(self) -> np.ndarray:
        """Meteorological direction the wind comes from, deg clockwise from north, 0 to 360."""
        return np.degrees(np.arctan2(-self.wind_east_m_s, -self.wind_north_m_s)) % 360.0

    def at(self, altitude_m) -> dict:
        """The profile interpolated (wind and temperature linearly, pressure
        log-linearly, as the core does) at altitudes inside it."""
        z = np.asarray(altitude_m, dtype=float)
        return {
            "wind_east_m_s": np.interp(z, self.altitude_m, self.wind_east_m_s),
            "wind_north_m_s": np.interp(z, self.altitude_m, self.wind_north_m_s),
            "temperature_k": np.interp(z, self.altitude_m, self.temperature_k),
            "pressure_pa": np.exp(np.interp(z, self.altitude_m, np.log(self.pressure_pa))),
        }

    def to_frame(self) -> pd.DataFrame:
        return pd.DataFrame({
            "altitude_m": self.altitude_m,
            "wind_east_m_s": self.wind_east_m_s,
            "wind_north_m_s": self.wind_north_m_s,
            "temperature_k": self.temperature_k,
            "pressure_pa": self.pressure_pa,
            "density_kg_m3": self.density_kg_m3,
        })

    def describe(self) -> str:
        """One line: source, site, time, member."""
        parts = [self.source or "profile"]
        if self.latitude_deg is not None:
            parts.append(f"at {self.latitude_deg:.6f}, {self.longitude_deg:.6f}")
        if self.time is not None:
            parts.append(f"{np.datetime_as_string(self.time, unit='m')}Z")
        if self.member is not None:
            parts.append(f"member {self.member}")
        return " ".join(parts)

    def to_csv(self, path) -> Path:
        """Writes the profile CSV (full double precision); returns the path."""
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        lines = [f"# sdps weather profile: {self.describe()}",
                 "# altitude_m geometric MSL; wind components toward east and north; dry-air density"]
        lines += [f"# note: {n}" for n in self.notes]
        lines.append(",".join(COLUMNS))
        frame = self.to_frame()
        for row in frame.itertuples(index=False):
            lines.append(",".join(repr(float(v)) for v in row))
        path.write_text("\n".join(lines) + "\n")
        return path

    @classmethod
    def from_csv(cls, path) -> "Profile":
        """Reads a profile CSV (the columns of :data:`COLUMNS`; density is recomputed)."""
        path = Path(path)
        try:
            frame = pd.read_csv(path, comment="#", skipinitialspace=True)
        except (OSError, ValueError) as exc:
            raise FileFormatError(f"{path}: cannot be read as a profile CSV ({exc})", path=str(path)) from exc
        missing = [c for c in COLUMNS[:5] if c not in frame.columns]
        if missing:
            raise FileFormatError(f"{path}: missing columns {', '.join(missing)}; expected {','.join(COLUMNS)}",
                                  path=str(path))
        return cls(*(frame[c].to_numpy(float) for c in COLUMNS[:5]), source=str(path))

    def above(self, ground_m: float, margin_m: float = 0.0) -> "Profile":
        """The levels from `margin_m` below `ground_m` up (and the one level just below it)."""
        keep = self.altitude_m >= ground_m - margin_m
        first = int(np.argmax(keep)) if keep.any() else len(keep) - 1
        keep[max(first - 1, 0):] = True
        return Profile(self.altitude_m[keep], self.wind_east_m_s[keep], self.wind_north_m_s[keep],
                       self.temperature_k[keep], self.pressure_pa[keep], source=self.source,
                       latitude_deg=self.latitude_deg, longitude_deg=self.longitude_deg, time=self.time,
                       member=self.member, notes=list(self.notes))


def wind_components_from(speed_m_s, from_deg):
    """(east, north) components of winds of given speed and meteorological from-direction."""
    s = np.asarray(speed_m_s, dtype=float)
    d = np.radians(np.asarray(from_deg, dtype=float))
    return -s * np.sin(d), -s * np.cos(d)


def _finite(x) -> bool:
    return x is not None and math.isfinite(x)
