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
                    parachutes: list[list[dict]], sim, names: list[str], notes: list[str]) -> tuple[dict | None, list]:
    """The upper stage's ``[motor]`` (None without one) and the ``[[stages]]`` entries, bottom first.

    ``mounts[i]`` and ``parachutes[i]`` are OpenRocket stage i's (fore to aft); ``names[i]`` its sdps name.
    """
    config = sim.config_id if sim is not None else None
    n = len(stages)
    motors = [conditions.motor_section(root, mounts[i], sim, None, notes, staged=True) if mounts[i] else None
              for i in range(n)]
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
            if below is not None:
                notes.append(f"stage {stages[i].name!r}: its motor lights at launch with the stage below "
                             "attached; flown lit at the separation")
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
        if math.isfinite(burnout[i]) and t_sep >= burnout[i]:
            separation = {"trigger": "burnout", "delay_s": t_sep - burnout[i]}
        else:
            separation = {"trigger": "time", "time_s": max(t_sep, 0.0)}
        entry = {"name": names[i], "separation": separation}
        if m is not None:
            entry["motor"] = {k: v for k, v in m.items() if not k.startswith("_")}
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
        if after < 0:
            notes.append(f"stage {stages[i].name!r}: its motor lights {-after:.3g} s before the stage below "
                         "separates; flown lit at the separation")
            after = 0.0
        m["ignition_after"] = "separation"
        m["ignition_time_s"] = after
        if i > 0:
            # Already written into its [[stages]] entry above: update it there too.
            for entry in out_stages:
                if entry["name"] == names[i] and "motor" in entry:
                    entry["motor"].update(ignition_after="separation", ignition_time_s=after)
    return motors[0], out_stages
