"""Finding a design's motor in a folder of thrust curves with an ``index.csv``.

The folder is OpenRocket's bundled motor database as RASP files (the layout
of its README: ``<manufacturer>/<file>.eng`` and ``index.csv`` with
``manufacturer, designation, common_name, digest, file, total_mass_kg,
propellant_mass_kg, burn_time_s, cg_x_m ...``). An OpenRocket design names its
motor by manufacturer, designation and a ``digest`` of the curve; the digest
finds the exact curve, the designation any curve of that name.

Where the folders are: ``$SDPS_MOTOR_DIR`` (a team's own curves with an index in
the same layout), then the database shipped with the package (``sdps/data/motors``:
OpenRocket's bundled curves, 1,452 motors, with their own licence note).
"""

from __future__ import annotations

import csv
import os
import re
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

from sdps.errors import InputError


@dataclass(frozen=True)
class MotorEntry:
    manufacturer: str
    designation: str
    common_name: str
    digest: str
    path: Path
    diameter_m: float
    length_m: float
    total_mass_kg: float
    propellant_mass_kg: float
    burn_time_s: float
    total_impulse_ns: float
    #: CG of the motor from its fore end, m.
    cg_x_m: float


def motor_dirs() -> list[Path]:
    """The folders searched, in order."""
    out = []
    if os.environ.get("SDPS_MOTOR_DIR"):
        out.append(Path(os.environ["SDPS_MOTOR_DIR"]))
    out.append(Path(__file__).resolve().parent.parent / "data" / "motors")
    return [d for d in out if (d / "index.csv").is_file()]


@lru_cache(maxsize=4)
def _index(folder: Path) -> tuple[MotorEntry, ...]:
    rows = []
    with open(folder / "index.csv", newline="", encoding="utf-8") as f:
        for r in csv.DictReader(f):
            def num(key: str, default: float = 0.0) -> float:
                try:
                    return float(r.get(key) or default)
                except ValueError:
                    return default

            rows.append(MotorEntry(
                manufacturer=r["manufacturer"], designation=r["designation"], common_name=r.get("common_name", ""),
                digest=r.get("digest", ""), path=folder / r["file"], diameter_m=num("diameter_mm") / 1000,
                length_m=num("length_mm") / 1000, total_mass_kg=num("total_mass_kg"),
                propellant_mass_kg=num("propellant_mass_kg"), burn_time_s=num("burn_time_s"),
                total_impulse_ns=num("total_impulse_ns"),
                cg_x_m=num("cg_x_m", num("length_mm") / 2000)))
    return tuple(rows)


def _norm(s: str) -> str:
    return re.sub(r"[^0-9a-z]", "", s.lower())


def find_motor(manufacturer: str, designation: str, digest: str | None = None) -> MotorEntry:
    """The database entry of a motor: by digest when it matches, else by manufacturer and designation."""
    dirs = motor_dirs()
    if not dirs:
        raise InputError("motor database: no folder with an index.csv found (set SDPS_MOTOR_DIR, or give the "
                         "motor with --motor FILE)")
    entries = [e for d in dirs for e in _index(d)]
    want_d, want_m = _norm(designation), _norm(manufacturer)
    if digest:
        # One curve may be listed under several names (AeroTech G40 and G40W): the design's name first.
        same = [e for e in entries if e.digest == digest]
        if same:
            return next((e for e in same if _norm(e.designation) == want_d), same[0])
    named = [e for e in entries if _norm(e.designation) == want_d or _norm(e.common_name) == want_d]
    made = [e for e in named if want_m and (want_m in _norm(e.manufacturer) or _norm(e.manufacturer) in want_m)]
    if made or named:
        return (made or named)[0]
    raise InputError(f"motor {manufacturer} {designation}: not in the motor database ({dirs[0]}); "
                     "give its thrust curve with --motor FILE")


def curve_info(path: str | Path) -> dict:
    """The first motor of a thrust-curve file as the core reads it (``sdps._core.curve_file``: RASP .eng,
    RockSim .rse, CSV ``time_s,thrust_n[,mass_kg]``): name, manufacturer, diameter and length (m), loaded
    and propellant masses (kg), the time of its last point (``end_time_s``, the burnout that OpenRocket's
    ejection delay counts from), burn time, total impulse, peak thrust and the points."""
    from sdps import _core

    try:
        motors = _core.curve_file(str(path))
    except _core.SdpsError as exc:
        raise InputError(f"motor file {path}: {exc}") from exc
    if not motors:
        raise InputError(f"motor file {path}: no motor in the file")
    return motors[0]
