"""OpenRocket's motor-tube clusters (an inner tube's ``<clusterconfiguration>``) as sdps rings.

OpenRocket lays a clustered inner tube out on one of its named patterns, with the closest tubes one
unit apart; the unit is ``clusterscale`` tube diameters (2 r x scale) and the pattern turns by
``clusterrotation`` (OpenRocket's ClusterConfiguration and InnerTube). The patterns are rows of
tubes side by side (``double``, ``3-row``, ``4-row``), rings of n tubes on a circle of radius
1 / (2 sin(pi/n)) (``3-ring`` .. ``6-ring``) and a tube on the axis inside a ring of radius 1
(``3-star`` .. ``6-star``). sdps places a motor's copies evenly on a ring about the axis
(``count``, ``radial_offset_m``, ``angle_deg``), so a pattern becomes one or more rings: a row of
two is a ring of two, a row of three a tube on the axis and a ring of two, a row of four two rings
of two.
"""

from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True)
class Ring:
    """Copies evenly spaced on a circle: ``count`` of them at ``radius`` units, the first at ``angle_deg``
    (from OpenRocket's cluster x axis toward its y axis, before the pattern's rotation)."""

    count: int
    radius: float
    angle_deg: float


def _ring(n: int, first_deg: float) -> Ring:
    return Ring(n, 1.0 / (2.0 * math.sin(math.pi / n)), first_deg)


# Each pattern as rings (the first angles follow OpenRocket's point lists: the first point of a
# ring of 3, 5 or 6 on the +y side, a ring of 4 on the diagonals).
PATTERNS: dict[str, list[Ring]] = {
    "single": [Ring(1, 0.0, 0.0)],
    "double": [Ring(2, 0.5, 180.0)],
    "3-row": [Ring(1, 0.0, 0.0), Ring(2, 1.0, 180.0)],
    "4-row": [Ring(2, 1.5, 180.0), Ring(2, 0.5, 180.0)],
    "3-ring": [_ring(3, 90.0)],
    "4-ring": [_ring(4, 45.0)],
    "5-ring": [_ring(5, 90.0)],
    "6-ring": [_ring(6, 90.0)],
    "3-star": [Ring(1, 0.0, 0.0), Ring(3, 1.0, 90.0)],
    "4-star": [Ring(1, 0.0, 0.0), Ring(4, 1.0, 45.0)],
    "5-star": [Ring(1, 0.0, 0.0), Ring(5, 1.0, 90.0)],
    "6-star": [Ring(1, 0.0, 0.0), Ring(6, 1.0, 90.0)],
}


def cluster_rings(pattern: str, outer_radius_m: float, scale: float, rotation_deg: float,
                  where: str) -> list[tuple[int, float, float]]:
    """The rings of a clustered tube: (count, radius m, angle of the first deg) in body axes
    (OpenRocket's cluster x, y are the body's y, z). A one-line error names an unknown pattern."""
    rings = PATTERNS.get(pattern)
    if rings is None:
        from sdps.errors import FileFormatError

        raise FileFormatError(f"{where}: <clusterconfiguration> {pattern!r}: expected one of {', '.join(PATTERNS)}")
    unit = 2.0 * outer_radius_m * scale
    # OpenRocket turns the points by -rotation: x' = x cos a + y sin a, y' = -x sin a + y cos a.
    return [(r.count, r.radius * unit, (r.angle_deg - rotation_deg) % 360.0) for r in rings]


def cluster_points(pattern: str, outer_radius_m: float, scale: float, rotation_deg: float,
                   where: str) -> list[tuple[float, float]]:
    """Every tube's centre (body y, z), m."""
    out = []
    for count, radius, first in cluster_rings(pattern, outer_radius_m, scale, rotation_deg, where):
        for k in range(count):
            a = math.radians(first + 360.0 * k / count)
            out.append((radius * math.cos(a), radius * math.sin(a)))
    return out
