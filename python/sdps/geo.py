"""The pad's local frame: geodetic <-> north/east of the launch pad.

The same frame as the history's ``north_m``/``east_m`` columns
(crates/sdps-core/src/flight/history.rs ``PadFrame``): the pad's NED axes at its
WGS 84 ECEF position, ``ned = R_ned_from_ecef (r_ecef - r_pad)``. The rotation is
the standard ECEF -> NED matrix (e.g. Farrell & Barth, *The Global Positioning
System and Inertial Navigation*, 1999, eq. 2.30). Maps are drawn in this frame.
"""

from __future__ import annotations

import math

import numpy as np

from sdps import env

__all__ = ["PadFrame"]

#: Mean Earth radius for the tangent-plane drop (IUGG mean radius R1), m.
_R_MEAN_M = 6_371_008.8


class PadFrame:
    """North/east/down relative to a pad at (lat, lon, alt) on WGS 84."""

    def __init__(self, latitude_deg: float, longitude_deg: float, altitude_m: float = 0.0):
        self.latitude_deg = float(latitude_deg)
        self.longitude_deg = float(longitude_deg)
        self.altitude_m = float(altitude_m)
        self.ecef_m = np.asarray(env.geodetic_to_ecef(self.latitude_deg, self.longitude_deg, self.altitude_m))
        lat, lon = math.radians(self.latitude_deg), math.radians(self.longitude_deg)
        sl, cl, so, co = math.sin(lat), math.cos(lat), math.sin(lon), math.cos(lon)
        self.ned_from_ecef = np.array([
            [-sl * co, -sl * so, cl],
            [-so, co, 0.0],
            [-cl * co, -cl * so, -sl],
        ])

    def to_ned(self, latitude_deg, longitude_deg, altitude_m=None) -> np.ndarray:
        """(..., 3) north, east, down in m of geodetic points (altitude default: the pad's)."""
        lat = np.asarray(latitude_deg, dtype=float)
        lon = np.asarray(longitude_deg, dtype=float)
        alt = np.full_like(lat, self.altitude_m) if altitude_m is None else np.asarray(altitude_m, dtype=float)
        lat, lon, alt = np.broadcast_arrays(lat, lon, alt)
        if lat.size == 0:
            return np.zeros(lat.shape + (3,))
        r = np.asarray(env.geodetic_to_ecef(lat.reshape(-1), lon.reshape(-1), alt.reshape(-1))).reshape(-1, 3)
        return ((r - self.ecef_m) @ self.ned_from_ecef.T).reshape(lat.shape + (3,))

    def north_east(self, latitude_deg, longitude_deg) -> tuple[np.ndarray, np.ndarray]:
        """North and east (m) of points at the pad's altitude."""
        ned = self.to_ned(latitude_deg, longitude_deg)
        return ned[..., 0], ned[..., 1]

    def to_geodetic(self, north_m, east_m, altitude_m=None):
        """(lat_deg, lon_deg, alt_m) of points north/east of the pad.

        Without ``altitude_m`` the point is taken on the surface through the pad
        (its down offset is the tangent-plane drop (n^2 + e^2) / (2 R)); with it,
        the horizontal position is kept and the altitude set.
        """
        n = np.asarray(north_m, dtype=float)
        e = np.asarray(east_m, dtype=float)
        n, e = np.broadcast_arrays(n, e)
        down = (n ** 2 + e ** 2) / (2.0 * _R_MEAN_M)
        ned = np.stack([n.reshape(-1), e.reshape(-1), down.reshape(-1)], axis=-1)
        r = self.ecef_m + ned @ self.ned_from_ecef
        lat, lon, alt = env.ecef_to_geodetic(r[:, 0], r[:, 1], r[:, 2])
        lat, lon, alt = (np.asarray(a, dtype=float).reshape(n.shape) for a in (lat, lon, alt))
        if altitude_m is not None:
            alt = np.broadcast_to(np.asarray(altitude_m, dtype=float), n.shape).copy()
        return lat, lon, alt
