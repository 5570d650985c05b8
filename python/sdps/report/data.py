"""What a report is made of: a results folder read back (a flight, a Monte Carlo or a sweep),
the case that made it, the case's wind and the range-safety zones.

The commands store the case beside their results (:func:`save_case`): ``case.toml``, the case
file as the user wrote it (shown on the page), and ``case.json``, the loaded case with the folder
its relative paths are resolved from (flown again for a Monte Carlo's nominal flight).
"""

from __future__ import annotations

import json
import math
import os
import shutil
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import pandas as pd

from sdps.errors import FileFormatError, InputError

CASE_TOML = "case.toml"
CASE_JSON = "case.json"


def save_case(case_arg, loaded, outdir: Path) -> list[Path]:
    """Writes ``case.toml`` (the case file itself when it is TOML, else the loaded case as TOML)
    and ``case.json`` (the loaded case and its base folder) into ``outdir``; returns the paths."""
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    paths = []
    toml_path = outdir / CASE_TOML
    source = Path(case_arg) if isinstance(case_arg, (str, os.PathLike)) else None
    if source is not None and source.suffix.lower() == ".toml" and source.is_file():
        if source.resolve() != toml_path.resolve():
            shutil.copyfile(source, toml_path)
    else:
        toml_path.write_text(case_as_toml(json.loads(loaded.to_json())))
    paths.append(toml_path)
    json_path = outdir / CASE_JSON
    json_path.write_text(json.dumps({"base_dir": str(loaded.base_dir), "case": json.loads(loaded.to_json())},
                                    indent=1) + "\n")
    paths.append(json_path)
    return paths


def case_as_toml(tree: dict) -> str:
    """A case tree as TOML text (nulls, which TOML cannot hold, are left out: they are the defaults)."""
    import tomlkit

    def clean(v):
        if isinstance(v, dict):
            return {k: clean(x) for k, x in v.items() if x is not None}
        if isinstance(v, list):
            return [clean(x) for x in v if x is not None]
        return v

    return tomlkit.dumps(clean(tree))


def load_saved_case(folder: Path, case: str | os.PathLike | None = None):
    """The case of a results folder: ``case`` when given, else the folder's ``case.json``; None
    when neither exists (an older folder). Returns ``(loaded case, TOML text)``."""
    from sdps import _core
    from sdps.flight import load_case

    if case is not None:
        loaded = load_case(case)
        path = Path(case)
        text = path.read_text() if path.suffix.lower() == ".toml" else case_as_toml(json.loads(loaded.to_json()))
        return loaded, text
    folder = Path(folder)
    saved = folder / CASE_JSON
    if not saved.is_file():
        return None, None
    try:
        stored = json.loads(saved.read_text())
        loaded = _core.load_case_json(json.dumps(stored["case"]), stored.get("base_dir", str(folder)))
    except (ValueError, KeyError, TypeError) as exc:
        raise FileFormatError(f"{saved}: expected the case as sdps writes it ({exc})") from exc
    toml = folder / CASE_TOML
    return loaded, (toml.read_text() if toml.is_file() else case_as_toml(stored["case"]))


def case_wind(tree: dict | None) -> dict | None:
    """The wind a case names, as ``{speed_m_s, from_deg, label}``: a constant or power-law wind
    (its speed at its reference height), or a profile's lowest row; None for calm, a sounding
    file or a weather file (whose surface wind is not in the case itself)."""
    if not tree:
        return None
    env = tree.get("environment") or {}
    wind = env.get("wind") or {}
    if wind.get("profile"):
        alt, speed, from_deg = min(wind["profile"], key=lambda r: r[0])
        return {"speed_m_s": float(speed), "from_deg": float(from_deg), "label": f"(case profile at {alt:g} m MSL)"}
    if wind.get("speed_m_s") and wind.get("from_deg") is not None:
        ref = wind.get("reference_height_m")
        where = f"at {ref:g} m AGL, power law" if ref is not None else "constant"
        return {"speed_m_s": float(wind["speed_m_s"]), "from_deg": float(wind["from_deg"]),
                "label": f"(case, {where})"}
    return None


def history_wind(flight, height_agl_m: float = 10.0) -> dict | None:
    """The wind the flight met at ``height_agl_m`` on its ascent (the meteorological 10 m wind),
    for a flight whose case is not at hand."""
    import numpy as np

    h = flight.history
    if "wind_north_m_s" not in h or not len(h):
        return None
    up = h[h["altitude_agl_m"] >= height_agl_m]
    if not len(up):
        return None
    row = up.iloc[0]
    wn, we = float(row["wind_north_m_s"]), float(row["wind_east_m_s"])
    speed = math.hypot(wn, we)
    if not np.isfinite(speed) or speed <= 0:
        return None
    return {"speed_m_s": speed, "from_deg": math.degrees(math.atan2(-we, -wn)) % 360.0,
            "label": f"(flown, at {height_agl_m:g} m AGL)"}


def case_zones(tree: dict | None, frame) -> list[dict]:
    """The range polygon a case gives in ``[optimize.range]`` (``north_east_m`` from the pad, or
    ``latitude_longitude_deg``), as a zone outline; none without one. Checked as the optimiser
    checks it (:func:`sdps.optimize.config._range`)."""
    section = ((tree or {}).get("optimize") or {}).get("range")
    if section is None:
        return []
    from sdps.optimize.config import _range

    points, _ = _range(section, frame)
    north = [n for n, _e in points] + [points[0][0]]
    east = [e for _n, e in points] + [points[0][1]]
    return [{"name": "range ([optimize.range])", "north_m": north, "east_m": east}]


def read_zones(path: str | os.PathLike | None, frame) -> list[dict]:
    """Range-safety zones from a GeoJSON file (Polygon or MultiPolygon features; each feature's
    ``name`` property names it), as outlines in metres east/north of the pad."""
    if path is None:
        return []
    p = Path(path)
    try:
        doc = json.loads(p.read_text())
    except (OSError, ValueError) as exc:
        raise InputError(f"--range-safety = {str(p)!r}: expected a readable GeoJSON file ({exc})") from exc
    features = doc.get("features", [doc]) if isinstance(doc, dict) else []
    zones = []
    for k, feat in enumerate(features):
        geom = feat.get("geometry", feat) if isinstance(feat, dict) else {}
        kind = geom.get("type")
        rings = ([geom["coordinates"][0]] if kind == "Polygon" else
                 [poly[0] for poly in geom.get("coordinates", [])] if kind == "MultiPolygon" else [])
        name = str((feat.get("properties") or {}).get("name", f"zone {k + 1}")) if isinstance(feat, dict) else ""
        for ring in rings:
            lon = [float(c[0]) for c in ring]
            lat = [float(c[1]) for c in ring]
            n, e = frame.north_east(lat, lon)
            zones.append({"name": name, "north_m": list(map(float, n)), "east_m": list(map(float, e))})
    if not zones:
        raise InputError(f"--range-safety = {str(p)!r}: expected GeoJSON with Polygon or MultiPolygon features")
    return zones


@dataclass
class Result:
    """A results folder read back: ``kind`` is "flight", "montecarlo" or "sweep"."""

    kind: str
    folder: Path
    name: str
    flight: Any = None           # a Flight ("flight"; the nominal flight of the others when the case is known)
    table: pd.DataFrame | None = None
    summary: dict = field(default_factory=dict)
    case: Any = None
    case_toml: str | None = None


def folder_kind(folder: Path) -> str:
    """What a results folder holds: "flight" (``sdps run``), "montecarlo" or "sweep"
    (``sdps montecarlo``/``sweep``: flights.parquet and manifest.json), or an InputError."""
    folder = Path(folder)
    if not folder.is_dir():
        raise InputError(f"results folder {str(folder)!r} does not exist")
    if (folder / "flights.parquet").is_file() or (folder / "flights.csv").is_file():
        kind = ""
        manifest = folder / "manifest.json"
        if manifest.is_file():
            try:
                kind = json.loads(manifest.read_text()).get("kind", "")
            except ValueError:
                kind = ""
        if not kind:
            summary = _read_json(folder / "summary.json") if (folder / "summary.json").is_file() else {}
            kind = "sweep" if "sets" in summary else "montecarlo"
        return "sweep" if kind == "sweep" else "montecarlo"
    if (folder / "summary.json").is_file() and ((folder / "trajectory.parquet").is_file()
                                                 or (folder / "trajectory.csv").is_file()):
        return "flight"
    months = sorted(d.name for d in folder.glob("month-*") if (d / "flights.parquet").is_file())
    if months:
        raise InputError(f"{str(folder)!r} is a monthly study (sdps montecarlo --months): expected one month's "
                         f"folder, e.g. {str(folder / months[0])!r}")
    raise InputError(f"{str(folder)!r} is not an sdps results folder: expected trajectory.parquet and summary.json "
                     f"(sdps run) or flights.parquet and summary.json (sdps montecarlo, sdps sweep)")


def _read_json(path: Path) -> dict:
    try:
        return json.loads(path.read_text())
    except (OSError, ValueError) as exc:
        raise FileFormatError(f"{path}: cannot be read as JSON ({exc})") from exc


def load_result(folder, case=None, nominal: bool = True) -> Result:
    """Reads any results folder; for a Monte Carlo or a sweep with a known case, ``nominal``
    flies the case once as written (its nominal flight: the trajectory under the dispersion)."""
    from sdps.flight import Flight, simulate

    folder = Path(folder)
    kind = folder_kind(folder)
    loaded, toml = load_saved_case(folder, case)
    if kind == "flight":
        flight = Flight.load(folder)
        return Result("flight", folder, flight.case_name, flight=flight, summary=flight.summary, case=loaded,
                      case_toml=toml)
    table = (pd.read_parquet(folder / "flights.parquet") if (folder / "flights.parquet").is_file()
             else pd.read_csv(folder / "flights.csv"))
    summary = _read_json(folder / "summary.json") if (folder / "summary.json").is_file() else {}
    flight = simulate(loaded) if (nominal and loaded is not None) else None
    name = summary.get("case") or (loaded.name if loaded is not None else folder.name)
    return Result(kind, folder, name, flight=flight, table=table, summary=summary, case=loaded, case_toml=toml)
