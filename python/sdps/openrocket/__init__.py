"""OpenRocket designs (``.ork``) as sdps cases.

:func:`import_ork` reads a design and one of its stored simulations and
returns the case as a dict (what :func:`sdps.simulate` and ``sdps run`` fly)
with the notes of the conversion: every component or setting that sdps cannot
fly yet is named there, never dropped silently. :meth:`ImportedCase.to_toml`
writes a readable case whose comments name the OpenRocket component each
part came from.

The mapping (components, positions, masses and overrides) is in
:mod:`sdps.openrocket.components`; the launch conditions and the recovery
events in :mod:`sdps.openrocket.conditions`; the motor database in
:mod:`sdps.openrocket.motors`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from sdps.errors import FileFormatError
from sdps.openrocket.components import Converter
from sdps.openrocket.document import read_document
from sdps.openrocket.tree import build_tree

__all__ = ["import_ork", "ImportedCase", "OrkImportWarning"]


class OrkImportWarning(UserWarning):
    """Something of an OpenRocket design that sdps flies differently or not at all (named in the message)."""


@dataclass
class ImportedCase:
    """A design converted into an sdps case."""

    case: dict
    #: The OpenRocket component each of ``case["vehicle"]["components"]`` came from.
    sources: list[str]
    #: What the conversion could not map exactly (each names the component or setting).
    notes: list[str] = field(default_factory=list)
    design: str = ""
    simulation: str = ""
    motor: str = ""

    def to_toml(self) -> str:
        from sdps.openrocket.case_toml import case_to_toml

        return case_to_toml(self)


def import_ork(path: str | Path, simulation: int | str | None = None, motor: str | Path | None = None,
               stage: int = 0) -> ImportedCase:
    """Converts an OpenRocket design into an sdps case.

    ``simulation``: the stored simulation whose launch conditions and motor configuration to take (1-based
    number or name; default: the first one that flies the default motor configuration, else the first).
    ``motor``: a thrust-curve file (.eng, .rse or CSV) that supplies or replaces the design's motor.
    ``stage``: which stage to fly (0, the first, is the sustainer of a multi-stage design: sdps flies one
    body until staging lands; the others are named in the notes).
    """
    from sdps.openrocket import conditions

    path = Path(path)
    root = read_document(path)
    rocket = root.find("rocket")
    stages = build_tree(rocket)
    conv = Converter()
    notes = conv.out.notes
    if len(stages) > 1:
        others = ", ".join(s.name for i, s in enumerate(stages) if i != stage)
        notes.append(f"{len(stages)} stages: only {stages[stage].name!r} is flown (staging is not in sdps yet); "
                     f"left out: {others}")
    conv.convert(stages[stage])
    imported = conv.out
    sim = conditions.select_simulation(root, simulation, notes)
    case: dict = {"name": (rocket.findtext("name") or path.stem) + (f" ({sim.name})" if sim is not None else "")}
    case.update(conditions.launch_and_environment(sim, notes))
    body = [c for c in imported.components if c["name"] in imported.outer_body]
    if not body:
        raise FileFormatError(f"{path}: stage {stages[stage].name!r} has no nose cone, body tube or transition")
    ref_d = max(max(c.get("outer_diameter_m", 0.0), c.get("fore_diameter_m", 0.0), c.get("aft_diameter_m", 0.0))
                for c in body)
    length = max(c["position_m"] + c.get("length_m", 0.0) for c in body)
    case["vehicle"] = {"reference_diameter_m": ref_d, "length_m": length, "components": imported.components}
    motor_part = conditions.motor_section(root, imported.motor_mounts, sim, motor, notes)
    if motor_part is not None:
        case["motor"] = motor_part
    recovery = conditions.recovery_section(imported.parachutes, case.get("motor"), notes)
    motor_label = case["motor"].pop("_label", "") if "motor" in case else ""
    if "motor" in case:
        case["motor"].pop("_ejection_s", None)
    if recovery:
        case["recovery"] = {"parachutes": recovery}
    case["simulation"] = conditions.simulation_section(sim)
    _apply_mass_overrides(case, imported)
    return ImportedCase(case, imported.sources, notes, design=str(path), simulation=sim.name if sim else "",
                        motor=motor_label)


def _apply_mass_overrides(case: dict, imported) -> None:
    """OpenRocket's overrides, once the masses of the shapes are known.

    - Mass of a component with its subcomponents (``overridesubcomponentsmass``, also on a stage): the
      subtree weighs the given total with its CG and its inertia about that CG unchanged, i.e. the
      difference is a point mass at the subtree's CG (this reproduces the launch mass, CG and pitch
      inertia of OpenRocket's stored time series of dual-parachute-deployment.ork, whose stage carries
      such an override; a total below the parts' mass scales them down instead).
    - CG (``overridecg``): the mass acts at the given station; the shapes stay (for the aerodynamics)
      without mass and a point mass carries theirs at the CG.
    """
    if not imported.cg_overrides and not imported.mass_overrides:
        return
    from sdps import vehicle

    comps = imported.components

    def masses() -> dict[str, float]:
        report = vehicle.budget({**case, "motor": {"kind": "none"}, "recovery": {}})
        return {r["name"]: r["mass_kg"] for r in report["components"]}

    if imported.mass_overrides:
        report = vehicle.budget({**case, "motor": {"kind": "none"}, "recovery": {}})
        m = {r["name"]: (r["mass_kg"], r["cg_station_m"]) for r in report["components"]}
        for start, end, total_kg, node in reversed(imported.mass_overrides):
            parts = [c for c in comps[start:end] if c["shape"] not in _PROPELLANT]
            now = sum(m[c["name"]][0] for c in parts if c["name"] in m)
            if now <= 0:
                imported.notes.append(f"{node.path}: mass override {total_kg:g} kg on parts without mass: ignored")
                continue
            cg = sum(m[c["name"]][0] * m[c["name"]][1] for c in parts if c["name"] in m) / now
            if total_kg >= now:
                # The difference acts at the subtree's CG: its inertia about that CG is unchanged.
                comps.insert(end, {"name": _unique(comps, (comps[start]["name"] if node.tag != "stage" else
                                                            "stage") + "_mass_override"),
                                   "shape": "point_mass", "position_m": cg, "mass_kg": total_kg - now})
                imported.sources.insert(end, f"{node.path} (mass override {total_kg:g} kg with its subcomponents: "
                                        "the difference at their CG)")
            else:
                for c in parts:
                    for k in ("density_kg_m3", "material"):
                        c.pop(k, None)
                    c["mass_kg"] = m[c["name"]][0] * total_kg / now
                imported.notes.append(f"{node.path}: mass override {total_kg:g} kg below the parts' "
                                      f"{now:.4g} kg: their masses (and so their inertia) scaled down")
    if imported.cg_overrides:
        m = masses()
        for start, end, station, node in reversed(imported.cg_overrides):
            total = sum(m.get(c["name"], 0.0) for c in comps[start:end])
            for c in comps[start:end]:
                for k in ("density_kg_m3", "material", "mass_kg"):
                    c.pop(k, None)
                c["mass_kg"] = 0.0
            if total > 0:
                comps.insert(end, {"name": comps[start]["name"] + "_cg", "shape": "point_mass",
                                   "position_m": station, "mass_kg": total})
                imported.sources.insert(end, f"{node.path} (its mass at the overridden CG)")


_PROPELLANT = {"fuel_grain", "oxidizer_tank"}


def _unique(components: list[dict], name: str) -> str:
    names = {c["name"] for c in components}
    out, n = name, 1
    while out in names:
        n += 1
        out = f"{name}_{n}"
    return out
