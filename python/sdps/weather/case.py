"""``[environment.weather]`` in a case: the Python side of the section.

The core's schema owns the keys (``sdps schema``) but reads no netCDF or GRIB:
:func:`prepare_case` reads the file, interpolates it to the case's launch site
(``launch.latitude_deg``, ``launch.longitude_deg``) and ``time``, writes each
profile as a CSV in the profile cache and lists them in
``environment.weather.profiles``; the core then flies profile ``member`` (the
first by default). :func:`sdps.load_case` (so ``sdps run``, ``sdps montecarlo``,
``sdps sweep``) calls it for every case that names a weather file without profiles.

With ``ensemble = "members"`` or ``"times"`` there are several profiles. A
Monte Carlo run then draws one per sample: unless the case already varies
``environment.weather.member``, the prepared case gets
``[[montecarlo.vary]] key = "environment.weather.member", dist = "uniform",
low = 0, high = n`` (the core floors the draw), so the member is one of the
sample's inputs, a pure function of (seed, index) like any other, and is
recorded in the per-sample table. ``wind_scale`` and ``wind_rotation_deg``
perturb the flown profile and can be varied the same way.

Profiles are cached by the file's content digest, the site, the time and the
selection: the folder is ``$SDPS_WEATHER_CACHE`` or ``~/.cache/sdps/weather``.
"""

from __future__ import annotations

import hashlib
import json
import os
from pathlib import Path

from sdps import _core
from sdps.errors import InputError

__all__ = ["prepare_case", "prepare_loaded", "prepare_tree", "cache_dir", "needs_weather"]


def cache_dir() -> Path:
    """Where prepared profiles are written."""
    env = os.environ.get("SDPS_WEATHER_CACHE")
    if env:
        return Path(env)
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "sdps" / "weather"


def _file_digest(path: Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def needs_weather(tree: dict) -> bool:
    weather = (tree.get("environment") or {}).get("weather")
    return bool(weather) and not weather.get("profiles")


def _resolve(base_dir: str, file: str) -> Path:
    p = Path(file)
    return p if p.is_absolute() else Path(base_dir) / p


def prepare_tree(tree: dict, base_dir: str) -> dict:
    """The case tree with its weather profiles written and listed (unchanged when
    it has no weather section or its profiles are already listed)."""
    if not needs_weather(tree):
        return tree
    from sdps import weather as w

    section = dict(tree["environment"]["weather"])
    launch = tree.get("launch") or {}
    site = (launch.get("latitude_deg"), launch.get("longitude_deg"))
    path = _resolve(base_dir, section["file"])
    if not path.exists():
        raise InputError(f"environment.weather.file = {section['file']!r}: the file {str(path)!r} does not exist",
                         key="environment.weather.file", value=section["file"], expected="an existing weather file")
    kind = section.get("ensemble")
    time = section.get("time")
    key = json.dumps({"digest": _file_digest(path), "site": site, "time": time, "ensemble": kind,
                      "month": section.get("month"), "hour": section.get("hour_utc")}, sort_keys=True)
    tag = hashlib.sha256(key.encode()).hexdigest()[:16]
    folder = cache_dir() / f"{path.stem}-{tag}"
    index = folder / "profiles.json"
    if index.exists():
        names = json.loads(index.read_text())
        files = [str(folder / n) for n in names]
    else:
        if kind is None:
            profiles = [w.read_profile(path, site, time)]
        else:
            profiles = w.ensemble_profiles(path, site, kind, time=time, month=section.get("month"),
                                           hour_utc=section.get("hour_utc"))
        folder.mkdir(parents=True, exist_ok=True)
        names = []
        for i, p in enumerate(profiles):
            name = f"profile-{i:04d}.csv"
            p.to_csv(folder / name)
            names.append(name)
        index.write_text(json.dumps(names))
        files = [str(folder / n) for n in names]
    section["profiles"] = files
    out = json.loads(json.dumps(tree))
    out["environment"]["weather"] = section
    mc = out.get("montecarlo")
    if mc is not None and len(files) > 1:
        vary = mc.setdefault("vary", [])
        if not any(v.get("key") == "environment.weather.member" for v in vary):
            vary.append({"key": "environment.weather.member", "dist": "uniform", "low": 0.0,
                         "high": float(len(files))})
    return out


def prepare_loaded(loaded: "_core.Case") -> "_core.Case":
    """A loaded case with its weather prepared (the same case when it needs none)."""
    tree = json.loads(loaded.to_json())
    if not needs_weather(tree):
        return loaded
    prepared = prepare_tree(tree, loaded.base_dir)
    return _core.load_case_json(json.dumps(prepared), loaded.base_dir)


def prepare_case(case, base_dir=None) -> "_core.Case":
    """A case (anything :func:`sdps.load_case` takes) with its weather prepared."""
    from sdps.flight import load_case

    loaded = case if isinstance(case, _core.Case) else load_case(case, base_dir)
    return prepare_loaded(loaded)
