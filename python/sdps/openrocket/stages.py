"""An OpenRocket design's axial stages as an sdps case's ``[[stages]]``.

OpenRocket lists stages fore to aft (the sustainer first); sdps lists the lower stages in the order
they separate (the aft-most first) and flies the first OpenRocket stage as the upper stage. The
components of every stage are converted at their stations from the nose tip; those of a lower stage
carry ``stage = <its name>``.

The timeline of a stored simulation's motor configuration, from the bottom up (OpenRocket's
``IgnitionEvent`` and ``StageSeparationConfiguration.SeparationEvent``, each plus its delay):

- a stage's motor burns out at its ignition + the curve's last point, and its ejection charge fires
  at burnout + the motor's delay;
- an upper motor ignites at the stage below's ejection charge ("automatic", "ejection"), its burnout
  ("burnout") or the launch ("launch");
- a stage separates at its own motor's burnout, ejection charge or ignition, the launch, or the
  ignition of the motor above it ("upperignition").

sdps separates at ``burnout + delay`` when that is at or after the burnout, else at that time; an
upper motor lights ``ignition_after = "separation"`` at its time less the separation's. A motor
lit before the stage below separates (an upper motor lit at launch) is flown from the separation
with a note; "never" keeps the stage attached with a note.

A parallel stage (strap-on boosters, ``<parallelstage>``) is a lower stage whose components are a pod
set: its motors light with the launch ("automatic" or "launch", plus the delay), one in each pod; it
separates at its motors' burnout, ejection or ignition, the launch, or the core's ignition
("upperignition"), plus the delay; the core's motor lit at the launch burns in the stack meanwhile.
"""

from __future__ import annotations

import math
import re
import xml.etree.ElementTree as ET

from sdps.openrocket import conditions
from sdps.openrocket.tree import Placed


FIN_SHAPES = ("trapezoidal_fins", "elliptical_fins", "freeform_fins", "tube_fins", "launch_lug")


def clamp_to_stage_front(components: list[dict], names: list[str], notes: list[str]) -> None:
    """A lower stage flies on alone from its foremost body tube: its fins or lugs reaching forward of it
    (over the stage above) start there, with a note (sdps's dropped stage begins at that tube)."""
    for name in names[1:]:
        own = [c for c in components if c.get("stage") == name]
        tubes = [c["position_m"] for c in own if c["shape"] in ("tube", "transition")]
        if not tubes:
            continue
        front = min(tubes)
        for c in own:
            if c["shape"] in FIN_SHAPES and c["position_m"] < front - 1e-9:
                notes.append(f"stage {name}: {c['name']} reaches {front - c['position_m']:.4g} m forward of the "
                             "stage's body tube; flown from the tube's front")
                c["position_m"] = front


def stage_name(name: str, taken: set[str]) -> str:
    base = re.sub(r"[^0-9a-z]+", "_", name.lower()).strip("_") or "stage"
    out, n = base, 2
    while out in taken:
        out, n = f"{base}_{n}", n + 1
    taken.add(out)
    return out


def _separation(stage_el: ET.Element, config: str | None) -> tuple[str, float]:
    """The stage's separation event and delay in the configuration (else its default)."""
    for sc in stage_el.findall("separationconfiguration"):
        if sc.get("configid") == config:
            return (sc.findtext("separationevent") or "burnout"), conditions._num(sc, "separationdelay", 0.0)
    return (stage_el.findtext("separationevent") or "burnout"), conditions._num(stage_el, "separationdelay", 0.0)


def staged_sections(root: ET.Element, stages: list[Placed], mounts: list[list[Placed]],
                    parachutes: list[list[dict]], sim, names: list[str], notes: list[str],
                    pods: dict[str, dict] | None = None) -> tuple[dict | None, list, dict[str, str]]:
    """The upper stage's ``[motor]`` (None without one), the ``[[stages]]`` entries, bottom first, and the
    stages that never separate with the stage each is flown as part of.

    ``mounts[i]`` and ``parachutes[i]`` are OpenRocket stage i's (fore to aft); ``names[i]`` its sdps name.
    """
    config = sim.config_id if sim is not None else None
    n = len(stages)
    motor_notes = [[] for _ in range(n)]
    motors = [conditions.motor_section(root, mounts[i], sim, None, motor_notes[i], staged=True, pods=pods)
              if mounts[i] else None for i in range(n)]
    for i, these in enumerate(motor_notes):
        # A stage without a motor in the configuration is a stage flown unpowered, not a vehicle left out.
        notes.extend(f"stage {stages[i].name!r}: no motor in this configuration" if n.startswith("no motor in the")
                     else n for n in these)
    out_stages = []
    # Ignition, burnout and ejection times from the launch, from the bottom (OpenRocket stage n - 1) up:
    # each upper motor's ignition event refers to the stage just below it.
    lit: dict[int, float] = {}
    burnout: dict[int, float] = {}
    ejection: dict[int, float | None] = {}
    for i in range(n - 1, -1, -1):
        m = motors[i]
        if m is None:
            lit[i], burnout[i], ejection[i] = math.inf, math.inf, None
            continue
        event, delay_i = m.pop("_ignition_event"), m["ignition_time_s"]
        below = i + 1 if i + 1 < n else None
        if below is None or event == "launch":
            t_ign = delay_i
        elif event in ("automatic", "ejection"):
            t_ign = (ejection[below] if ejection[below] is not None else burnout[below]) + delay_i
        elif event == "burnout":
            t_ign = burnout[below] + delay_i
        else:
            notes.append(f"stage {stages[i].name!r}: motor ignition {event!r} not flown (the motor stays unlit)")
            t_ign = math.inf
        burn_end, delay = m.pop("_burn_end_s"), m.pop("_delay_s")
        lit[i], burnout[i] = t_ign, t_ign + burn_end
        ejection[i] = (t_ign + burn_end + delay) if math.isfinite(delay) and math.isfinite(t_ign) else None
        m["_ejection_s"] = ejection[i]
    # A bottom stage that never separates is part of the stage above: its motors join that stage's,
    # each lit at its own time from the launch.
    merged: dict[str, str] = {}
    while n > 1 and _separation(stages[n - 1].element, config)[0] == "never":
        i = n - 1
        m = motors[i]
        if m is not None:
            m["ignition_time_s"] = lit[i] if math.isfinite(lit[i]) else 1e9
            if motors[i - 1] is None:
                motors[i - 1] = m
                lit[i - 1], burnout[i - 1], ejection[i - 1] = lit[i], burnout[i], ejection[i]
            else:
                extra = [{"name": f"{names[i]}_motor", **{k: v for k, v in m.items() if k in conditions._MOTOR_KEYS}}]
                motors[i - 1].setdefault("_more", []).extend(extra + m.get("_more", []))
        if i - 1 > 0:
            parachutes[i - 1] = list(parachutes[i - 1]) + list(parachutes[i])
        notes.append(f"stage {stages[i].name!r} never separates: flown as part of stage {stages[i - 1].name!r}")
        merged[names[i]] = names[i - 1]
        n -= 1
    if motors[n - 1] is not None:
        # The bottom stage's motor lights on the launch's clock.
        motors[n - 1]["ignition_time_s"] = lit[n - 1] if math.isfinite(lit[n - 1]) else 1e9
    # Separations: stage i > 0 separates from the stack above it.
    times: dict[int, float] = {}
    for i in range(n - 1, 0, -1):
        event, delay = _separation(stages[i].element, config)
        m = motors[i]
        base = {
            "burnout": burnout[i],
            "ejection": ejection[i] if ejection[i] is not None else burnout[i],
            "ignition": lit[i],
            "launch": 0.0,
            "upperignition": lit[i - 1],
        }.get(event)
        if base is None or not math.isfinite(base):
            notes.append(f"stage {stages[i].name!r}: separation {event!r} not flown; it separates at its motor's "
                         "burnout instead")
            base = burnout[i] if math.isfinite(burnout[i]) else 0.0
        t_sep = base + delay
        times[i] = t_sep
        # sdps's "burnout" waits on every motor of the stage; OpenRocket's events are its first mount's.
        if math.isfinite(burnout[i]) and t_sep >= burnout[i] and not (m or {}).get("_more"):
            separation = {"trigger": "burnout", "delay_s": t_sep - burnout[i]}
        else:
            separation = {"trigger": "time", "time_s": max(t_sep, 0.0)}
        entry = {"name": names[i], "separation": separation}
        if m is not None:
            entry["motor"] = {k: v for k, v in m.items() if not k.startswith("_")}
            if m.get("_more"):
                entry["motors"] = m["_more"]
        recovery = conditions.recovery_section(parachutes[i], m, notes, config)
        if recovery:
            entry["recovery"] = {"parachutes": recovery}
        out_stages.append(entry)
    # The motors above each separation light relative to it.
    for i in range(n - 1):
        m = motors[i]
        if m is None or i not in lit:
            continue
        t_sep = times[i + 1]
        if not math.isfinite(lit[i]):
            m["ignition_time_s"] = 1e9
            continue
        after = lit[i] - t_sep
        own_delay = m["ignition_time_s"]
        if after < 0:
            # Lit with the stage below still attached (at the launch, or at an event before the separation):
            # on the launch's clock, burning in the stack until the separation.
            rule = {"ignition_after": "launch", "ignition_time_s": lit[i]}
            shift = lit[i] - own_delay
        else:
            rule = {"ignition_after": "separation", "ignition_time_s": after}
            shift = after - own_delay
        m.update(rule)
        # The stage's other mounts keep their own delays after the same event.
        for e in m.get("_more", []):
            e.update(ignition_after=rule["ignition_after"], ignition_time_s=e.get("ignition_time_s", 0.0) + shift)
        if i > 0:
            # Already written into its [[stages]] entry above: update it there too.
            for entry in out_stages:
                if entry["name"] == names[i] and "motor" in entry:
                    entry["motor"].update(rule)
    return motors[0], out_stages, merged


def parallel_stage_entry(root: ET.Element, stage: dict, sim, core_ignition_s: float, parachutes: list[dict],
                         pods: dict[str, dict], notes: list[str]) -> dict | None:
    """A parallel stage's ``[[stages]]`` entry (None when it never separates: it then stays a pod set and its
    motors fly on the vehicle). ``stage``: the converter's record (its element, pod set name and mounts)."""
    config = sim.config_id if sim is not None else None
    name, where = stage["name"], stage["path"]
    event, delay = _separation(stage["element"], config)
    if event == "never":
        notes.append(f"{where}: a parallel stage that never separates: flown as a pod set that stays on")
        return None
    motor_notes: list[str] = []
    m = conditions.motor_section(root, stage["mounts"], sim, None, motor_notes, staged=True, pods=pods) \
        if stage["mounts"] else None
    if m is not None:
        notes.extend(motor_notes)
    if m is None and event in ("burnout", "ejection", "ignition"):
        # OpenRocket separates a stage at its motor's events only: without a motor it stays on.
        notes.append(f"{where}: a parallel stage without a motor in this configuration never reaches its "
                     f"separation event {event!r}: flown as a pod set that stays on")
        return None
    t_ign = burnout = math.inf
    ejection = None
    if m is not None:
        lit, burn_end, motor_delay = m.pop("_ignition_event"), m.pop("_burn_end_s"), m.pop("_delay_s")
        if lit not in ("automatic", "launch"):
            notes.append(f"{where}: the boosters' motor ignition {lit!r} flown as ignition at the launch")
        t_ign = m["ignition_time_s"]
        burnout = t_ign + burn_end
        ejection = burnout + motor_delay if math.isfinite(motor_delay) else None
        m["_ejection_s"] = ejection
    base = {"burnout": burnout, "ejection": ejection if ejection is not None else burnout, "ignition": t_ign,
            "launch": 0.0, "upperignition": core_ignition_s}.get(event)
    if base is None or not math.isfinite(base):
        notes.append(f"{where}: separation {event!r} not flown; the boosters separate at their motors' burnout "
                     "instead" if math.isfinite(burnout) else f"{where}: separation {event!r} not flown; the "
                     "boosters separate at the launch + the delay")
        base = burnout if math.isfinite(burnout) else 0.0
    t_sep = base + delay
    if math.isfinite(burnout) and t_sep >= burnout and not (m or {}).get("_more"):
        separation = {"trigger": "burnout", "delay_s": t_sep - burnout}
    else:
        separation = {"trigger": "time", "time_s": max(t_sep, 0.0)}
    entry = {"name": name, "separation": separation}
    if m is not None:
        more = m.pop("_more", None)
        entry["motor"] = {k: v for k, v in m.items() if not k.startswith("_")}
        if more:
            entry["motors"] = more
    recovery = conditions.recovery_section([p for p in parachutes if p.get("_stage") == name], m, notes, config)
    if recovery:
        entry["recovery"] = {"parachutes": recovery}
    return entry
