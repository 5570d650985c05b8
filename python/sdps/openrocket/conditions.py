"""An OpenRocket simulation's launch conditions, motor and recovery events as case sections.

OpenRocket stores, per simulation, ``<conditions>``: the motor configuration
(``configid``), the launch rod (length, angle from vertical and direction in
degrees, "launch into wind"), the wind (average speed, direction in radians
that the wind comes from, turbulence intensity), the site (latitude,
longitude, altitude), the geodetic method, the atmosphere and the maximum
time. The motor of a configuration sits in a motor mount (``<motormount>`` of
an inner or body tube): its aft end at the mount's aft end plus the overhang.
"""

from __future__ import annotations

import math
import re
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

from sdps.errors import InputError
from sdps.openrocket.motors import curve_info, find_motor
from sdps.openrocket.clusters import cluster_rings
from sdps.openrocket.tree import Placed
from sdps.openrocket.xmlvalues import number, text


@dataclass
class Simulation:
    name: str
    index: int
    element: ET.Element

    @property
    def conditions(self) -> ET.Element:
        c = self.element.find("conditions")
        return c if c is not None else ET.Element("conditions")

    @property
    def config_id(self) -> str | None:
        return text(self.conditions, "configid")


def select_simulation(root: ET.Element, which: int | str | None, notes: list[str]) -> Simulation | None:
    sims = [Simulation(s.findtext("name") or f"Simulation {i + 1}", i + 1, s)
            for i, s in enumerate(root.iter("simulation"))]
    if not sims:
        if which is not None:
            raise InputError(f"simulation = {which!r}: the design has no stored simulations")
        notes.append("the design has no stored simulation: default launch conditions (ISA, calm, 1 m vertical rod)")
        return None
    if which is None:
        default = next((m.get("configid") for m in root.find("rocket").findall("motorconfiguration")
                        if m.get("default") == "true"), None)
        return next((s for s in sims if s.config_id == default), sims[0])
    if isinstance(which, int) or (isinstance(which, str) and which.isdigit()):
        n = int(which)
        if not 1 <= n <= len(sims):
            raise InputError(f"simulation = {n}: expected 1 to {len(sims)} (the design's stored simulations)")
        return sims[n - 1]
    for s in sims:
        if s.name == which:
            return s
    names = ", ".join(repr(s.name) for s in sims)
    raise InputError(f"simulation = {which!r}: no stored simulation of that name (the design has {names})")


def launch_and_environment(sim: Simulation | None, notes: list[str]) -> dict:
    c = sim.conditions if sim is not None else ET.Element("conditions")
    for ext in (sim.element.iter("extension") if sim is not None else []):
        kind = ext.get("extensionid") or ext.get("class") or (ext.text or "").strip() or "extension"
        notes.append(f"OpenRocket simulation extension {kind!r} is not run by sdps (the flight is without it)")

    def num(tag: str, default: float) -> float:
        v = number(c, tag, default)
        return float(default if v is None or not isinstance(v, float) else v)

    wind_speed = num("windaverage", 0.0)
    wind = c.find("wind[@model='average']")
    if wind is not None:
        wind_speed = _num(wind, "speed", wind_speed)
    # OpenRocket's wind direction is where the wind comes from, in radians from north.
    wind_from_deg = math.degrees(num("winddirection", math.pi / 2)) % 360
    model = (text(c, "windmodeltype") or "Average").lower()
    env: dict = {}
    if model == "multilevel":
        levels = c.findall("wind[@model='multilevel']/windlevel")
        env["wind"] = {"profile": [[float(lv.get("altitude", 0)), float(lv.get("speed", 0)),
                                    math.degrees(float(lv.get("direction", 0))) % 360] for lv in levels]}
        if c.find("wind[@model='multilevel']") is not None and \
                c.find("wind[@model='multilevel']").get("altituderef", "msl") != "msl":
            notes.append("multi-level wind given above ground: taken as above sea level")
    elif wind_speed > 0:
        env["wind"] = {"speed_m_s": wind_speed, "from_deg": wind_from_deg}
    turbulence = num("windturbulence", 0.0)
    if turbulence > 0 and wind_speed > 0:
        notes.append(f"wind turbulence intensity {turbulence:g} ({turbulence * wind_speed:.2g} m/s) not modelled: "
                     "the mean wind is flown")
    geodetic = (text(c, "geodeticmethod") or "flat").lower()
    env["earth"] = {"flat": "flat", "spherical": "sphere", "wgs84": "wgs84"}.get(geodetic, "flat")
    env["gravity"] = "normal"
    atm = c.find("atmosphere")
    if atm is not None and atm.get("model", "isa") != "isa":
        t = _num(atm, "basetemperature", 288.15)
        p = _num(atm, "basepressure", 101325.0)
        env["atmosphere"] = {"temperature_offset_k": t - 288.15, "sea_level_pressure_pa": p}
        notes.append(f"atmosphere: launch-site temperature {t:g} K and pressure {p:g} Pa taken as sea-level offsets")
    rod_angle = num("launchrodangle", 0.0)
    into_wind = (text(c, "launchintowind") or "false").lower() == "true"
    azimuth = wind_from_deg if into_wind and wind_speed > 0 else num("launchroddirection", 90.0)
    launch = {
        "latitude_deg": num("launchlatitude", 28.61), "longitude_deg": num("launchlongitude", -80.6),
        "elevation_m": num("launchaltitude", 0.0),
        "rail": {"length_m": num("launchrodlength", 1.0), "elevation_deg": 90.0 - rod_angle,
                 "azimuth_deg": azimuth % 360},
    }
    return {"launch": launch, "environment": env}


def _motor_element(mount: ET.Element, config: str | None) -> ET.Element | None:
    motors = mount.findall("motor")
    if config is not None:
        for m in motors:
            if m.get("configid") == config:
                return m
        return None
    return motors[0] if motors else None


def _num(el: ET.Element, tag: str, default: float) -> float:
    """A number of a conditions or motor element (one-line error naming the tag when it is not one)."""
    v = number(el, tag, default, el.tag)
    return default if v is None or not isinstance(v, float) else v


def _delay(motor: ET.Element | None) -> float:
    """The ejection delay, s (NaN for a plugged motor: "none", "P" or absent)."""
    if motor is None:
        return math.nan
    try:
        return float(motor.findtext("delay") or "nan")
    except ValueError:
        return math.nan


def motor_section(root: ET.Element, mounts: list[Placed], sim: Simulation | None, motor_file: str | Path | None,
                  notes: list[str], staged: bool = False, pods: dict[str, dict] | None = None) -> dict | None:
    """The ``[motor]`` section. The core adds the motor's hardware (the curve's loaded mass less its
    propellant) at the motor, as OpenRocket does; a team's curve without masses is an error there.

    Every motor mount with a motor in the configuration is flown: the first as ``[motor]``, the others
    (and the further rings of a clustered mount) in ``_more``, the entries of the case's ``[[motors]]``,
    each lit at the launch plus its mount's ignition delay. ``pods``: the pod set of each mount inside one (by
    its path), whose motor flies in every pod (a ring of the pod set's count on its radius)."""
    config = sim.config_id if sim is not None else next(
        (m.get("configid") for m in root.find("rocket").findall("motorconfiguration") if m.get("default") == "true"),
        None)
    found = []
    for node in mounts:
        m = _motor_element(node.element.find("motormount"), config)
        if m is not None:
            found.append((node, m))
    if not found and motor_file is None:
        notes.append("no motor in the selected configuration: a flight without thrust")
        return None
    if motor_file is not None and len(found) > 1:
        notes.append(f"{len(found)} motors in the configuration: --motor replaces the one in {found[0][0].path!r} "
                     "and the others are left out")
        found = found[:1]
    if not found:
        found = [(mounts[0], None)] if mounts else [(None, None)]
    entries = []
    for mount, m in found:
        pod = (pods or {}).get(mount.path) if mount is not None else None
        entries.extend(_mount_entries(mount, m, motor_file, notes, staged, pod))
    section, more = entries[0], entries[1:]
    if more:
        taken = {"motor"}
        for e in more:
            base = re.sub(r"[^A-Za-z0-9_]+", "_", e.pop("_mount_name")).strip("_").lower() or "motor"
            name, k = base, 2
            while name in taken:
                name, k = f"{base}_{k}", k + 1
            taken.add(name)
            e["name"] = name
        section["_more"] = [{"name": e["name"], **{k: v for k, v in e.items() if k in _MOTOR_KEYS}} for e in more]
    section.pop("_mount_name", None)
    return section


def _mount_entries(mount: Placed | None, m: ET.Element | None, motor_file: str | Path | None, notes: list[str],
                   staged: bool, pod: dict | None = None) -> list[dict]:
    """The motors of one mount: one entry per ring of its cluster pattern (one for an unclustered mount); a
    mount in a pod set: one motor on each pod's axis."""
    mm = mount.element.find("motormount") if mount is not None else None
    overhang = float(number(mm, "overhang", 0.0) or 0.0) if mm is not None else 0.0
    if motor_file is not None:
        info = curve_info(Path(motor_file))
        file_path, length = Path(motor_file).resolve(), info["length_m"]
        cg_x = length / 2
        label = f"{info['manufacturer']} {info['name']} (from {motor_file})"
    else:
        entry = find_motor(m.findtext("manufacturer") or "", m.findtext("designation") or "", m.findtext("digest"))
        file_path, length, cg_x = entry.path, entry.length_m, entry.cg_x_m
        label = f"{entry.manufacturer} {entry.designation}"
    delay = _delay(m)
    aft = (mount.aft_m if mount is not None else 0.0) + overhang
    fore = aft - length
    ignition = 0.0
    if m is not None:
        event = None
        for ic in mm.findall("ignitionconfiguration"):
            if ic.get("configid") == m.get("configid"):
                event = (ic.findtext("ignitionevent") or "automatic", _num(ic, "ignitiondelay", 0.0))
        event = event or (mm.findtext("ignitionevent") or "automatic", _num(mm, "ignitiondelay", 0.0))
        if event[0] not in ("automatic", "launch") and not staged:
            notes.append(f"motor ignition {event[0]!r} flown as ignition at launch")
        ignition = event[1]
    else:
        event = ("automatic", 0.0)
    burn_end = curve_info(file_path)["end_time_s"]
    section = {"kind": "curve", "file": str(file_path), "nozzle_exit_station_m": aft,
               "propellant_cg_station_m": fore + cg_x, "ignition_time_s": ignition,
               "_label": label, "_ejection_s": (ignition + burn_end + delay) if math.isfinite(delay) else None,
               # For a staged design's timeline (sdps.openrocket.stages).
               "_ignition_event": event[0], "_burn_end_s": burn_end, "_delay_s": delay,
               "_mount_name": mount.name if mount is not None else "motor"}
    el = mount.element if mount is not None else None
    pattern = (text(el, "clusterconfiguration", "single") or "single") if el is not None else "single"
    if pod is not None:
        if pattern != "single":
            notes.append(f"{mount.path}: cluster {pattern!r} in pod set {pod['name']!r}: one motor on each pod's axis")
        if pod["count"] > 1 or pod["radial_offset_m"] > 0:
            section.update(count=pod["count"], radial_offset_m=pod["radial_offset_m"], angle_deg=pod["angle_deg"])
        return [section]
    if pattern == "single":
        return [section]
    where = mount.path
    r = float(number(el, "outerradius", 0.0, where) or 0.0)
    rings = cluster_rings(pattern, r, float(number(el, "clusterscale", 1.0, where) or 1.0),
                          float(number(el, "clusterrotation", 0.0, where) or 0.0), where)
    out = []
    for i, (count, radius_m, angle_deg) in enumerate(rings):
        e = dict(section)
        if radius_m > 0:
            e.update(count=count, radial_offset_m=radius_m, angle_deg=angle_deg)
        if i > 0:
            # Its own entry of [[motors]] (motor_section keeps only the motor keys).
            e["_mount_name"] = f"{mount.name} ring {i + 1}" if radius_m > 0 else f"{mount.name} centre"
        out.append(e)
    return out


_MOTOR_KEYS = ("kind", "file", "nozzle_exit_station_m", "propellant_cg_station_m", "ignition_time_s", "count",
               "radial_offset_m", "angle_deg")


def _deployment(p: dict, config: str | None) -> tuple[str, float, float, str]:
    """A recovery device's deployment: the configuration's own (``<deploymentconfiguration>``), else its default."""
    event, altitude, delay, where = p["_event"]
    el = p.get("_element")
    if el is not None and config is not None:
        for dc in [*el.findall("deploymentconfiguration"), *el.findall("deployconfiguration")]:
            if dc.get("configid") == config:
                return ((dc.findtext("deployevent") or event), _num(dc, "deployaltitude", altitude),
                        _num(dc, "deploydelay", delay), where)
    return event, altitude, delay, where


def recovery_section(parachutes: list[dict], motor: dict | None, notes: list[str],
                     config: str | None = None) -> list[dict]:
    out = []
    ejection = motor.get("_ejection_s") if motor else None
    for p in parachutes:
        event, altitude, delay, where = _deployment(p, config)
        chute = {k: v for k, v in p.items() if not k.startswith("_")}
        if event == "apogee":
            chute.update(trigger="apogee", delay_s=delay)
        elif event == "altitude":
            chute.update(trigger="altitude", altitude_m=altitude, delay_s=delay)
        elif event == "ejection":
            if ejection is None:
                notes.append(f"{where}: deployed by the motor's ejection charge, but the motor has none (plugged "
                             "or no motor): never deployed")
                continue
            chute.update(trigger="time", time_s=ejection, delay_s=delay)
        elif event == "never":
            continue
        else:
            notes.append(f"{where}: deployment event {event!r} (staging) flown as apogee + {delay:g} s")
            chute.update(trigger="apogee", delay_s=delay)
        out.append(chute)
    return out


def simulation_section(sim: Simulation | None) -> dict:
    max_time = 1200.0
    if sim is not None:
        v = number(sim.conditions, "maxtime", 1200.0)
        max_time = float(v) if isinstance(v, float) else 1200.0
    return {"max_time_s": max_time}
